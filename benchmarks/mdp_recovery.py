"""Re-planning against the MDP policy on Table 1's cases with Remark 5.1's failure rates.

    nice .venv/bin/python benchmarks/mdp_recovery.py                      # cases A-G, 200 trials, 20 cycles
    nice .venv/bin/python benchmarks/mdp_recovery.py --cases D --trials 50 --cycles 40

For every case three recoveries drive the same seeded trials (seed 0; trial k draws its failures
from its own generator, so the three modes meet the same random numbers as long as they attempt the
same primitives): re-planning with cost C (``--recover replan --replan-cost suffix``), re-planning
with ``lex`` (the default), and the MDP policy (``--recover policy``). One Markdown row per (case,
mode): trials without a violation (and never stuck), trials kept (the simulator's verdict: for the
re-planners also every gap within the bound promised), the mean time between uploads (the mean of
the trials' mean gaps), the worst max gap over the trials without a violation, and the CPU seconds
of planning plus the trials. The policy's row also gives its probability and expected_gap_seconds.
A case the MDP cannot satisfy with positive probability says so.
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from symplan.errors import Infeasible
from symplan.mdp.front import plan_policy
from symplan.mdp.model import car_mdp
from symplan.sim.car import Car
from symplan.sim.failures import FailureModel
from symplan.sim.mission import prepare
from symplan.sim.recovery import recovery_policy
from symplan.sim.trials import run_trials
from symplan.systems.roads import load_roads
from symplan.workloads.cases import load_missions


def _s(x) -> str:
    return "-" if x is None else f"{float(x):.1f}"


def rows_of(case: str, trials: int, cycles: int) -> list[str]:
    missions = load_missions()
    net = load_roads(missions.system.parent / "roads.toml")
    mission = missions.case(case)
    sim = prepare(net, mission.formula, mission.pi)
    car = Car(net)
    failures = FailureModel.remark_5_1()
    plan = sim.plan()
    out = []
    modes: list[tuple[str, object, str]] = []
    for label, cost in (("re-planning (C)", "suffix"), ("re-planning (lex)", "lex")):
        modes.append((label, lambda cost=cost: recovery_policy("replan", system=sim.system, automaton=sim.automaton,
                                                               pi=sim.pi, cost=cost), ""))
    for label, make, _ in modes + [("MDP policy", None, "")]:
        began = time.process_time()
        note = ""
        if make is None:
            try:
                found = plan_policy(car_mdp(net, failures, car.timing), sim.formula, sim.pi, automaton=sim.automaton)
            except Infeasible:
                spent = time.process_time() - began
                out.append(f"| {case} | {label} | no policy: probability 0 | | | | | {spent:.1f} |")
                continue
            recovery = recovery_policy("policy", policy=found.plan.policy)
            note = f" (probability {_s(found.plan.probability)}, expected {_s(found.plan.policy_average)} s)"
        else:
            recovery = make()
        report = run_trials(car, sim, plan, trials=trials, seed=0, failures=failures, recovery=recovery, cycles=cycles)
        alive = [r for r in report.rows if r.verdict not in ("violation", "stuck")]
        worst = max((r.max_gap for r in alive), default=None)
        cpu = time.process_time() - began
        out.append(f"| {case} | {label}{note} | {len(alive)}/{trials} | {report.kept}/{trials} | "
                   f"{_s(report.mean_gap)} | {_s(worst)} | {report.replans} | {cpu:.1f} |")
        print(out[-1], file=sys.stderr, flush=True)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default="ABCDEFG")
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--cycles", type=int, default=20)
    args = ap.parse_args()
    print(f"Machine: {platform.machine()}, Python {platform.python_version()}; "
          f"{args.trials} trials of {args.cycles} cycles per case and mode, seed 0, Remark 5.1's rates.\n")
    print("| case | recovery | no violation | kept | mean gap (s) | worst gap (s) | re-plans | CPU s |")
    print("|---|---|---|---|---|---|---|---|")
    for case in args.cases:
        for row in rows_of(case, args.trials, args.cycles):
            print(row, flush=True)


if __name__ == "__main__":
    main()
