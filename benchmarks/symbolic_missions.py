"""Benchmark the symbolic engine on the paper's seven missions (cases A–G) on the testbed.

For each case: translate once, then plan with the symbolic engine (each backend and method asked for) in
each cost mode, best of ``--repeat`` runs, beside the explicit engine; costs must agree. Prints
a Markdown table (the numbers recorded in ``benchmarks/symbolic.md``).

    .venv/bin/python benchmarks/symbolic_missions.py [--backends cudd,autoref] [--methods pairs,seg]
        [--modes suffix,run,lex] [--repeat 3]
"""

from __future__ import annotations

import argparse
import sys
import time
import tomllib
from pathlib import Path

from symplan.explicit import solve as explicit_solve
from symplan.ltl.parse import parse
from symplan.ltl.translate import translate
from symplan.numbers import decimal_text
from symplan.symbolic import solve as symbolic_solve
from symplan.systems import load_system
from symplan.verify import check, specification

ROOT = Path(__file__).resolve().parents[1]


def best_of(repeat: int, fn):
    """Return (result, least seconds) over ``repeat`` calls of ``fn``."""
    best, result = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t)
    return result, best


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--backends", default="cudd")
    ap.add_argument("--modes", default="suffix,run,lex")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--methods", default="pairs")
    args = ap.parse_args(argv)
    missions = tomllib.loads((ROOT / "encodings" / "missions.toml").read_text())
    system = load_system(ROOT / "encodings" / missions["system"])
    pi = parse(missions["pi"])
    print(f"testbed: {system.num_states} states, {system.num_edges} edges; pi = {pi}\n")
    print("| case | mode | Büchi | product | reachable | C | C′ | backend/method | symbolic s | explicit s | "
          "probes | cost layers | images | relation nodes | largest set |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for case in missions["cases"]:
        formula = parse(case["formula"])
        automaton = translate(specification(formula, pi))
        for mode in args.modes.split(","):
            ref, t_exp = best_of(args.repeat, lambda a=automaton, m=mode: explicit_solve(system, a, pi, m))
            for backend, method in [(b, m) for b in args.backends.split(",") for m in args.methods.split(",")]:
                got, t_sym = best_of(args.repeat, lambda a=automaton, m=mode, b=backend, how=method:
                                     symbolic_solve(system, a, pi, m, backend=b, method=how))
                reasons = check(system, formula, pi, got)
                key = {"suffix": lambda x: (x.cost,), "run": lambda x: (x.cost_run,),
                       "lex": lambda x: (x.cost, x.cost_run)}[mode]
                if reasons or key(got) != key(ref):
                    print(f"MISMATCH case {case['case']} {mode} {backend}/{method}: {reasons} {key(got)} vs {key(ref)}",
                          file=sys.stderr)
                    return 1
                s = got.stats
                print(f"| {case['case']} | {mode} | {automaton.num_states} | {got.product_states} | "
                      f"{got.reachable_states} | {decimal_text(got.cost)} | {decimal_text(got.cost_run)} | "
                      f"{backend}/{method} | {t_sym:.4f} | {t_exp:.4f} | {s['probes']} | {s['cost_layers']} | "
                      f"{s['image_ops']} | {s['relation_nodes']} | {s['largest_set_nodes']} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
