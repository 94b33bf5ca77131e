"""The backward searches toward F saturate the automaton's components one at a time: same sets, any order.

``fixpoints.until`` with ``stages`` computes the least fixpoint group by group and then over the
whole region, so its answer cannot depend on the groups; ``Product.acceptance_stages`` orders them
so that the last pass finds nothing. Both are held here against the plain search, on seeded
random systems and automata and on a team, with the groups in their order and reversed.
"""

from __future__ import annotations

import random

import pytest

from symplan.automata.buchi import Buchi
from symplan.automata.components import sccs
from symplan.ltl.syntax import TRUE, Not, Prop
from symplan.symbolic.encoding import ExplicitEncoding
from symplan.symbolic.fixpoints import _saturate, fair_states, until
from symplan.symbolic.layout import BUCHI, Layout
from symplan.symbolic.manager import Manager
from symplan.symbolic.product import Product, acceptance_stages
from symplan.symbolic.team_encoding import TeamEncoding
from symplan.systems.grid import GridView, grid_spec
from symplan.team.model import team_of
from tests.symbolic.random_instances import random_buchi, random_system

P = Prop("p")


def product(system, automaton: Buchi, pi=P) -> Product:
    encoding = system if isinstance(system, TeamEncoding) else ExplicitEncoding(system)
    mgr = Manager("cudd")
    layout = Layout(mgr.bdd, encoding.fields, automaton.num_states, bit_order=encoding.bit_order)
    return Product(mgr, layout, encoding, automaton, pi)


def members(p: Product, group) -> set[int]:
    """Return the automaton states a stage holds."""
    cur = p.layout.cur(BUCHI)
    return {b for b in range(2 ** len(cur.bits)) if group & cur.eq_const(b) != p.mgr.false}


def test_sccs_are_numbered_sinks_first() -> None:
    # 0 -> 1 <-> 2 -> 3: the sink {3} first, then {1, 2}, then {0}
    comp = sccs(4, [[1], [2], [1, 3], []])
    assert comp[1] == comp[2] and len(set(comp)) == 3
    assert comp[3] < comp[1] < comp[0]


def test_a_chain_of_waits_is_staged_from_f_backwards() -> None:
    # the degeneralized GF a & GF b & GF c: wait for a, then b, then c, then accept and start again
    a, b, c = Prop("a"), Prop("b"), Prop("c")
    edges = [(0, Not(a), 0), (0, a, 1), (1, Not(b), 1), (1, b, 2), (2, Not(c), 2), (2, c, 3), (3, TRUE, 0)]
    aut = Buchi(("w_a", "w_b", "w_c", "acc"), {0}, {3}, edges, frozenset({"a", "b", "c"}))
    ts = random_system(random.Random(1))
    p = product(ts, aut)
    assert [members(p, g) for g in acceptance_stages(aut, p.layout)] == [{3}, {2}, {1}, {0}]
    assert p.acceptance_stages == ()  # one system: the plain search (SystemEncoding.components)


@pytest.mark.parametrize("seed", range(120))
def test_staged_searches_equal_the_plain_ones(seed: int) -> None:
    rng = random.Random(seed)
    ts, aut = random_system(rng), random_buchi(rng)
    p = product(ts, aut)
    stages = acceptance_stages(aut, p.layout)
    # the groups partition the automaton's states, F first, and no non-F group has an edge into a later one
    listed = [members(p, g) for g in stages]
    assert set().union(*listed) == set(range(aut.num_states)) and sum(map(len, listed)) == aut.num_states
    where = {b: i for i, group in enumerate(listed) for b in group}
    for src in range(aut.num_states):
        if src not in aut.accepting:
            assert all(where[d] <= where[src] for _, d in aut.out_edges[src] if d not in aut.accepting)
    within = p.valid
    target = within & p.accepting
    plain = until(p, within, target)
    assert until(p, within, target, stages) == plain
    assert until(p, within, target, stages[::-1]) == plain  # a poor order costs time, never the answer
    y = target  # in the stages' own order the groups alone reach the answer: the last pass adds nothing
    for group in stages:
        y = _saturate(p, within & group, y)
    assert y == plain
    conditions = [p.accepting, p.pi]
    assert fair_states(p, within, conditions, stages=[stages]) == fair_states(p, within, conditions)


def test_a_team_is_staged_with_the_same_fair_states() -> None:
    spec = grid_spec(3)
    team = team_of({f"r{i + 1}": GridView(spec.corner_start(i)) for i in range(2)})
    a, b, u = Prop("r1.gather"), Prop("r2.gather"), Prop("upload")
    edges = [(0, Not(a), 0), (0, a, 1), (1, Not(b), 1), (1, b, 2), (2, Not(u), 2), (2, u, 3), (3, TRUE, 0)]
    aut = Buchi(("w1", "w2", "wu", "acc"), {0}, {3}, edges, frozenset({"r1.gather", "r2.gather", "upload"}))
    p = product(TeamEncoding(team), aut, u)
    within = p.valid & p.system_reachable()
    conditions = [p.accepting, p.pi]
    assert len(p.acceptance_stages) == 4
    assert fair_states(p, within, conditions, stages=[p.acceptance_stages]) == fair_states(p, within, conditions)
