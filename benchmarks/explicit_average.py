"""Time the explicit engine's cost ``average`` beside cost ``suffix`` on the same systems.

    .venv/bin/python benchmarks/explicit_average.py                       # grids 16..128, random 10^3..5·10^4
    .venv/bin/python benchmarks/explicit_average.py --grids 32 --random 10000 --repeat 3

Two families: the road grids of ``benchmarks/explicit_grid.py`` (GF gather ∧ GF upload ∧
G(upload → X(¬upload U gather)), π = upload: the optimal average is attained), and random graphs
(out-degree 3, integer weights 1–100, p on 20 % of the states, q on 1 %, GF p ∧ GF q, π = p:
the cheapest cycle misses q, so λ* is an infimum and the lasso repeats it). One Markdown row per
(system, mode): sizes, λ* or C, the lasso's average and length, the policy iterations and
repetitions, the engine's phase times and the wall time, best of ``--repeat`` (the system's
cached arrays are built before timing). Translation is not timed.
"""

from __future__ import annotations

import argparse
import platform
import random
import sys
import time
from fractions import Fraction
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from symplan.explicit import solve
from symplan.ltl.parse import parse
from symplan.ltl.translate import translate
from symplan.numbers import decimal_text
from symplan.systems.grid import grid_system
from symplan.systems.ts import WeightedTS

GRID_FORMULA = "GF gather & GF upload & G (upload -> X (!upload U gather))"
RANDOM_FORMULA = "GF p & GF q"


def random_graph(n: int, seed: int = 1) -> WeightedTS:
    rng = random.Random(seed)
    labels = tuple(frozenset(x for x, share in (("p", 0.2), ("q", 0.01)) if rng.random() < share) for _ in range(n))
    edges = [(u, v, Fraction(rng.randint(1, 100))) for u in range(n) for v in sorted(rng.sample(range(n), 3))]
    return WeightedTS(tuple(f"s{i}" for i in range(n)), 0, labels, tuple(edges))


def show(x) -> str:
    if x is None:
        return "–"
    return decimal_text(x) or f"{x.numerator}/{x.denominator}"


def row(name: str, system: WeightedTS, automaton, pi, mode: str, repeat: int) -> str:
    system.arrays, system.integer_weights  # noqa: B018  (build the cached views before timing)
    best = None
    for _ in range(repeat):
        t = time.perf_counter()
        lasso = solve(system, automaton, pi, mode)
        wall = time.perf_counter() - t
        if best is None or wall < best[0]:
            best = (wall, lasso)
    wall, lasso = best
    st, sec = lasso.stats, lasso.stats["seconds"]
    return (f"| {name} | {mode} | {system.num_states} | {lasso.reachable_states} | {show(lasso.cost)} "
            f"| {show(lasso.cost_lasso)} | {len(lasso.prefix) + len(lasso.suffix)} "
            f"| {st.get('policy_iterations', '–')} | {st.get('repetitions', '–')} "
            f"| {sec['product']:.3f} | {sec['search']:.3f} | {sec['witness']:.3f} | {wall:.3f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grids", default="16,32,64,128")
    ap.add_argument("--random", default="1000,10000,50000")
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    grid_aut, random_aut = translate(GRID_FORMULA), translate(RANDOM_FORMULA)
    print(f"machine: {platform.machine()} {platform.processor() or ''} python {platform.python_version()}")
    print("| system | mode | states | product (reachable) | λ* or C | lasso average | lasso states "
          "| policy iterations | repetitions | product s | search s | witness s | total s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for n in (int(x) for x in args.grids.split(",") if x):
        system = grid_system(n, seed=0, density="0.25")
        for mode in ("average", "suffix"):
            print(row(f"grid {n}×{n}", system, grid_aut, parse("upload"), mode, args.repeat), flush=True)
    for n in (int(x) for x in args.random.split(",") if x):
        system = random_graph(n)
        for mode in ("average", "suffix"):
            print(row(f"random {n}", system, random_aut, parse("p"), mode, args.repeat), flush=True)


if __name__ == "__main__":
    main()
