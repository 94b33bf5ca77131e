"""Reductions of Büchi automata keep the language: reduced vs unreduced on random lassos."""

from __future__ import annotations

import random

import pytest

from symplan.automata.buchi import Buchi
from symplan.automata.reduce import (
    Graph, from_buchi, merge_parallel, new_manager, reduce, simulation_reduce, to_buchi, trim,
)
from symplan.ltl.normal import nnf
from symplan.ltl.parse import parse
from symplan.ltl.syntax import TRUE, Not, Prop, conj, props
from symplan.ltl.translate.alternating import build_alternating
from symplan.ltl.translate.degeneralize import degeneralize
from symplan.ltl.translate.generalized import build_generalized
from tests.ltl.ltl_random import random_formula, random_lasso, random_names

a, b = Prop("a"), Prop("b")


def unreduced(f) -> Graph:
    """Return the plain Gastin–Oddoux automaton of ``f``, degeneralized, with no reduction."""
    ap = tuple(sorted(props(f)))
    bdd = new_manager(ap)
    gba = build_generalized(build_alternating(nnf(f), ap, bdd, 5000), 5000)
    g = Graph(bdd, ap, len(gba.states), gba.initial, gba.edges, gba.num_marks, None)
    return degeneralize(g, 100000)


def raw_buchi(g: Graph) -> Buchi:
    """Return ``g`` as a Buchi keeping every state, even dead ones (no trimming)."""
    return to_buchi(g)


@pytest.mark.parametrize("seed", range(6))
def test_reductions_keep_the_language(seed):
    rng = random.Random(1000 + seed)
    for _ in range(40):
        names = ("a", "b", "c")[: rng.randint(2, 3)]
        f = random_formula(rng, names, rng.randint(1, 4))
        g = unreduced(f)
        before = raw_buchi(g)
        after = to_buchi(simulation_reduce(g))
        again = reduce(before)
        assert after.num_states <= before.num_states
        for _ in range(25):
            prefix, cycle = random_lasso(rng, names)
            want = before.accepts_lasso(prefix, cycle)
            assert after.accepts_lasso(prefix, cycle) == want, f"seed {seed}: {f} {prefix} {cycle}"
            assert again.accepts_lasso(prefix, cycle) == want, f"seed {seed}: reduce({f})"


@pytest.mark.parametrize("seed", range(3))
def test_reductions_keep_the_language_of_odd_names(seed):
    # Propositions named like the reductions' own BDD variables (_acc, _init, _c0, _m1) or
    # needing quotes go through from_buchi / reduce / to_buchi unchanged in meaning.
    rng = random.Random(3000 + seed)
    for _ in range(25):
        names = random_names(rng)
        f = random_formula(rng, names, rng.randint(1, 4))
        before = raw_buchi(unreduced(f))
        again = reduce(before)
        for _ in range(25):
            prefix, cycle = random_lasso(rng, names)
            assert again.accepts_lasso(prefix, cycle) == before.accepts_lasso(prefix, cycle), (
                f"seed {seed}: reduce({f}) on {prefix} {cycle}"
            )


def test_reduce_keeps_a_proposition_named_like_the_acceptance_flag():
    acc, init = Prop("_acc"), Prop("_init")
    # q0 loops anywhere; q1 (accepting) loops on _acc and is entered on _init.
    bu = Buchi(("q0", "q1"), {0}, {1}, ((0, TRUE, 0), (0, init, 1), (1, acc, 1)), ap={"_acc", "_init"})
    r = reduce(bu)
    assert r.accepts_lasso([frozenset({"_init"})], [frozenset({"_acc"})])
    assert not r.accepts_lasso([frozenset({"_init"})], [frozenset({"_acc"}), frozenset()])
    assert not r.accepts_lasso([], [frozenset({"_acc"})])


def test_guard_with_thousands_of_variables_converts():
    # One cube over 1500 propositions: the cover recursion is one level per variable.
    names = [f"v{i}" for i in range(1500)]
    guard = conj(*(Prop(n) for n in names))
    r = reduce(Buchi(("q0",), {0}, {0}, ((0, guard, 0),), ap=set(names)))
    assert r.num_states == 1 and set(r.edges[0][1].args) == set(guard.args)


def test_duplicate_states_merge_and_dead_states_go():
    # q0 -a-> q1, q0 -a-> q2 where q1 and q2 are the same accepting loop on b; q3 is dead.
    bu = Buchi(
        names=("q0", "q1", "q2", "q3"), initial={0}, accepting={1, 2},
        edges=((0, a, 1), (0, a, 2), (1, b, 1), (2, b, 2), (0, Not(a), 3)), ap={"a", "b"},
    )
    r = reduce(bu)
    assert r.num_states == 2 and r.num_transitions == 2
    assert r.accepts_lasso([frozenset({"a"})], [frozenset({"b"})])
    assert not r.accepts_lasso([frozenset()], [frozenset({"b"})])


def test_parallel_edges_become_one_guard():
    bu = Buchi(("q0",), {0}, {0}, ((0, a, 0), (0, Not(a), 0)), ap={"a"})
    r = reduce(bu)
    assert r.edges == ((0, TRUE, 0),)


def test_no_accepting_cycle_gives_no_states():
    bu = Buchi(("q0", "q1"), {0}, {1}, ((0, a, 1), (0, b, 0)), ap={"a", "b"})
    assert reduce(bu).num_states == 0


def test_trim_keeps_the_states_leading_to_acceptance():
    g = from_buchi(Buchi(("q0", "q1", "q2"), {0}, {2}, ((0, a, 1), (1, b, 2), (2, TRUE, 2))))
    assert trim(merge_parallel(g)).num_states == 3


def test_guards_are_small_sums_of_products():
    f = parse("G((a | b) -> X c)")
    out = reduce(to_buchi(unreduced(f)))
    for _, guard, _ in out.edges:
        assert len(str(guard)) < 40, guard
