"""The translator's shortcuts: each must leave the automaton (or the score it is chosen by) as it was."""

from __future__ import annotations

import random
from itertools import permutations

import pytest

from symplan.automata.bddvars import aux
from symplan.automata.letters import LetterSets
from symplan.automata.limits import Work
from symplan.automata.reduce import (
    Graph, _acceptance_sig, new_manager, reverse_reduce, simulation_reduce, to_buchi, trim,
)
from symplan.automata.simulation import SimulationMemo, TooCostly, simulation_classes
from symplan.ltl.normal import nnf, simplify
from symplan.ltl.lasso import LassoWord
from symplan.ltl.parse import parse
from symplan.ltl.syntax import Formula, props
from symplan.ltl.translate import split_globally
from symplan.ltl.translate.alternating import build_alternating
from symplan.ltl.translate.degeneralize import _PlainSizes, degeneralize, drop_implied_marks, reorder_marks
from symplan.ltl.translate.generalized import build_generalized
from symplan.workloads.cases import load_missions

from ltl_random import random_formula, random_lasso

MISSIONS = {m.case: m.formula for m in load_missions().cases}


def reduced_generalized(f: Formula) -> Graph:
    """Return the generalized automaton the translator degeneralizes (as ``translate`` builds it)."""
    ap = tuple(sorted(props(f)))
    g0 = split_globally(nnf(simplify(nnf(f))))
    bdd = new_manager(ap)
    gba = build_generalized(build_alternating(g0, ap, bdd, 5000), 5000)
    g = Graph(bdd, ap, len(gba.states), gba.initial, gba.edges, gba.num_marks, None)
    return trim(drop_implied_marks(simulation_reduce(g, reverse=False)))


def formulas() -> list[Formula]:
    rng = random.Random(11)
    out = [parse(t) for t in MISSIONS.values()]
    out += [parse("GF a & GF b & G(a -> X(!a U b))"), parse("G(a -> F b) & G(c -> F d) & GF e")]
    out += [random_formula(rng, ("a", "b", "c"), rng.randint(2, 4)) for _ in range(60)]
    return out


@pytest.mark.parametrize("f", formulas(), ids=str)
def test_plain_size_is_the_trimmed_plain_degeneralization(f):
    # The ranking counts the states the plain construction builds; on a trimmed generalized
    # automaton every one of them is useful, so the count is the size trim leaves.
    g = reduced_generalized(f)
    if g.num_marks == 0 or g.num_states == 0:
        return
    sizer = _PlainSizes(g, 5000, Work(5000))
    for order in list(permutations(range(g.num_marks)))[:12]:
        for enter in (False, True):
            h = degeneralize(reorder_marks(g, order), 5000, enter)
            assert sizer.size(order, enter) == h.num_states == trim(h).num_states, (order, enter)


def test_a_remembered_simulation_returns_and_charges_what_it_did():
    g = trim(degeneralize(reduced_generalized(parse(MISSIONS["E"])), 5000))
    sig = _acceptance_sig(g, aux("acc"))
    memo: SimulationMemo = {}
    spent = []
    results = []
    for _ in range(2):
        work = Work(5000)
        results.append(simulation_classes(g.bdd, g.num_states, g.edges, g.num_marks, sig, work, memo))
        spent.append(work.used)
    assert len(memo) == 1
    assert results[0] == results[1] == simulation_classes(g.bdd, g.num_states, g.edges, g.num_marks, sig)
    assert spent[0] == spent[1] > 0
    # Too little work left for the steps it took: computed again (and given up), as without a memo.
    work = Work(5000)
    work.used = work.limit - 2 * spent[0] + 2
    with pytest.raises(TooCostly):
        simulation_classes(g.bdd, g.num_states, g.edges, g.num_marks, sig, work, memo)


def simulation_inputs(g: Graph, reverse: bool) -> tuple[int, list, list]:
    """Return (states, edges, state signatures) as ``direct_reduce`` or ``reverse_reduce`` simulates ``g``."""
    sig = _acceptance_sig(g, aux("acc"))
    if not reverse:
        return g.num_states, list(g.edges), sig
    g.bdd.declare(aux("init"))
    flag = g.bdd.var(aux("init"))
    edges = [(d, lb & ~flag, m, s) for s, lb, m, d in g.edges]
    edges += [(i, flag, 0, g.num_states) for i in g.initial]
    return g.num_states + 1, edges, sig + [g.bdd.false]


@pytest.mark.parametrize("f", formulas(), ids=str)
def test_letter_sets_simulate_as_the_bdds_do(f):
    # The same preorder, and the classes numbered the same way, by both refinements.
    g = reduced_generalized(f)
    if g.num_states == 0:
        return
    h = trim(degeneralize(g, 5000))
    for reverse in (False, True):
        n, edges, sig = simulation_inputs(h, reverse)
        by_bdds = simulation_classes(h.bdd, n, edges, 0, sig)
        assert LetterSets.of(h.bdd, (lb for _, lb, _, _ in edges)) is not None  # the letters' way is taken
        by_letters = simulation_classes(h.bdd, n, edges, 0, sig, by_letters=True)
        assert by_letters == by_bdds, reverse


@pytest.mark.parametrize("seed", range(4))
def test_reductions_on_letter_sets_keep_the_language(seed):
    # The reverse simulation's quotient (letter sets) and a whole reduction sharing a memo,
    # each checked against the formula's semantics on random lassos.
    rng = random.Random(300 + seed)
    for _ in range(20):
        names = ("a", "b", "c")[: rng.randint(2, 3)]
        f = random_formula(rng, names, rng.randint(2, 4))
        g = reduced_generalized(f)
        if g.num_states == 0:
            continue
        h = trim(degeneralize(g, 5000))
        memo: SimulationMemo = {}
        reduced = [to_buchi(trim(reverse_reduce(h))), to_buchi(simulation_reduce(h, memo=memo)),
                   to_buchi(simulation_reduce(h, memo=memo))]
        assert reduced[1] == reduced[2]  # the memo's answers are those computed
        for _ in range(25):
            prefix, cycle = random_lasso(rng, names)
            want = LassoWord(prefix, cycle).holds(f)
            for b in reduced:
                assert b.accepts_lasso(prefix, cycle) == want, (seed, str(f), prefix, cycle)
