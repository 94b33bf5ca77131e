"""Time the explicit engine on road grids: GF gather ∧ GF upload ∧ G(upload → X(¬upload U gather)), π = upload.

    .venv/bin/python benchmarks/explicit_grid.py                  # 16, 32, 64 (all modes), density 0.25
    .venv/bin/python benchmarks/explicit_grid.py --sizes 32,64 --modes suffix --repeat 3
    .venv/bin/python benchmarks/explicit_grid.py --compare --sizes 16,32   # Alg. 1 segment phase, 3 ways
    .venv/bin/python benchmarks/explicit_grid.py --ring 200000             # a long-cycle stress case

Prints one Markdown row per (grid, mode): system and product sizes, the phase times of
``symplan.explicit.solve`` (product, segment search, witness) and the total wall time, best of
``--repeat`` (and the first run, which also pays the system's cached integer-weight and array
views). The translation is timed apart (it does not depend on the grid).
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from symplan.explicit import solve
from symplan.ltl.parse import parse
from symplan.ltl.translate import translate
from symplan.numbers import decimal_text
from symplan.systems.grid import grid_system

FORMULA = "GF gather & GF upload & G (upload -> X (!upload U gather))"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="16,32,64")
    ap.add_argument("--modes", default="suffix,run,lex")
    ap.add_argument("--density", default="0.25")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--compare", action="store_true",
                    help="time the segment phase alone: layered search, per-source scipy, the paper's join over F")
    ap.add_argument("--ring", type=int, default=0, help="instead, a ring of this many states with chords, GF p")
    args = ap.parse_args()
    if args.compare:
        return compare(args)
    if args.ring:
        return ring(args.ring)

    t = time.perf_counter()
    automaton = translate(FORMULA)
    t_translate = time.perf_counter() - t
    pi = parse("upload")
    print(f"machine: {platform.machine()} {platform.processor() or ''} python {platform.python_version()}; "
          f"formula: {FORMULA}; Büchi states {automaton.num_states}; translate {t_translate:.3f} s")
    print("| grid | mode | system states | product (reachable) | π-states | C | C′ | rounds "
          "| product s | search s | witness s | total s | first run s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for n in (int(x) for x in args.sizes.split(",")):
        t = time.perf_counter()
        system = grid_system(n, seed=args.seed, density=args.density)
        t_build = time.perf_counter() - t
        for mode in args.modes.split(","):
            best, first = None, None
            for _ in range(args.repeat):
                t = time.perf_counter()
                lasso = solve(system, automaton, pi, mode)
                wall = time.perf_counter() - t
                first = wall if first is None else first
                if best is None or wall < best[0]:
                    best = (wall, lasso)
            wall, lasso = best
            s = lasso.stats["seconds"]
            print(f"| {n}×{n} | {mode} | {system.num_states} | {lasso.product_states} ({lasso.reachable_states}) "
                  f"| {lasso.stats['pi_states']} | {decimal_text(lasso.cost)} | {decimal_text(lasso.cost_run)} "
                  f"| {lasso.stats.get('limit_rounds', '–')} | {s['product']:.3f} | {s['search']:.3f} "
                  f"| {s['witness']:.3f} "
                  f"| {wall:.3f} | {first:.3f} |", flush=True)
        print(f"<!-- grid {n}: system built in {t_build:.2f} s -->")


def ring(n: int) -> None:
    """Time a ring q_i → q_{i+1} (1) with chords q_i → q_{i+7} (5) every 3rd state, p every 1000th."""
    from fractions import Fraction

    from symplan.systems.ts import WeightedTS

    labels = tuple(frozenset({"p"}) if i % 1000 == 0 else frozenset() for i in range(n))
    edges = sorted([(i, (i + 1) % n, Fraction(1)) for i in range(n)]
                   + [(i, (i + 7) % n, Fraction(5)) for i in range(0, n, 3)])
    system = WeightedTS(tuple(f"s{i}" for i in range(n)), 0, labels, tuple(edges))
    automaton, pi = translate("GF p"), parse("p")
    _ = system.integer_weights  # the system's own cached view, not the engine's time
    for mode in ("suffix", "run", "lex"):
        t = time.perf_counter()
        lasso = solve(system, automaton, pi, mode)
        print(f"ring {n} {mode}: C {lasso.cost} C′ {lasso.cost_run}, {time.perf_counter() - t:.3f} s, "
              f"rounds {lasso.stats.get('limit_rounds', '–')}, {lasso.stats['seconds']}", flush=True)


def compare(args) -> None:
    """Time the three ways to get d0/d1, at the limit the solver ends with (2·max weight) and unlimited."""
    import numpy as np

    from symplan.explicit.product import build_product
    from symplan.explicit.shortest_paths import LayeredSearch, SegmentGraph, TooLarge, segments_by_join

    automaton, pi = translate(FORMULA), parse("upload")
    print("| grid | limit | segments d0 / d1 | layered (numpy) s | per-S scipy Dijkstra s | "
          "paper: D_S→F + D_F→S, min over F s |")
    print("|---|---|---|---|---|---|")
    for n in (int(x) for x in args.sizes.split(",")):
        system = grid_system(n, seed=args.seed, density=args.density)
        prod = build_product(system, automaton, pi)
        for limit in (2 * max(system.integer_weights[0]), np.inf):
            t = time.perf_counter()
            graph = SegmentGraph(prod)
            search = LayeredSearch(graph, max_pairs=10**9, max_layers=10**9)
            search.advance(limit)
            seg = search.segments()
            t_layered = time.perf_counter() - t
            t = time.perf_counter()
            graph.segments(limit)
            t_scipy = time.perf_counter() - t
            t = time.perf_counter()
            try:
                segments_by_join(prod, limit, max_pairs=3 * 10**8)
                t_join = f"{time.perf_counter() - t:.3f}"
            except TooLarge:
                t_join = "join > 3e8 terms"
            print(f"| {n}×{n} | {limit} | {len(seg.c0)} / {len(seg.c1)} | {t_layered:.3f} | {t_scipy:.3f} | {t_join} |",
                  flush=True)


if __name__ == "__main__":
    main()
