"""Failure probabilities, where a failed primitive ends, and seeded reproducibility."""

from __future__ import annotations

import random
from fractions import Fraction

import pytest

from symplan.errors import ModelError
from symplan.sim import REMARK_5_1, FailureModel, PrimitiveTable, failure_outcome

from sim_fixtures import bed, small_net


def test_the_defaults_are_remark_5_1():
    model = FailureModel.remark_5_1()
    assert model.probability("turn_left") == Fraction(3, 50)
    assert model.probability("turn_right") == Fraction(1, 50)
    assert model.probability("enter_lot") == Fraction(3, 50)
    assert model.probability("leave_lot") == Fraction(1, 50)
    assert model.probability("straight") == model.probability("follow_road") == 0
    assert FailureModel.remark_5_1(turn_left="0.5").probability("turn_left") == Fraction(1, 2)
    assert dict(REMARK_5_1) == dict(model.probabilities)


@pytest.mark.parametrize("kind, p, words", [
    ("turn_left", "1.5", "outside \\[0, 1\\]"),
    ("enter_lot", -0.1, "outside \\[0, 1\\]"),
    ("enter_lot", "often", "not a number"),
    ("u_turn", "0.1", "not a primitive"),
])
def test_bad_probabilities_are_refused(kind, p, words):
    with pytest.raises(ModelError, match=words):
        FailureModel({kind: p})


def test_a_failed_turn_goes_straight_on_and_a_failed_entry_passes_the_lot():
    table = PrimitiveTable(bed())
    for st in bed().states:
        moves = table.moves(st.name)
        for kind, prim in moves.items():
            out = failure_outcome(table, prim)
            if kind in ("turn_left", "turn_right") and "straight" in moves:
                assert out == moves["straight"]
            if kind == "enter_lot":
                assert out == moves["follow_road"]  # drives on along the lane, past the lot
            if kind == "leave_lot":
                assert out is None  # a lot has one exit: a failed exit is a delay
            if out is not None:
                assert out.src == prim.src and out.dst != prim.dst


def test_at_a_t_junction_a_failed_turn_turns_the_other_way():
    table = PrimitiveTable(small_net())
    left = table.between("a1.W", "a2.N")  # a1 has no west arm: no straight-on from a1.W
    assert left.kind == "turn_left"
    assert failure_outcome(table, left).kind == "turn_right"


def test_draws_come_only_from_the_rng_passed_in():
    table = PrimitiveTable(bed())
    prim = next(p for st in bed().states for p in table.moves(st.name).values() if p.kind == "turn_left")
    model = FailureModel({"turn_left": "0.5"})
    a = [model.fails(prim, k, random.Random(7)) for k in range(3)]
    draws = random.Random(11)
    b = [model.fails(prim, k, draws) for k in range(200)]
    draws = random.Random(11)
    assert b == [model.fails(prim, k, draws) for k in range(200)]
    assert a == [a[0]] * 3 and 60 < sum(b) < 140
    assert not FailureModel({}).fails(prim, 0, None)  # a primitive that cannot fail draws nothing
