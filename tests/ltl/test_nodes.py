"""Formula nodes are immutable values: structural equality and hash, a readable repr, pickling."""

from __future__ import annotations

import copy
import pickle
from dataclasses import FrozenInstanceError

import pytest

from symplan.ltl.parse import parse
from symplan.ltl.syntax import And, Const, Finally, Globally, Not, Or, Prop, Until


def test_equal_structure_is_equal_and_hashes_alike():
    a, b = parse("G (a -> X (!b U c))"), parse("G (a -> X (!b U c))")
    assert a == b and hash(a) == hash(b) and a is not b
    assert Until(Prop("a"), Prop("b")) != Until(Prop("b"), Prop("a"))
    assert Finally(Prop("a")) != Globally(Prop("a"))  # the same fields, another operator


def test_repr_names_the_fields():
    assert repr(parse("a U !b")) == "Until(left=Prop(name='a'), right=Not(arg=Prop(name='b')))"
    assert repr(Const(True)) == "Const(value=True)"


def test_nodes_cannot_change():
    p = Prop("a")
    with pytest.raises(FrozenInstanceError):
        p.name = "b"  # type: ignore[misc]
    with pytest.raises(FrozenInstanceError):
        del p.name  # type: ignore[misc]
    with pytest.raises(AttributeError):
        p.other = 1  # type: ignore[attr-defined]


def test_constructors_check_their_arguments():
    with pytest.raises(ValueError, match="non-empty name"):
        Prop("")
    with pytest.raises(ValueError, match="at least two"):
        And((Prop("a"),))
    with pytest.raises(TypeError, match="takes 2"):
        Until(Prop("a"))  # type: ignore[call-arg]


def test_pickle_and_copy_give_equal_formulas():
    f = parse("GF (g1 | g2) & G (u -> X (!u U (g1 | g2))) & (a W b) & (a M b)")
    for g in (pickle.loads(pickle.dumps(f)), copy.deepcopy(f), copy.copy(f)):
        assert g == f and hash(g) == hash(f) and str(g) == str(f)
    assert isinstance(pickle.loads(pickle.dumps(Or((Not(Prop("a")), Prop("b"))))), Or)
