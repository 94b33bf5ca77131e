"""NNF and the simplifier: the node set, each law, and soundness on random formulas × lassos."""

from __future__ import annotations

import random

import pytest

from ltl_random import random_formula, random_lasso
from symplan.ltl.lasso import LassoWord
from symplan.ltl.normal import is_eventual, is_universal, nnf, simplify, size
from symplan.ltl.parse import parse
from symplan.ltl.syntax import (
    And, Const, Finally, Globally, Next, Not, Or, Prop, Release, Until, subformulas,
)

NNF_NODES = (Const, Prop, And, Or, Next, Finally, Globally, Until, Release)


def is_nnf(f) -> bool:
    return all(isinstance(g, NNF_NODES) or (isinstance(g, Not) and isinstance(g.arg, Prop))
               for g in subformulas(f))


NNF = [
    ("!(a & b)", "!a | !b"),
    ("!(a | !b)", "!a & b"),
    ("!!a", "a"),
    ("!X a", "X!a"),
    ("!F a", "G!a"),
    ("!G a", "F!a"),
    ("!(a U b)", "!a R !b"),
    ("!(a R b)", "!a U !b"),
    ("a W b", "b R (a | b)"),
    ("!(a W b)", "!b U (!a & !b)"),
    ("a M b", "b U (a & b)"),
    ("!(a M b)", "!b R (!a | !b)"),
    ("a -> b", "!a | b"),
    ("!(a -> b)", "a & !b"),
    ("a <-> b", "a & b | !a & !b"),
    ("!(a <-> b)", "a & !b | !a & b"),
    ("a xor b", "a & !b | !a & b"),
    ("!(a xor b)", "a & b | !a & !b"),
    ("!true", "false"),
]


@pytest.mark.parametrize("text, expected", NNF)
def test_nnf_pushes_negations_to_the_propositions(text, expected):
    assert nnf(parse(text)) == parse(expected)


SIMPLIFY = [
    ("F F a", "F a"), ("G G a", "G a"), ("G F G a", "F G a"), ("F G F a", "G F a"),
    ("F a | F b", "F(a | b)"), ("G a & G b", "G(a & b)"),
    ("X true", "true"), ("X false", "false"), ("F false", "false"), ("G true", "true"),
    ("a U a", "a"), ("a R a", "a"), ("true U a", "F a"), ("false R a", "G a"),
    ("a U true", "true"), ("false U a", "a"), ("a R false", "false"), ("true R a", "a"),
    ("a U (a U b)", "a U b"), ("(a U b) U b", "a U b"), ("a R (a R b)", "a R b"),
    ("X a U X b", "X(a U b)"), ("X a R X b", "X(a R b)"),
    ("X a & X b", "X(a & b)"), ("X a | X b", "X(a | b)"),
    ("F X a", "X F a"), ("G X a", "X G a"),
    ("F(a U b)", "F b"), ("G(a R b)", "G b"),
    ("F G a & F G b", "F G(a & b)"), ("G F a | G F b", "G F(a | b)"),
    ("(a U b) & (c U b)", "(a & c) U b"), ("(a U b) | (a U c)", "a U (b | c)"),
    ("(a R b) | (c R b)", "(a | c) R b"), ("(a R b) & (a R c)", "a R (b & c)"),
    # pure eventualities and purely universal formulas
    ("b U F a", "F a"), ("b U G F a", "G F a"), ("b R G a", "G a"), ("X G F a", "G F a"),
    ("X F G a", "F G a"), ("G(F a | F G b)", "G F(a | G b)"), ("G(a | F b)", "G(a | F b)"),
    # Boolean simplification
    ("a & true", "a"), ("a | true", "true"), ("a & a", "a"), ("a & !a", "false"),
    ("a | !a", "true"), ("F a & G !a", "false"), ("a & (a | b)", "a"), ("a | (a & b)", "a"),
    ("!(a -> a)", "false"),
]


@pytest.mark.parametrize("text, expected", SIMPLIFY)
def test_each_law(text, expected):
    assert simplify(parse(text)) == parse(expected)


def test_gf_conjunctions_are_not_merged_into_one_gf():
    # GF a & GF b is not GF(a & b): the simplifier must keep both eventualities apart.
    f = simplify(parse("G F a & G F b"))
    word = LassoWord([], [{"a"}, {"b"}])
    assert word.holds(f)
    assert not word.holds(parse("G F (a & b)"))


def test_syntactic_classes():
    assert is_eventual(parse("F a")) and is_eventual(parse("G F a")) and is_eventual(parse("b U F a"))
    assert not is_eventual(parse("a")) and not is_eventual(parse("G a"))
    assert is_universal(parse("G a")) and is_universal(parse("F G a")) and is_universal(parse("b R G a"))
    assert not is_universal(parse("F a")) and not is_universal(parse("a U b"))


def test_size_counts_nodes():
    assert size(parse("a")) == 1
    assert size(parse("G(a -> F b)")) == 5
    assert size(parse("a & b & c")) == 4


def test_simplify_never_grows_the_paper_missions():
    # mission D (paper section 5.2), formula (1) form
    f = parse("GF g1 & GF g2 & GF g3 & GF (u1 | u2) & G((u1 | u2) -> X((!u1 & !u2) U (g1 | g2 | g3)))"
              " & G((g1 | g2 | g3) -> X(!(g1 | g2 | g3) U (u1 | u2)))")
    g = simplify(f)
    assert is_nnf(g) and size(g) <= size(nnf(f))


@pytest.mark.parametrize("seed", range(10))
def test_nnf_and_simplify_are_sound_on_random_lassos(seed):
    rng = random.Random(1000 + seed)
    names = ("a", "b", "c")[: 2 + seed % 2]
    for k in range(60):
        f = random_formula(rng, names, 4)
        n, s = nnf(f), simplify(f)
        where = f"seed {1000 + seed}, formula #{k}: {f}"
        assert is_nnf(n), where
        assert is_nnf(s), where
        assert simplify(s) == s, f"{where}: simplify is not idempotent: {s} -> {simplify(s)}"
        for _ in range(6):
            prefix, cycle = random_lasso(rng, names)
            word = LassoWord(prefix, cycle)
            truth = word.holds(f)
            assert word.holds(n) == truth, f"{where}: nnf {n} on {prefix} ({cycle})^ω"
            assert word.holds(s) == truth, f"{where}: simplify {s} on {prefix} ({cycle})^ω"


@pytest.mark.parametrize("seed", range(4))
def test_simplify_is_sound_on_formulas_rich_in_laws(seed):
    # Small alphabets and shallow formulas make the laws' patterns (X a U X b, F u & F u, ...)
    # frequent, so every rewrite is exercised against the lasso semantics.
    rng = random.Random(2000 + seed)
    names = ("a", "b")
    for k in range(150):
        f = random_formula(rng, names, 3)
        f = And((f, random_formula(rng, names, 3))) if k % 2 else Or((f, random_formula(rng, names, 3)))
        s = simplify(f)
        for _ in range(5):
            prefix, cycle = random_lasso(rng, names, 2, 3)
            word = LassoWord(prefix, cycle)
            assert word.holds(s) == word.holds(f), (
                f"seed {2000 + seed}, formula #{k}: {f} -> {s} on {prefix} ({cycle})^ω")
