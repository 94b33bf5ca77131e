"""Time the LTL front end: parsing, simplifying, and deciding formulas on lassos.

    .venv/bin/python benchmarks/ltl_frontend.py

Prints a Markdown table per measurement (the numbers in benchmarks/ltl_frontend.md).
"""

from __future__ import annotations

import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "ltl"))

from ltl_random import random_formula, random_lasso
from test_parse import MISSIONS

from symplan.ltl.lasso import LassoWord, holds_on_lasso
from symplan.ltl.normal import nnf, simplify, size
from symplan.ltl.parse import parse


def best(fn, repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    parse("a")  # build the parser once
    print("| mission | parse ms | simplify ms | NNF size | simplified size |")
    print("|---|---|---|---|---|")
    for case, text in sorted(MISSIONS.items()):
        f = parse(text)
        print(f"| {case} | {1e3 * best(lambda text=text: parse(text)):.2f} | "
              f"{1e3 * best(lambda f=f: simplify(f)):.2f} | {size(nnf(f))} | {size(simplify(f))} |")

    print("\n| lasso length | mission D on the lasso, ms |")
    print("|---|---|")
    d = parse(MISSIONS["D"])
    rng = random.Random(1)
    names = ("g1", "g2", "g3", "u1", "u2")
    for n in (10, 1_000, 10_000, 100_000):
        cycle = [frozenset({rng.choice(names)}) for _ in range(n)]
        print(f"| {n} | {1e3 * best(lambda cycle=cycle: holds_on_lasso(d, [], cycle), 3):.2f} |")

    rng = random.Random(2)
    pairs = []
    for _ in range(2000):
        f = random_formula(rng, ("a", "b", "c"), 4)
        pairs.append((f, random_lasso(rng, ("a", "b", "c"))))
    t = best(lambda: [LassoWord(*w).holds(f) for f, w in pairs], 3)
    print(f"\n2000 random (depth-4 formula, lasso ≤ 7 letters) evaluations: {1e3 * t:.0f} ms "
          f"({1e6 * t / 2000:.0f} µs each)")


if __name__ == "__main__":
    main()
