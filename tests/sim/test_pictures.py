"""Run pictures: upload-to-upload snapshots and the time since the last upload, as PNG files."""

from __future__ import annotations

import random

from symplan.ltl.syntax import evaluate
from symplan.pictures.runs import save_gap_plot, save_run_snapshots, snapshot_spans
from symplan.sim import Car, FailureModel, recovery_policy

from sim_fixtures import bed, mission, planned

PNG = b"\x89PNG\r\n\x1a\n"


def _png(path) -> bytes:
    data = path.read_bytes()
    assert data[:8] == PNG, f"{path} is not a PNG file"
    assert len(data) > 20_000, f"{path} is only {len(data)} bytes"
    return data


def test_snapshots_and_gap_plot_of_a_plan(tmp_path):
    sim, plan = mission("D"), planned("D")
    car = Car(bed())
    run = car.drive(plan, sim.pi, monitor=sim.monitor, cycles=2)
    labels = {st.name: st.props for st in bed().states}
    per_cycle = sum(evaluate(sim.pi, labels[s]) for s in plan.suffix)  # one paper-style figure: one period
    n = save_run_snapshots(bed(), car, run, tmp_path / "d.png", count=per_cycle, title="case D")
    save_gap_plot(run, tmp_path / "d-gaps.png")
    assert n == per_cycle
    _png(tmp_path / "d.png")
    _png(tmp_path / "d-gaps.png")


def test_each_snapshot_runs_from_one_upload_to_the_next():
    sim, plan = mission("C"), planned("C")
    run = Car(bed()).drive(plan, sim.pi, monitor=sim.monitor, cycles=2)
    spans = snapshot_spans(run, 4)
    assert len(spans) == 4
    for a, b in spans:
        assert run.events[a].upload and run.events[b].upload
        assert not any(e.upload for e in run.events[a + 1:b])
    assert all(b == a2 for (_, b), (a2, _) in zip(spans, spans[1:]))  # read left to right, end to start


def test_a_run_with_failures_is_drawn_from_the_first_failure(tmp_path):
    sim, plan = mission("D"), planned("D")
    car = Car(bed())
    policy = recovery_policy("replan", system=sim.system, automaton=sim.automaton, pi=sim.pi, engine="explicit")
    run = car.drive(plan, sim.pi, monitor=sim.monitor, failures=FailureModel.remark_5_1(turn_left="0.5"),
                    rng=random.Random(3), recovery=policy, cycles=3)
    first_fail = next(i for i, e in enumerate(run.events) if e.failed)
    a, b = snapshot_spans(run, 3)[0]
    assert a <= first_fail  # the first snapshot shows the failure
    save_run_snapshots(bed(), car, run, tmp_path / "f.png", count=3)
    save_gap_plot(run, tmp_path / "f-gaps.png")
    _png(tmp_path / "f.png")
    _png(tmp_path / "f-gaps.png")
