"""The online monitor: accepts the plan, rejects violating runs at the step the violation is inevitable."""

from __future__ import annotations

import pytest

from symplan.errors import ModelError
from symplan.ltl.parse import parse, parse_propositional
from symplan.ltl.translate import translate
from symplan.sim import Monitor
from symplan.systems.builder import SystemBuilder

from sim_fixtures import mission, planned


@pytest.mark.parametrize("case", "ABCDEFG")
def test_the_monitor_accepts_the_plan(case):
    plan, sim = planned(case), mission(case)
    run = plan.prefix + plan.suffix * 4
    assert sim.monitor.first_violation(run) is None
    # The infinite run too: the automaton the monitor tracks accepts the plan's lasso.
    labels = {st.name: st.props for st in sim.net.states}
    assert sim.automaton.accepts_lasso([labels[s] for s in plan.prefix], [labels[s] for s in plan.suffix])


def test_two_gathers_in_a_row_violate_case_d_when_the_second_lot_is_entered():
    sim = mission("D")
    # From u1 gather at g1, then loop round i4 and gather at g2 without uploading in between.
    run = ["u1", "i1.E", "i3.S", "b.g1", "g1", "i4.E", "i4.N", "b.g2", "g2"]
    assert sim.monitor.first_violation(run) == run.index("g2")
    # Driving past g2 (not entering) keeps the mission alive.
    assert sim.monitor.first_violation(run[:-1]) is None


def test_the_forbidden_road_of_case_f_is_a_violation_on_arrival_at_i2():
    sim, plan = mission("F"), planned("F")
    # Up to the first i4 state of the plan, then straight up the road from i4 to i2.
    route = plan.prefix + plan.suffix
    k = next(i for i, s in enumerate(route) if s.startswith("i4."))
    north = next(p for p in _moves(sim, route[k]) if p.startswith("i2."))
    bad = list(route[:k + 1]) + [north]
    assert sim.monitor.first_violation(bad) == k + 1
    # The same run is fine for case D, which has no such safety clause.
    assert mission("D").monitor.first_violation(bad) is None


def _moves(sim, state):
    ts = sim.system
    return [ts.names[d] for d, _ in ts.successors[ts.index(state)]]


def test_a_violation_is_reported_when_inevitable_before_the_bad_letter():
    # s1 carries a and has a single successor without b: G(a -> X b) is lost on arrival at s1.
    b = SystemBuilder()
    for name, props in (("s0", []), ("s1", ["a"]), ("s2", []), ("s3", ["b", "p"])):
        b.add_state(name, props=props)
    for src, dst in (("s0", "s1"), ("s0", "s3"), ("s1", "s2"), ("s2", "s0"), ("s3", "s0")):
        b.add_edge(src, dst, 1)
    b.set_initial("s0")
    ts = b.build()
    pi = parse_propositional("p")
    monitor = Monitor(ts, translate(parse("G (a -> X b) & G F p")), pi)
    assert monitor.first_violation(["s0", "s1"]) == 1
    assert monitor.first_violation(["s0", "s3", "s0", "s3"]) is None
    tr = monitor.advance(monitor.start(), "s1")
    assert not tr.alive and tr.step == 1
    assert not monitor.advance(tr, "s2").alive  # once lost, always lost


def test_the_monitor_refuses_a_run_that_is_not_a_path():
    sim = mission("A")
    with pytest.raises(ModelError, match="not an edge of the system"):
        sim.monitor.first_violation(["u1", "g1"])
    with pytest.raises(ModelError, match="not at the initial state"):
        sim.monitor.first_violation(["g1"])
