"""Recovery after failures: blind (the paper's car) loses the mission, re-planning keeps it —
except where the failure itself breaks a safety clause, which is reported, never hidden."""

from __future__ import annotations

import random

from symplan.sim import Car, FailureModel, ScriptedFailures, failure_outcome, recovery_policy, run_trials

from sim_fixtures import bed, mission, planned

SEED = 20261212


def _replan(sim, engine="explicit"):
    return recovery_policy("replan", system=sim.system, automaton=sim.automaton, pi=sim.pi, engine=engine)


def test_with_replan_every_trial_of_case_d_keeps_the_mission():
    sim, plan = mission("D"), planned("D")
    report = run_trials(Car(bed()), sim, plan, trials=12, seed=SEED, failures=FailureModel.remark_5_1(),
                        recovery=_replan(sim), cycles=10)
    assert report.failures > 0 and report.replans > 0, f"seed {SEED}: no failure happened, the test shows nothing"
    assert report.kept == report.trials == 12, f"seed {SEED}: {report.rows}"
    assert report.violations == report.stuck == 0
    assert report.worst_max_gap >= report.median_max_gap >= report.planned_gap


def test_a_replan_continues_the_same_product_run():
    sim, plan = mission("D"), planned("D")
    car = Car(bed())
    # Fail the first left turn of the plan (it goes straight on instead).
    route = plan.prefix + plan.suffix
    k = next(i for i, (a, b) in enumerate(zip(route, route[1:])) if car.table.between(a, b).kind == "turn_left")
    run = car.drive(plan, sim.pi, monitor=sim.monitor, failures=ScriptedFailures(frozenset({k})),
                    rng=random.Random(0), recovery=_replan(sim), cycles=4)
    ev = run.events[k + 1]
    assert ev.failed and ev.replanned and ev.intended == route[k + 1] and ev.state != route[k + 1]
    assert run.kept and run.replans == 1
    assert sim.monitor.first_violation([e.state for e in run.events]) is None


def test_with_none_a_failure_loses_the_mission_and_it_is_detected():
    sim, plan = mission("D"), planned("D")
    report = run_trials(Car(bed()), sim, plan, trials=12, seed=SEED, failures=FailureModel.remark_5_1(),
                        recovery=recovery_policy("none"), cycles=10)
    moved_by_failure = [r for r in report.rows if r.failures]
    assert moved_by_failure, f"seed {SEED}: no failure happened"
    assert report.kept < report.trials
    assert report.violations + report.stuck == report.trials - report.kept
    assert report.replans == 0
    for row in report.rows:
        assert row.kept == (row.violation_step is None and row.stuck is None)


def _forbidden_turn(car, plan):
    """The first planned move at i4 whose failure would drive the road from i4 to i2 (case F)."""
    route = plan.prefix + plan.suffix + plan.suffix[:1]
    for k, (a, b) in enumerate(zip(route, route[1:])):
        out = failure_outcome(car.table, car.table.between(a, b))
        if a.startswith("i4.") and out is not None and out.dst.startswith("i2."):
            return k, car.table.between(a, b).kind
    raise AssertionError(f"case F's plan has no move at i4 whose failure leads to i2: {route}")


def test_a_failure_onto_case_fs_forbidden_road_is_a_violation_even_with_replan():
    sim, plan = mission("F"), planned("F")
    car = Car(bed())
    k, _kind = _forbidden_turn(car, plan)
    for recovery in (_replan(sim), recovery_policy("none")):
        run = car.drive(plan, sim.pi, monitor=sim.monitor, failures=ScriptedFailures(frozenset({k})),
                        rng=random.Random(0), recovery=recovery, cycles=4)
        assert not run.kept
        assert run.violation_step == k + 1  # on arrival at i2, right after the wrong turn at i4
        last = run.events[-1]
        assert last.failed and last.violation and last.state.startswith("i2.")
        assert run.replans == 0  # nothing to re-plan: the safety clause is already broken


def test_trials_of_case_f_count_the_forbidden_road_violations():
    sim, plan = mission("F"), planned("F")
    car = Car(bed())
    _k, kind = _forbidden_turn(car, plan)
    failures = FailureModel.remark_5_1(**{kind: "0.25"})
    report = run_trials(car, sim, plan, trials=10, seed=SEED, failures=failures, recovery=_replan(sim), cycles=6)
    assert report.violations > 0, f"seed {SEED}"
    assert report.kept + report.violations + report.stuck == report.trials
    assert report.to_json()["kept"] == report.kept < report.trials


def test_trials_are_reproducible_from_the_seed():
    sim, plan = mission("D"), planned("D")
    args = dict(trials=4, failures=FailureModel.remark_5_1(), recovery=recovery_policy("none"), cycles=6)
    a = run_trials(Car(bed()), sim, plan, seed=5, **args)
    b = run_trials(Car(bed()), sim, plan, seed=5, **args)
    assert a.rows == b.rows


def test_replan_with_the_symbolic_engine_keeps_case_d_too():
    sim, plan = mission("D"), planned("D", engine="symbolic")
    report = run_trials(Car(bed()), sim, plan, trials=3, seed=SEED, failures=FailureModel.remark_5_1(),
                        recovery=_replan(sim, engine="symbolic"), cycles=8)
    assert report.replans > 0 and report.kept == 3, f"seed {SEED}: {report.rows}"
