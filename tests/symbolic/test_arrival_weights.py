"""A forward cost-layered search images once through the union when each weight is decided by the target.

On a road grid an edge's weight is the length of the road just driven, a function of the
state it leads into; then ``Product.arrival_weights`` holds the states each weight leads into,
and ``dial.CostLayers`` splits one image by them instead of imaging once per weight. These tests
hold that search against the per-weight one (the same layers, BDD for BDD) and, on random
systems whose weights are decided by the target, the engine against the explicit one.
"""

from __future__ import annotations

import random
from fractions import Fraction

import pytest

from symplan.errors import Infeasible
from symplan.explicit import solve as explicit_solve
from symplan.symbolic import solve
from symplan.symbolic.encoding import ExplicitEncoding
from symplan.symbolic.fixpoints import fair_states
from symplan.symbolic.layout import Layout
from symplan.symbolic.manager import Manager
from symplan.symbolic.product import Product
from symplan.symbolic.segments import PairTable
from symplan.symbolic.grid_encoding import grid_encoding
from symplan.systems.grid import grid_spec
from symplan.systems.ts import WeightedTS
from symplan.workloads.grid_missions import mission
from symplan.ltl.translate import translate
from symplan.verify import specification
from tests.oracle import check_lasso
from tests.symbolic.random_instances import PIS, random_buchi


def product_of(encoding, automaton, pi) -> Product:
    mgr = Manager()
    layout = Layout(mgr.bdd, encoding.fields, automaton.num_states, bit_order=encoding.bit_order,
                    sources=encoding.source_placement)
    return Product(mgr, layout, encoding, automaton, pi)


def grid_product(n: int, name: str) -> Product:
    m = mission(name)
    return product_of(grid_encoding(grid_spec(n)), translate(specification(m.formula, m.pi)), m.pi)


@pytest.mark.parametrize("name", ["A", "D"])
def test_the_grid_pair_table_is_the_same_with_one_image_per_layer(name):
    p = grid_product(8, name)
    assert p.arrival_weights is not None and set(p.arrival_weights) == set(p.weights)
    fair = fair_states(p, p.valid, [p.accepting, p.pi])
    s = p.pi & fair
    split = PairTable(p, s, fair)
    split.extend_to(40)
    p._arrival_weights = None  # the per-weight images, on the same manager
    per_weight = PairTable(p, s, fair)
    per_weight.extend_to(40)
    assert split.search.arrivals is not None and per_weight.search.arrivals is None
    assert split.costs == per_weight.costs and split.costs
    assert split.arrivals == per_weight.arrivals
    assert split.layers == per_weight.layers
    assert split.layer_count == per_weight.layer_count


def test_edges_of_two_weights_into_one_state_image_once_per_weight():
    def arrivals(edges):
        ts = WeightedTS(("a", "b"), 0, (frozenset({"p"}), frozenset()),
                        tuple((u, v, Fraction(w)) for u, v, w in sorted(edges)))
        return product_of(ExplicitEncoding(ts), random_buchi(random.Random(1)), PIS[0]).arrival_weights

    assert arrivals([(0, 1, 1), (1, 1, 2), (1, 0, 2)]) is None  # b is entered at 1 and at 2
    into = arrivals([(0, 1, 1), (1, 1, 1), (1, 0, 2)])  # b only at 1, a only at 2
    assert into is not None and sorted(into) == [1, 2]
    assert arrivals([(0, 1, 1), (1, 0, 1), (1, 1, 1)]) is None  # one weight: nothing to split


def target_weighted_system(rng: random.Random) -> WeightedTS:
    """A random non-blocking system over p, q whose every edge into v weighs weight[v]."""
    n = rng.randint(2, 7)
    labels = tuple(frozenset(x for x in ("p", "q") if rng.random() < 0.4) for _ in range(n))
    weight = [Fraction(rng.choice(("1", "2", "3", "5", "1.5"))) for _ in range(n)]
    edges = [(u, v, weight[v]) for u in range(n)
             for v in sorted(rng.sample(range(n), rng.randint(1, min(3, n))))]
    return WeightedTS(tuple(f"q{i}" for i in range(n)), 0, labels, tuple(edges))


@pytest.mark.parametrize("seed", range(40))
def test_weights_decided_by_the_target_give_the_explicit_optimum(seed):
    rng = random.Random(seed)
    ts, automaton, pi = target_weighted_system(rng), random_buchi(rng), rng.choice(PIS)
    for cost in ("suffix", "run", "lex"):
        try:
            ref = explicit_solve(ts, automaton, pi, cost)
        except Infeasible:
            with pytest.raises(Infeasible):
                solve(ts, automaton, pi, cost, method="pairs")
            continue
        lasso = solve(ts, automaton, pi, cost, method="pairs")
        # what the mode optimizes (run ignores C: optimal runs may differ in it)
        objective = {"suffix": lambda x: x.cost, "run": lambda x: x.cost_run, "lex": lambda x: (x.cost, x.cost_run)}
        assert objective[cost](lasso) == objective[cost](ref)
        check_lasso(ts, automaton, pi, lasso)


def test_a_cost_expanded_twice_keeps_both_images():
    from symplan.symbolic.dial import CostLayers

    p = grid_product(8, "A")
    x = p.initial
    y = p.post(p.post(x))  # two steps further: other states, other weights
    layers = []
    for split in (True, False):
        if not split:
            p._arrival_weights = None
        search = CostLayers(p)
        search.add(p.post(x), 3)
        search.expand(x, 0)
        search.expand(y, 0)
        layers.append(dict(search.pending))
    assert layers[0] == layers[1] and len(layers[0]) > 1


def test_irregular_arrival_sets_keep_one_image_per_weight():
    # drawn road lengths: the sets each weight leads into are irregular tables over a coordinate,
    # larger than the union they would split (the ite's would cost more than the images saved)
    m = mission("D")
    p = product_of(grid_encoding(grid_spec(128, length_period=None)), translate(specification(m.formula, m.pi)), m.pi)
    into = [p.mgr.exist(p.layout.cur_vars, r) for r in p.parts.values()]
    assert all(a & b == p.mgr.false for i, a in enumerate(into) for b in into[i + 1:])  # decided by the target
    assert p.arrival_weights is None
