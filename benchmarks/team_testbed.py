"""Benchmark teams on the testbed: one robot against two (or more), missions A–G, one team engine.

Every robot drives the testbed from its initial state (u1). The missions name shared
propositions ("some robot is at u1"), so a team can only do as well as one robot or better.
``--step S`` rounds every road length up to a multiple of S inches first (0 = the exact
testbed): the exact lengths are tenths of an inch, which makes the robots' arrival phases many
(614,900 team states for two robots), more than the explicit engine plans in minutes.

Prints a Markdown table: case, Büchi states, C of one robot, C of the team, their ratio, C′ of
the team, its period, the team states and the team's planning seconds (translate + plan +
verify, one run). The numbers are recorded in ``benchmarks/team.md``.

    .venv/bin/python benchmarks/team_testbed.py [--step 10] [--robots 2] [--engine explicit]
        [--cases A,B,...] [--cost suffix]
"""

from __future__ import annotations

import argparse
import math
import time
from fractions import Fraction

import symplan
from symplan.numbers import decimal_text
from symplan.systems.json_io import load_system
from symplan.systems.ts import WeightedTS
from symplan.team.plan import plan_team
from symplan.workloads.cases import load_missions


def rounded(ts: WeightedTS, step: Fraction) -> WeightedTS:
    """Return ``ts`` with every weight rounded up to a multiple of ``step`` (``0``: unchanged)."""
    if not step:
        return ts
    edges = tuple((a, b, math.ceil(w / step) * step) for a, b, w in ts.edges)
    return WeightedTS(ts.names, ts.initial, ts.labels, edges, ts.pos)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", default="10", help="round lengths up to a multiple of this many inches (0: exact)")
    parser.add_argument("--robots", type=int, default=2)
    parser.add_argument("--engine", default="explicit", choices=("explicit", "symbolic", "auto"))
    parser.add_argument("--steps", default=None, choices=("unit", "event"),
                        help="the symbolic team relation (default: the engine's, time units)")
    parser.add_argument("--cost", default="suffix", choices=("suffix", "run", "lex"))
    parser.add_argument("--cases", default="A,B,C,D,E,F,G")
    args = parser.parse_args(argv)
    missions = load_missions()
    ts = rounded(load_system(missions.system), Fraction(args.step))
    robots = {f"car{i + 1}": ts for i in range(args.robots)}

    def num(x: Fraction) -> str:
        return decimal_text(x) or f"{x.numerator}/{x.denominator}"

    print(f"step {args.step} in, {args.robots} robots, engine {args.engine}, cost {args.cost}; lengths in inches")
    print("| case | Büchi | C, 1 robot | C, team | team / 1 | C′, team | period | team states | team s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for case in args.cases.split(","):
        mission = missions.case(case)
        one = symplan.plan(ts, mission.formula, mission.pi, engine="explicit", cost=args.cost)
        start = time.perf_counter()
        options = {} if args.steps is None else {"steps": args.steps}
        team = plan_team(robots, mission.formula, mission.pi, engine=args.engine, cost=args.cost, **options)
        seconds = time.perf_counter() - start
        print(f"| {case} | {team.buchi_states} | {num(one.cost)} | {num(team.cost)} | "
              f"{float(team.cost / one.cost):.2f} | {num(team.cost_run)} | {num(team.period)} | "
              f"{team.team_states} | {seconds:.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
