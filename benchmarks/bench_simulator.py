"""Simulator numbers for benchmarks/simulator.md: planned vs measured gaps (A-G), trials of D and F.

    .venv/bin/python benchmarks/bench_simulator.py [--trials 50] [--seed 0] [--cycles 20]
"""

from __future__ import annotations

import argparse
import time

from symplan.cases import load_missions
from symplan.sim import Car, FailureModel, prepare, recovery_policy, run_trials
from symplan.systems.roads import load_roads


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=50)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cycles", type=int, default=20)
    args = ap.parse_args()
    missions = load_missions()
    net = load_roads(missions.system.parent / "roads.toml")
    car = Car(net)
    print("| case | cost (in) | planned gap (s) | measured gap (s) | min | paper (min) |")
    print("|---|---|---|---|---|---|")
    sims = {}
    for m in missions.cases:
        sim = sims[m.case] = prepare(net, m.formula, m.pi)
        plan = sim.plan(engine="symbolic")
        run = car.drive(plan, sim.pi, monitor=sim.monitor, cycles=args.cycles)
        assert run.max_gap == run.planned_gap and run.kept
        print(f"| {m.case} | {float(plan.cost):g} | {float(run.planned_gap):.2f} | {float(run.max_gap):.2f} | "
              f"{float(run.max_gap) / 60:.3f} | {float(m.table1.time_min) if m.table1 else '-'} |")
    print()
    print(f"{args.trials} trials, seed {args.seed}, {args.cycles} cycles, Remark 5.1 failure rates")
    print()
    print("| case | engine | recovery | cost | kept | violations | stuck | failures | replans | worst (s) | median (s) | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for case in "DF":
        sim = sims[case]
        for engine in ("symbolic", "explicit"):
            for cost in ("suffix", "lex"):
                plan = sim.plan(engine=engine, cost=cost)
                for rec in ("none", "replan"):
                    if rec == "none" and cost == "lex":
                        continue
                    policy = recovery_policy(rec, system=sim.system, automaton=sim.automaton, pi=sim.pi,
                                             engine=engine, cost=cost)
                    t = time.perf_counter()
                    rep = run_trials(car, sim, plan, trials=args.trials, seed=args.seed,
                                     failures=FailureModel.remark_5_1(), recovery=policy, cycles=args.cycles)
                    wall = time.perf_counter() - t

                    def s(x):
                        return "-" if x is None else f"{float(x):.1f}"

                    print(f"| {case} | {engine} | {rec} | {cost} | {rep.kept} | {rep.violations} | {rep.stuck} | "
                          f"{rep.failures} | {rep.replans} | {s(rep.worst_max_gap)} | {s(rep.median_max_gap)} | {wall:.2f} |")


if __name__ == "__main__":
    main()
