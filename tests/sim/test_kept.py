"""What "kept" means on a finite horizon: the gap still open at the end counts, and a car that
stops uploading, or exceeds every bound it was promised, has not kept the mission."""

from __future__ import annotations

import random
from fractions import Fraction

import pytest

from symplan.sim import Car, Event, FailureModel, Run, ScriptedFailures, recovery_policy, run_trials

from sim_fixtures import bed, mission, planned

SEED = 20261212
UP = frozenset({"upload"})


def _run(moves, *, planned_gap=Fraction(10), promised=None, steady_from=0):
    """A hand-made run: ``moves`` are (t, upload, delay) arrivals after a start upload at t = 0."""
    events = [Event(Fraction(0), "u", None, UP, True, 0)]
    step = 0
    for t, upload, delay in moves:
        step += not delay
        events.append(Event(Fraction(t), "u" if upload else "x", "follow_road", UP if upload else frozenset(),
                            upload, step, failed=delay, delay=delay))
    return Run(tuple(events), planned_gap, steady_from, None, None, 0, 0, "none", promised)


def test_the_open_gap_at_the_end_is_part_of_the_measured_max_gap():
    run = _run([(4, False, False), (8, True, False), (12, False, False), (17, False, False)])
    assert run.gaps == ((0, 8),) and run.open_gap == 9
    assert run.max_gap == 9 and run.max_gap_open  # at least 9: the car is still driving to its next upload
    assert run.verdict == "kept"  # 9 is within the plan's bound of 10
    doc = run.to_json()
    assert doc["max_gap_seconds"] == 9 and doc["max_gap_open"] is True and doc["open_gap_seconds"] == 9


def test_an_open_gap_longer_than_every_bound_promised_is_overdue():
    run = _run([(8, True, False), (14, False, False), (19, False, False)])
    assert run.open_gap == 11 and run.verdict == "overdue" and not run.kept
    assert "still without an upload for 11.0 s" in run.why_not_kept()
    # A re-plan that promised 12 covers it; so does a delay of the 1 s in excess (the promise assumes none).
    assert _run([(8, True, False), (14, False, False), (19, False, False)], promised=Fraction(12)).kept
    assert _run([(8, True, False), (14, False, False), (15, False, True), (19, False, False)]).kept


def test_a_closed_gap_longer_than_the_bound_is_overdue_too():
    run = _run([(8, True, False), (13, False, False), (20, True, False), (21, False, False)])
    assert run.max_gap == 12 and not run.max_gap_open
    assert run.verdict == "overdue" and "went without an upload for 12.0 s from t = 8.0 s" in run.why_not_kept()


def test_without_an_upload_after_the_prefix_the_run_is_not_kept_and_the_gap_runs_from_the_last_upload():
    run = _run([(3, False, False), (6, False, False)], planned_gap=Fraction(100))
    assert run.verdict == "no_upload" and run.max_gap == run.open_gap == 6 and run.max_gap_open
    # An upload in the prefix is no progress of the steady state either.
    assert _run([(3, True, False), (6, False, False)], planned_gap=Fraction(100), steady_from=2).verdict == "no_upload"
    assert _run([(3, True, False), (6, False, False)], planned_gap=Fraction(100), steady_from=1).kept


def test_a_car_that_never_gets_into_a_lot_has_not_kept_the_mission():
    # The reviewer's run: every lot entry fails, re-planning keeps the mission "live" for ever.
    sim, plan = mission("D"), planned("D")
    car = Car(bed())
    replan = recovery_policy("replan", system=sim.system, automaton=sim.automaton, pi=sim.pi, engine="explicit")
    never = FailureModel({"enter_lot": 1})
    run = car.drive(plan, sim.pi, monitor=sim.monitor, failures=never, rng=random.Random(0), recovery=replan,
                    cycles=2)
    assert run.violation_step is None and run.stuck is None and run.replans > 0
    assert run.upload_times == (0,)  # only where it started
    assert run.verdict == "no_upload" and not run.kept
    assert run.max_gap == run.open_gap == run.duration and run.max_gap_open
    report = run_trials(car, sim, plan, trials=2, seed=SEED, failures=never, recovery=replan, cycles=2)
    assert report.kept == 0 and report.no_upload == 2
    assert report.worst_max_gap is None and report.median_max_gap is None


@pytest.mark.parametrize("case", "ADF")
def test_without_failures_the_open_gap_at_the_end_never_exceeds_the_plan(case):
    sim, plan = mission(case), planned(case)
    for cycles in (1, 2, 3):
        run = Car(bed()).drive(plan, sim.pi, monitor=sim.monitor, cycles=cycles)
        assert run.kept and run.open_gap <= run.planned_gap, f"case {case}, {cycles} cycles"


def test_with_overheads_the_car_lives_exactly_the_gap_the_replan_promised():
    # The promise counts the primitives' overheads as the car lives them, not only the distance.
    sim, plan = mission("D"), planned("D")
    car = Car(bed(), overheads={"enter_lot": Fraction(9), "leave_lot": Fraction(5), "turn_left": Fraction(1, 3)})
    route = plan.prefix + plan.suffix + plan.suffix
    k = next(i for i in range(1, len(route) - 1) if car.table.between(route[i], route[i + 1]).kind == "turn_left")
    replan = recovery_policy("replan", system=sim.system, automaton=sim.automaton, pi=sim.pi, engine="explicit")
    run = car.drive(plan, sim.pi, monitor=sim.monitor, failures=ScriptedFailures(frozenset({k})),
                    rng=random.Random(0), recovery=replan, cycles=4)
    assert run.replans == 1 and run.kept
    failed_at = run.events[k + 1].t
    before = max(e.t for e in run.events if e.upload and e.t < failed_at)
    uploads = [e.t for e in run.events if e.upload and e.t >= before]
    assert max(b - a for a, b in zip(uploads, uploads[1:])) == run.promised_gap


def test_with_replan_every_gap_of_case_d_stays_within_the_promises_delays_excused():
    sim, plan = mission("D"), planned("D")
    replan = recovery_policy("replan", system=sim.system, automaton=sim.automaton, pi=sim.pi, engine="explicit")
    failures = FailureModel.remark_5_1(leave_lot="0.2")  # many delays, whose time is excused
    report = run_trials(Car(bed()), sim, plan, trials=8, seed=SEED, failures=failures, recovery=replan, cycles=6)
    assert report.failures > 0 and report.kept == report.trials, f"seed {SEED}: {report.rows}"
