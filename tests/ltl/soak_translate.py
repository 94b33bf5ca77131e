"""Soak the translator's language correctness: many random formulas, half over odd names.

    .venv/bin/python tests/ltl/soak_translate.py --formulas 3000 --seed 1

Not collected by pytest (too slow for the suite). Each formula f is translated, and so is
¬f; on random lassos each automaton must accept exactly when ``holds_on_lasso`` says f
(resp. ¬f) holds. Prints the counts; exits 1 on the first disagreement, naming the seed.
"""

from __future__ import annotations

import argparse
import pathlib
import random
import sys

sys.path.insert(0, str(pathlib.Path(__file__).parent))

from ltl_random import ODD_NAMES, random_formula, random_lasso, random_names  # noqa: E402

from symplan.errors import ResourceLimit  # noqa: E402
from symplan.ltl.lasso import holds_on_lasso  # noqa: E402
from symplan.ltl.syntax import Not  # noqa: E402
from symplan.ltl.translate import translate  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--formulas", type=int, default=3000)
    ap.add_argument("--lassos", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    rng = random.Random(args.seed)
    checked = odd = limits = words = 0
    for i in range(args.formulas):
        if i % 2:
            names = random_names(rng, ODD_NAMES)
            odd += 1
        else:
            names = ("a", "b", "c", "d")[: rng.randint(2, 4)]
        f = random_formula(rng, names, rng.randint(1, 5))
        try:
            autos = [(f, translate(f)), (Not(f), translate(Not(f)))]
        except ResourceLimit:
            limits += 1
            continue
        for _ in range(args.lassos):
            prefix, cycle = random_lasso(rng, names)
            for g, b in autos:
                want = holds_on_lasso(g, prefix, cycle)
                if b.accepts_lasso(prefix, cycle) != want:
                    print(f"seed {args.seed}, formula {i}: {g} on {prefix} {cycle}: automaton "
                          f"{not want}, semantics {want}")
                    return 1
                words += 1
        checked += 1
    print(f"seed {args.seed}: {checked} formulas ({odd} over odd names) and their negations agree with "
          f"holds_on_lasso on {words} lassos; {limits} stopped at a ResourceLimit")
    return 0


if __name__ == "__main__":
    sys.exit(main())
