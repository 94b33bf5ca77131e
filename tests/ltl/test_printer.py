"""The Spot and SPIN printers: minimal parentheses, quoting, and round trips through ``parse``."""

from __future__ import annotations

import random

import pytest

from ltl_random import random_formula, random_lasso
from symplan.ltl.lasso import LassoWord
from symplan.ltl.parse import parse
from symplan.ltl.printer import to_spin, to_spot
from symplan.ltl.syntax import (
    FALSE, TRUE, And, Equiv, Finally, Globally, Implies, Next, Not, Or, Prop, Release,
    StrongRelease, Until, WeakUntil, Xor,
)

a, b, c = Prop("a"), Prop("b"), Prop("c")

SPOT = [
    (parse("a U b U c"), "a U b U c"),
    (Until(Until(a, b), c), "(a U b) U c"),
    (And((a, And((b, c)))), "a & (b & c)"),  # built by hand: the parser would flatten it
    (Or((And((a, b)), c)), "a & b | c"),
    (And((Or((a, b)), c)), "(a | b) & c"),
    (Implies(a, Implies(b, c)), "a -> b -> c"),
    (Implies(Implies(a, b), c), "(a -> b) -> c"),
    (Equiv(a, Implies(b, c)), "a <-> b -> c"),
    (Xor(Xor(a, b), c), "a xor b xor c"),
    (Xor(a, Xor(b, c)), "a xor (b xor c)"),
    (Or((Xor(a, b), c)), "a xor b | c"),
    (Xor(Or((a, b)), c), "(a | b) xor c"),
    (Not(Until(a, b)), "!(a U b)"),
    (Until(Not(a), b), "!a U b"),
    (And((Until(a, b), c)), "a U b & c"),
    (Globally(Finally(a)), "GFa"),
    (Next(Not(a)), "X!a"),
    (Globally(Implies(a, Finally(b))), "G(a -> Fb)"),
    (Finally(Prop("alse")), "F alse"),  # not "False", the constant
    (Next(TRUE), "X true"),
    (And((TRUE, FALSE)), "true & false"),
    (WeakUntil(a, StrongRelease(b, c)), "a W b M c"),
    (Release(a, b), "a R b"),
    (Prop("a b"), '"a b"'),
    (Prop("Upload"), '"Upload"'),
    (Prop("xor"), '"xor"'),
    (Prop("TRUE"), '"TRUE"'),
    (Prop('say "hi" \\'), '"say \\"hi\\" \\\\"'),
]


@pytest.mark.parametrize("f, text", SPOT)
def test_spot_printer_uses_the_fewest_parentheses(f, text):
    assert to_spot(f) == text
    assert str(f) == text


SPIN = [
    ("G(a -> F b)", "[](a -> <>b)"),
    ("X a", "X a"),
    ("a & b | c", "(a && b) || c"),  # SPIN gives && and || one level: keep them apart
    ("a U b U c", "a U (b U c)"),     # SPIN reads U left-associatively
    ("a -> b -> c", "a -> (b -> c)"),
    ("a & b & !c", "a && b && !c"),
    ("a R b", "a V b"),
    ("a W b", "(a U b) || []a"),
    ("a M b", "(a V b) && <>a"),
    ("a xor b", "!(a <-> b)"),
    ("GF(u1 | u2)", "[]<>(u1 || u2)"),
    ('F "a b"', '<>"a b"'),
]


@pytest.mark.parametrize("text, spin", SPIN)
def test_spin_printer(text, spin):
    assert to_spin(parse(text)) == spin


def spin_rewrites(f):
    """Apply to_spin's documented rewrites of xor, W and M, everywhere in ``f``."""
    kids = tuple(spin_rewrites(k) for k in f.children())
    if isinstance(f, Xor):
        return Not(Equiv(*kids))
    if isinstance(f, WeakUntil):
        return Or((Until(*kids), Globally(kids[0])))
    if isinstance(f, StrongRelease):
        return And((Release(*kids), Finally(kids[0])))
    if isinstance(f, (And, Or)):
        return type(f)(kids)
    if not kids:
        return f
    return type(f)(*kids)


NAMES = ("a", "b", "c", "alse", "xor", "Up", "a b", 'q"t', "true", "p.1", "_")


@pytest.mark.parametrize("seed", range(5))
def test_random_formulas_round_trip_through_both_printers(seed):
    rng = random.Random(seed)
    for k in range(120):
        f = random_formula(rng, NAMES, 5)
        spot = to_spot(f)
        assert parse(spot) == f, f"seed {seed}, formula #{k}: {spot!r}"
        spin = to_spin(f)
        assert parse(spin) == parse(to_spot(spin_rewrites(f))), f"seed {seed}, #{k}: {spin!r}"


@pytest.mark.parametrize("seed", range(3))
def test_spin_rewrites_keep_the_meaning(seed):
    rng = random.Random(100 + seed)
    names = ("a", "b", "c")
    for k in range(100):
        f = random_formula(rng, names, 4)
        g = parse(to_spin(f))
        for _ in range(3):
            word = LassoWord(*random_lasso(rng, names))
            assert word.holds(f) == word.holds(g), f"seed {100 + seed}, #{k}: {f} vs {g}"


def test_deep_formulas_round_trip():
    f = a
    for i in range(300):
        f = Until(Prop(f"p{i}"), f) if i % 2 else Next(f)
    assert parse(to_spot(f)) == f
