"""Benchmark both engines on random explicit (unstructured) systems: the symbolic engine's weak regime.

Seeded random systems of ``--sizes`` states: ``--out`` random successors per state, integer
weights 1..``--max-weight``, propositions g1 g2 g3 u1 u2 each on a ``--density`` share of the
states; π = u1 | u2; missions A, B, D of the paper (encodings/missions.toml) over them. Every
instance is planned by the symbolic engine (default options: what ``symplan plan`` runs) and by
the explicit engine in the same run, best of ``--repeat``; optima must agree and the symbolic plan
must verify (exit 1 otherwise). Prints a Markdown table with the ratio symbolic / explicit.

    .venv/bin/python benchmarks/symbolic_unstructured.py [--sizes 500,1000,3000,10000]
        [--families uniform,geometric] [--cases A,B,D] [--modes suffix] [--repeat 3] [--seed 1] [--method M]
"""

from __future__ import annotations

import argparse
import random
import sys
import time
import tomllib
from fractions import Fraction
from pathlib import Path

from symplan.explicit import solve as explicit_solve
from symplan.ltl.parse import parse
from symplan.ltl.translate import translate
from symplan.numbers import decimal_text
from symplan.symbolic import solve as symbolic_solve
from symplan.systems.ts import WeightedTS
from symplan.verify import check, specification

ROOT = Path(__file__).resolve().parents[1]
PROPS = ("g1", "g2", "g3", "u1", "u2")


def random_system(n: int, seed: int, out: int, max_weight: int, density: float, family: str = "uniform") -> WeightedTS:
    """Return a seeded random system of ``n`` states; state 0 is initial.

    ``uniform``: ``out`` successors drawn uniformly (an expander: no locality for any numbering
    to find). ``geometric``: points in the unit square, each joined both ways to its ``out``
    nearest neighbours, weight ~ length (1..``max_weight``) — a road map — listed in a shuffled
    order, as a JSON file written without care would list it.
    """
    rng = random.Random(seed)
    # Objects shared where the draws allow (a label set per distinct set, one Fraction per weight,
    # the permutation's own ints, no pair dict for the uniform family, whose draws are distinct per
    # state): the same system as drawn one object per edge, in a quarter of the memory (10⁶ states:
    # ~1.4 GB before), so that 4·10⁶ states stay a few GB.
    distinct: dict[frozenset[str], frozenset[str]] = {}
    labels = [distinct.setdefault(s, s) for s in
              (frozenset(p for p in PROPS if rng.random() < density) for _ in range(n))]
    weight = {k: Fraction(k) for k in range(1, max_weight + 1)}
    if family == "uniform":
        pairs = [(u, v, weight[rng.randint(1, max_weight)]) for u in range(n) for v in rng.sample(range(n), out)]
    elif family == "geometric":
        import numpy as np
        from scipy.spatial import cKDTree

        pts = np.array([(rng.random(), rng.random()) for _ in range(n)])
        dist, nbr = cKDTree(pts).query(pts, k=out + 1)
        unit = float(np.mean(dist[:, 1:])) / 2
        edges = {}
        for u in range(n):
            for d, v in zip(dist[u, 1:], nbr[u, 1:]):
                w = weight[min(max_weight, max(1, round(float(d) / unit)))]
                edges[u, int(v)] = edges[int(v), u] = w
        pairs = [(u, v, w) for (u, v), w in edges.items()]
        del edges
    else:
        raise ValueError(f"unknown family {family!r}")
    perm = list(range(n))
    rng.shuffle(perm)
    moved = [(perm[u], perm[v], w) for u, v, w in pairs]
    del pairs
    moved.sort(key=lambda e: (e[0], e[1]))  # the pairs are distinct: the weight never decides
    return WeightedTS(tuple(f"s{i}" for i in range(n)), perm[0], tuple(labels[i] for i in range(n)), tuple(moved))


def best_of(repeat: int, fn):
    """Return (result, least seconds) over ``repeat`` calls of ``fn``."""
    best, result = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t)
    return result, best


KEY = {"suffix": lambda x: (x.cost,), "run": lambda x: (x.cost_run,), "lex": lambda x: (x.cost, x.cost_run)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="500,1000,3000,10000")
    ap.add_argument("--families", default="uniform,geometric")
    ap.add_argument("--cases", default="A,B,D")
    ap.add_argument("--modes", default="suffix")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=int, default=3)
    ap.add_argument("--max-weight", type=int, default=5)
    ap.add_argument("--density", type=float, default=0.1)
    ap.add_argument("--method", default=None, help="symbolic decision procedure (default: the engine's own choice)")
    args = ap.parse_args(argv)
    missions = {c["case"]: c for c in tomllib.loads((ROOT / "encodings" / "missions.toml").read_text())["cases"]}
    pi_text = "u1 | u2"
    pi = parse(pi_text)
    options = {} if args.method is None else {"method": args.method}
    print(f"random systems: out-degree {args.out}, weights 1..{args.max_weight}, density {args.density}, "
          f"seed {args.seed}, best of {args.repeat}; symbolic options {options or 'default'}\n")
    print("| family | n | case | mode | Büchi | reachable | C | C′ | symbolic s | explicit s | ratio | method | "
          "probes | cost layers | images | relation nodes | largest set | encode / threshold / witness s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for family, n in [(f, int(x)) for f in args.families.split(",") for x in args.sizes.split(",")]:
        system = random_system(n, args.seed + n, args.out, args.max_weight, args.density, family)
        for case in args.cases.split(","):
            formula = missions[case]["formula"]
            automaton = translate(specification(parse(formula), pi))
            for mode in args.modes.split(","):
                ref, t_exp = best_of(args.repeat, lambda s=system, a=automaton, m=mode: explicit_solve(s, a, pi, m))
                got, t_sym = best_of(args.repeat,
                                     lambda s=system, a=automaton, m=mode: symbolic_solve(s, a, pi, m, **options))
                reasons = check(system, parse(formula), pi, got)
                if reasons or KEY[mode](got) != KEY[mode](ref):
                    print(f"MISMATCH {family} n={n} case {case} {mode}: {reasons} {KEY[mode](got)} vs {KEY[mode](ref)}",
                          file=sys.stderr)
                    return 1
                s = got.stats
                sec = s["seconds"]
                print(f"| {family} | {n} | {case} | {mode} | {automaton.num_states} | {got.reachable_states} | "
                      f"{decimal_text(got.cost)} | {decimal_text(got.cost_run)} | {t_sym:.3f} | {t_exp:.3f} | "
                      f"{t_sym / t_exp:.1f} | {s['method']} | {s['probes']} | {s['cost_layers']} | {s['image_ops']} | "
                      f"{s['relation_nodes']} | {s['largest_set_nodes']} | "
                      f"{sec['encode']:.2f} / {sec['threshold']:.2f} / {sec['witness']:.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
