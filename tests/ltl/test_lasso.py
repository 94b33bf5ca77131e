"""The lasso semantics: hand-worked cases for every operator, and a brute-force definition."""

from __future__ import annotations

import random

import pytest

from ltl_random import random_formula, random_lasso
from symplan.ltl.lasso import LassoWord, holds_on_lasso
from symplan.ltl.parse import parse
from symplan.ltl.syntax import (
    And, Const, Equiv, Finally, Globally, Implies, Next, Not, Or, Prop, Release, StrongRelease,
    Until, WeakUntil, Xor,
)

A, B = frozenset("a"), frozenset("b")
AB, NONE = frozenset("ab"), frozenset()

# (formula, prefix, cycle, expected), each worked out by hand from the definitions.
CASES = [
    # a · b · (∅ b)... : prefix [a], cycle [b, ∅]
    ("a", [A], [B, NONE], True),
    ("b", [A], [B, NONE], False),
    ("true", [A], [B, NONE], True),
    ("false", [A], [B, NONE], False),
    ("!b", [A], [B, NONE], True),
    ("a & !b", [A], [B, NONE], True),
    ("a & b", [A], [B, NONE], False),
    ("b | a", [A], [B, NONE], True),
    ("a xor b", [A], [B, NONE], True),
    ("a xor !b", [A], [B, NONE], False),
    ("b -> a", [A], [B, NONE], True),
    ("a -> b", [A], [B, NONE], False),
    ("a <-> b", [A], [B, NONE], False),
    ("a <-> !b", [A], [B, NONE], True),
    ("X b", [A], [B, NONE], True),
    ("X X b", [A], [B, NONE], False),
    ("X X X b", [A], [B, NONE], True),  # the last position steps back to the cycle's start
    ("F b", [A], [B, NONE], True),
    ("G b", [A], [B, NONE], False),
    ("G F b", [A], [B, NONE], True),
    ("F G b", [A], [B, NONE], False),
    ("F G !a", [A], [B, NONE], True),
    ("a U b", [A], [B, NONE], True),
    ("b U a", [A], [B, NONE], True),
    ("!a U b", [A], [B, NONE], False),
    # a^ω
    ("G a", [], [A], True),
    ("F !a", [], [A], False),
    ("a U b", [], [A], False),
    ("a W b", [], [A], True),
    ("b R a", [], [A], True),
    ("b M a", [], [A], False),
    ("a M a", [], [A], True),
    ("G F a & F G a", [], [A], True),
    # a a b^ω
    ("a U b", [A, A], [B], True),
    ("a W b", [A, A], [B], True),
    ("G a", [A, A], [B], False),
    ("a U (a & b)", [A, A], [B], False),
    ("b R a", [A, A], [B], False),  # a must also hold where b first holds
    ("a R b", [A, A], [B], False),
    ("b M (a | b)", [A, A], [B], True),
    ("a M b", [A, A], [B], False),
    ("(a | b) R !false", [A, A], [B], True),
    ("X X b & F G b & !G F a", [A, A], [B], True),
    # ∅ (a b)^ω
    ("G F a & G F b", [NONE], [A, B], True),
    ("G (a -> X b) & G (b -> X a)", [NONE], [A, B], True),
    ("G (a | b)", [NONE], [A, B], False),
    ("X G (a | b)", [NONE], [A, B], True),
    ("F (a & b)", [NONE], [A, B], False),
    ("a U b", [NONE], [A, B], False),
    ("(a | !b) U b", [NONE], [A, B], True),
    ("X (a U b)", [NONE], [A, B], True),
    ("X (b R a)", [NONE], [A, B], False),
    ("X (b M a)", [NONE], [A, B], False),  # a fails where b first holds
    ("X (b M (a | b))", [NONE], [A, B], True),
    ("X (b W a)", [NONE], [A, B], True),
    ("X X (b W a)", [NONE], [A, B], True),
    ("G (b W a)", [NONE], [A, B], False),
    ("X G (b W a)", [NONE], [A, B], True),
    ("X G (a W b)", [NONE], [A, B], True),
    ("X G (a U b) & X G (b U a)", [NONE], [A, B], True),
    ("G (ab <-> a & b)", [NONE], [AB], False),
]


@pytest.mark.parametrize("text, prefix, cycle, expected", CASES)
def test_hand_worked_cases(text, prefix, cycle, expected):
    assert holds_on_lasso(parse(text), prefix, cycle) is expected


def test_every_node_type_is_covered_by_the_hand_cases():
    kinds = {type(g) for text, *_ in CASES for g in _nodes(parse(text))}
    assert kinds >= {Const, Prop, Not, And, Or, Xor, Implies, Equiv, Next, Finally, Globally,
                     Until, Release, WeakUntil, StrongRelease}


def _nodes(f):
    yield f
    for c in f.children():
        yield from _nodes(c)


def test_positions_other_than_the_start():
    word = LassoWord([NONE], [A, B])
    a = Prop("a")
    assert [word.holds(a, i) for i in range(3)] == [False, True, False]
    assert [word.holds(Next(a), i) for i in range(3)] == [True, False, True]


def test_a_long_lasso():
    n = 20000
    cycle = [A] * (n - 1) + [B]
    assert holds_on_lasso(parse("G(a U b) & G F b & G(a -> X(a U b))"), [A, A], cycle)
    assert not holds_on_lasso(parse("F G a"), [NONE, A], cycle)
    word = LassoWord([NONE], cycle)
    assert not word.holds(parse("X(a U (a & b))"))
    assert word.holds(parse("!b U b")) and not word.holds(parse("b R !b"))  # b R !b = G !b


def test_letters_may_be_any_iterables_of_names():
    assert holds_on_lasso(parse("a U b"), [["a"], {"a"}], [("b",)])


def test_an_empty_cycle_is_rejected():
    with pytest.raises(ValueError, match="cycle"):
        holds_on_lasso(Prop("a"), [A], [])


def test_a_position_outside_the_lasso_is_rejected():
    with pytest.raises(ValueError, match="position 3"):
        LassoWord([A], [B, A]).holds(Prop("a"), 3)


# ---------------------------------------------------------------------------------------
# A brute-force definition: the textbook semantics on the infinite word, with each
# quantifier over future positions cut at a horizon one period past max(i, |prefix|); that
# suffices because every subformula's truth is periodic from |prefix| on with period |cycle|.


def brute(f, prefix, cycle):
    letters = [frozenset(x) for x in (*prefix, *cycle)]
    p, c, n = len(prefix), len(cycle), len(prefix) + len(cycle)
    memo = {}

    def canon(j):
        return j if j < n else p + (j - p) % c

    def window(i):
        return range(i, max(i, p) + c)

    def at(g, i):
        i = canon(i)
        key = (g, i)
        if key not in memo:
            memo[key] = sem(g, i)
        return memo[key]

    def until(a, b, i):
        return any(at(b, j) and all(at(a, k) for k in range(i, j)) for j in window(i))

    def release(a, b, i):
        return all(at(b, j) or any(at(a, k) for k in range(i, j)) for j in window(i))

    def sem(g, i):
        if isinstance(g, Const):
            return g.value
        if isinstance(g, Prop):
            return g.name in letters[i]
        if isinstance(g, Not):
            return not at(g.arg, i)
        if isinstance(g, And):
            return all(at(a, i) for a in g.args)
        if isinstance(g, Or):
            return any(at(a, i) for a in g.args)
        if isinstance(g, Next):
            return at(g.arg, i + 1)
        if isinstance(g, Finally):
            return any(at(g.arg, j) for j in window(i))
        if isinstance(g, Globally):
            return all(at(g.arg, j) for j in window(i))
        a, b = g.left, g.right
        if isinstance(g, Xor):
            return at(a, i) != at(b, i)
        if isinstance(g, Implies):
            return not at(a, i) or at(b, i)
        if isinstance(g, Equiv):
            return at(a, i) == at(b, i)
        if isinstance(g, Until):
            return until(a, b, i)
        if isinstance(g, Release):
            return release(a, b, i)
        if isinstance(g, WeakUntil):  # (a U b) | G a
            return until(a, b, i) or all(at(a, j) for j in window(i))
        if isinstance(g, StrongRelease):  # (a R b) & F a
            return release(a, b, i) and any(at(a, j) for j in window(i))
        raise TypeError(type(g).__name__)

    return [at(f, i) for i in range(n)]


@pytest.mark.parametrize("seed", range(8))
def test_fixpoints_agree_with_the_brute_definition(seed):
    rng = random.Random(seed)
    names = ("a", "b", "c")[: 2 + seed % 2]
    longer = seed >= 4  # long runs of a letter exercise the carries of the closed-form U
    for k in range(80):
        f = random_formula(rng, names, 4)
        for _ in range(4):
            prefix, cycle = random_lasso(rng, names, *((6, 9) if longer else (3, 4)))
            word = LassoWord(prefix, cycle)
            got = [word.holds(f, i) for i in range(len(prefix) + len(cycle))]
            assert got == brute(f, prefix, cycle), (
                f"seed {seed}, formula #{k}: {f}  on  {prefix} ({cycle})^ω")
