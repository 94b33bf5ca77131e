"""Motion primitives from the road geometry: one per edge, named by the turn, timed exactly."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest

from symplan.errors import ModelError
from symplan.sim import KINDS, PrimitiveTable, Timing, path_points
from symplan.systems.roads import compile_network

from sim_fixtures import bed, small_net


def test_every_edge_of_the_system_is_exactly_one_primitive():
    for net in (small_net(), bed()):
        ts = compile_network(net)
        table = PrimitiveTable(net)
        for src, dst, w in ts.edges:
            prim = table.between(ts.names[src], ts.names[dst])
            assert prim.kind in KINDS
            assert prim.distance == w
        for state in ts.names:
            moves = table.moves(state)
            assert sorted(p.dst for p in moves.values()) == sorted(ts.names[d] for d, _ in ts.successors[ts.index(state)])


def test_turns_follow_from_the_arrival_heading_and_the_departure_arm():
    table = PrimitiveTable(small_net())
    # At a1 heading west (arrived through the east arm): south is a left turn, north a right turn.
    assert table.between("a1.W", "a2.N").kind == "turn_left"
    assert table.between("a1.W", "a2.S").kind == "turn_right"
    # Heading north at a1, the north arm is straight on; the east arm (road r1, lot p) is right.
    assert table.between("a1.N", "a2.S").kind == "straight"
    assert table.between("a1.N", "b.p").kind == "turn_right"
    assert table.between("b.p", "p").kind == "enter_lot"
    assert table.between("b.p", "a2.E").kind == "follow_road"
    assert table.between("p", "a2.E").kind == "leave_lot"


def test_testbed_has_every_kind_of_primitive():
    table = PrimitiveTable(bed())
    kinds = {p.kind for st in bed().states for p in table.moves(st.name).values()}
    assert kinds == set(KINDS)


def test_duration_is_distance_over_speed_plus_overhead_exactly():
    net = small_net()  # centimetres
    table = PrimitiveTable(net)
    timing = Timing(Fraction("0.04225"), net.metres_per_unit, {"enter_lot": 5})
    enter = table.between("b.p", "p")
    assert timing.duration(enter) == Fraction(5, 100) / Fraction("0.04225") + 5
    road = table.between("a1.W", "a2.N")
    assert timing.duration(road) == Fraction(180, 100) / Fraction("0.04225")


@pytest.mark.parametrize("speed, overheads, words", [
    (0, {}, "not positive"),
    ("-1", {}, "not positive"),
    ("fast", {}, "not a number"),
    (1, {"reverse": 1}, "not a primitive"),
    (1, {"enter_lot": -2}, "negative"),
])
def test_bad_timing_is_refused_with_a_message(speed, overheads, words):
    with pytest.raises(ModelError, match=words):
        Timing(speed, Fraction(1), overheads)


def test_a_step_that_is_no_road_move_is_named():
    table = PrimitiveTable(small_net())
    with pytest.raises(ModelError, match=r"step 2 of the run: 'b.p' -> 'a1.W' is not a road-network move"):
        table.path(["a1.N", "b.p", "a1.W"])
    with pytest.raises(ModelError, match="'nowhere' is not a state"):
        table.between("a1.N", "nowhere")


def test_drawn_path_runs_from_state_to_state_along_the_lane():
    net = bed()
    table = PrimitiveTable(net)
    states = {st.name: st.pos for st in net.states}
    for st in net.states:
        for prim in table.moves(st.name).values():
            pts = path_points(net, prim)
            assert pts[0] == states[prim.src] and pts[-1] == states[prim.dst]
            # No jump: consecutive points of a lane are close (a road's polyline is sampled finely).
            longest = max(math.dist(a, b) for a, b in zip(pts, pts[1:]))
            assert longest < 30, (prim, longest)
