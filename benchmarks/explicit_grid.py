"""Time the explicit engine on road grids: GF gather ∧ GF upload ∧ G(upload → X(¬upload U gather)), π = upload.

    .venv/bin/python benchmarks/explicit_grid.py                  # 16, 32, 64 (all modes), density 0.25
    .venv/bin/python benchmarks/explicit_grid.py --sizes 32,64 --modes suffix --repeat 3

Prints one Markdown row per (grid, mode): system and product sizes, the phase times of
``symplan.explicit.solve`` (product, segment search, witness) and the total wall time, best of
``--repeat``. The translation is timed apart (it does not depend on the grid).
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from symplan.explicit import solve  # noqa: E402
from symplan.ltl.parse import parse  # noqa: E402
from symplan.ltl.translate import translate  # noqa: E402
from symplan.numbers import decimal_text  # noqa: E402
from symplan.systems.grid import grid_system  # noqa: E402

FORMULA = "GF gather & GF upload & G (upload -> X (!upload U gather))"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="16,32,64")
    ap.add_argument("--modes", default="suffix,run,lex")
    ap.add_argument("--density", default="0.25")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()

    t = time.perf_counter()
    automaton = translate(FORMULA)
    t_translate = time.perf_counter() - t
    pi = parse("upload")
    print(f"machine: {platform.machine()} {platform.processor() or ''} python {platform.python_version()}; "
          f"formula: {FORMULA}; Büchi states {automaton.num_states}; translate {t_translate:.3f} s")
    print("| grid | mode | system states | product (reachable) | π-states | C | C′ | rounds "
          "| product s | search s | witness s | total s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for n in (int(x) for x in args.sizes.split(",")):
        t = time.perf_counter()
        system = grid_system(n, seed=args.seed, density=args.density)
        t_build = time.perf_counter() - t
        for mode in args.modes.split(","):
            best = None
            for _ in range(args.repeat):
                t = time.perf_counter()
                lasso = solve(system, automaton, pi, mode)
                wall = time.perf_counter() - t
                if best is None or wall < best[0]:
                    best = (wall, lasso)
            wall, lasso = best
            s = lasso.stats["seconds"]
            print(f"| {n}×{n} | {mode} | {system.num_states} | {lasso.product_states} ({lasso.reachable_states}) "
                  f"| {lasso.stats['pi_states']} | {decimal_text(lasso.cost)} | {decimal_text(lasso.cost_run)} "
                  f"| {lasso.stats['limit_rounds']} | {s['product']:.3f} | {s['search']:.3f} | {s['witness']:.3f} "
                  f"| {wall:.3f} |", flush=True)
        print(f"<!-- grid {n}: system built in {t_build:.2f} s -->")


if __name__ == "__main__":
    main()
