"""The ``counter`` decision procedure (a cost counter reset at π) against brute force and the explicit engine.

Its probes look in balls of 16, 64 and 256 steps around the initial states before the whole
graph, so besides seeded random systems and aperiodic grids these cases put the optimum where
no ball reaches, and a worse cycle inside the balls.
"""

from __future__ import annotations

import random
from typing import Sequence

import pytest

from symplan.errors import Infeasible
from symplan.explicit import solve as explicit_solve
from symplan.ltl.translate import translate
from symplan.symbolic import solve
from symplan.symbolic.encoding import ExplicitEncoding
from symplan.symbolic.counter import RADII, prefers_counter
from symplan.symbolic.grid_encoding import grid_encoding
from symplan.systems.grid import explicit_system, grid_spec
from symplan.verify import check, specification
from symplan.workloads.grid_missions import mission
from tests.explicit.test_hand_checked import gf_all
from tests.oracle import brute_force_costs, check_lasso
from tests.symbolic.random_instances import PIS, random_buchi, random_system
from tests.symbolic.test_reach_on_demand import UPLOAD, chain, system

MODES = ("suffix", "run", "lex")
KEY = {"suffix": lambda r: (r.cost,), "run": lambda r: (r.cost_run,), "lex": lambda r: (r.cost, r.cost_run)}


def _or_none(f, *args, **kw):
    try:
        return f(*args, **kw)
    except Infeasible:
        return None


@pytest.mark.parametrize("block", range(4))
def test_counter_matches_brute_force_and_explicit_on_random_systems(block):
    checked = 0
    for seed in range(1000 + 40 * block, 1040 + 40 * block):
        rng = random.Random(seed)
        ts, automaton, pi = random_system(rng, max_out=4), random_buchi(rng), rng.choice(PIS)
        brute = brute_force_costs(ts, automaton, pi, 5)
        for mode in MODES:
            ref = _or_none(explicit_solve, ts, automaton, pi, mode)
            got = _or_none(solve, ts, automaton, pi, mode, method="counter")
            assert (got is None) == (ref is None), (seed, mode)
            if got is None:
                continue
            assert KEY[mode](got) == KEY[mode](ref), (seed, mode)
            if brute[mode] is not None:
                assert KEY[mode](got)[-1] <= brute[mode], (seed, mode)
            check_lasso(ts, automaton, pi, got)
            checked += 1
    assert checked > 20


@pytest.mark.parametrize("name", ["A", "D"])
@pytest.mark.parametrize("n, seed, length_period", [(8, 3, None), (12, 4, None), (16, 5, None), (8, 6, 4)])
def test_counter_plans_aperiodic_grids_like_the_explicit_engine(name, n, seed, length_period):
    m = mission(name)
    spec = grid_spec(n, seed=seed, length_period=length_period)
    explicit = explicit_system(spec)
    automaton = translate(specification(m.formula, m.pi))
    for mode in MODES:
        got = solve(grid_encoding(spec), automaton, m.pi, mode, method="counter")
        ref = explicit_solve(explicit, automaton, m.pi, mode)
        assert KEY[mode](got) == KEY[mode](ref), (name, n, seed, mode)
        assert not check(explicit, m.formula, m.pi, got)


def test_far_lots_grid_the_optimum_grows_with_the_grid():
    # one gather and one upload lot at opposite corners: the optimum crosses the grid twice
    from dataclasses import replace

    n = 8
    spec = replace(grid_spec(n, seed=0), period=n, pattern=((0, 0, 3, "gather"), (n - 1, n - 1, 0, "upload")))
    m = mission("A")
    automaton = translate(specification(m.formula, m.pi))
    for mode in MODES:
        got = solve(grid_encoding(spec), automaton, m.pi, mode, method="counter")
        ref = explicit_solve(explicit_system(spec), automaton, m.pi, mode)
        assert KEY[mode](got) == KEY[mode](ref) and got.cost > 2 * n, mode


def _optimum_beyond_every_ball():
    """An upload cycle of cost 6 at the start; past a chain longer than the largest ball, one of cost 2."""
    far = RADII[-1] + 20
    states, edges = chain(far)
    states |= {"n": ("upload",), "m": (), "f": ("upload",), "g": ()}
    edges += [("c0", "n", 1), ("n", "m", 3), ("m", "n", 3), (f"c{far - 1}", "f", 1), ("f", "g", 1),
              ("g", "f", 1)]
    return system(states, edges, "c0"), gf_all("upload")


@pytest.mark.parametrize("mode", MODES)
def test_the_optimum_beyond_every_ball_beats_a_worse_cycle_inside_them(mode):
    ts, automaton = _optimum_beyond_every_ball()
    got = solve(ts, automaton, UPLOAD, mode, method="counter")
    ref = explicit_solve(ts, automaton, UPLOAD, mode)
    assert (got.cost, got.cost_run) == (ref.cost, ref.cost_run) == (2, 2)
    assert got.stats["regions"] == "balls"  # an explicit system has no neighbourhood
    assert solve(ts, automaton, UPLOAD, mode, method="pairs").stats["regions"] is None
    assert {ts.names[q] for q in got.suffix} == {"f", "g"}
    check_lasso(ts, automaton, UPLOAD, got)


@pytest.mark.parametrize("mode", MODES)
def test_a_cycle_inside_the_first_ball_is_the_answer_when_it_is_optimal(mode):
    # a cost-1 loop next to the start; a chain longer than the largest ball lies beyond it
    far = RADII[-1] + 5
    states, edges = chain(far)
    states |= {"n": ("upload",)}
    edges += [("c0", "n", 1), ("n", "n", 1), ("n", "c1", 1)]
    ts = system(states, edges, "c0")
    automaton = gf_all("upload")
    got = solve(ts, automaton, UPLOAD, mode, method="counter")
    assert (got.cost, got.cost_run) == (1, 1)
    assert {ts.names[q] for q in got.suffix} == {"n"}
    # the first probe holds in the first ball: nothing walks the chain
    assert got.stats["image_ops"] < RADII[0] * 4
    check_lasso(ts, automaton, UPLOAD, got)


def test_lex_needs_a_larger_prefix_bound_than_the_cycle():
    # the only upload cycle costs 2, but the first upload visit (the start) reaches it by a gap of 5
    ts = system({"s": ("upload",), "a": (), "c": ("upload",), "d": ()},
                [("s", "a", 4), ("a", "c", 1), ("c", "d", 1), ("d", "c", 1)], "s")
    automaton = gf_all("upload")
    for mode, want in (("suffix", (2,)), ("run", (5,)), ("lex", (2, 5))):
        got = solve(ts, automaton, UPLOAD, mode, method="counter")
        assert KEY[mode](got) == KEY[mode](explicit_solve(ts, automaton, UPLOAD, mode)) == want, mode
        check_lasso(ts, automaton, UPLOAD, got)


def _irregular_system(seed: int, n: int, weights: Sequence[int]):
    """A seeded random system over ``n`` states whose weights are drawn from ``weights`` (many distinct ones)."""
    from fractions import Fraction

    from symplan.systems.ts import WeightedTS

    rng = random.Random(seed)
    labels = tuple(frozenset({"upload"}) if rng.random() < 0.15 else frozenset() for _ in range(n))
    edges = [(u, v, Fraction(rng.choice(weights))) for u in range(n) for v in sorted(rng.sample(range(n), 3))]
    return WeightedTS(tuple(f"q{i}" for i in range(n)), 0, labels, tuple(edges))


def test_the_default_rule_picks_by_the_relations_regularity():
    automaton = gf_all("upload")
    periodic = grid_spec(64, seed=0)  # road lengths repeat: a small relation
    aperiodic = grid_spec(64, seed=0, length_period=None)
    m = mission("A")
    grid_automaton = translate(specification(m.formula, m.pi))
    assert solve(grid_encoding(periodic), grid_automaton, m.pi).stats["method"] == "pairs"
    assert solve(grid_encoding(aperiodic), grid_automaton, m.pi).stats["method"] == "counter"
    # with the coordinates in blocks the relation is 4-7x smaller, still well above periodic grids'
    blocked = grid_encoding(grid_spec(256, seed=0, length_period=None))
    assert blocked.blocked and solve(blocked, grid_automaton, m.pi).stats["method"] == "counter"
    ts = _irregular_system(7, 200, range(1, 6))
    got = solve(ts, automaton, UPLOAD)
    assert (got.stats["method"], got.stats["method_rule"]) == ("counter", "rule")
    assert solve(ts, automaton, UPLOAD, method="pairs").stats["method_rule"] == "given"


@pytest.mark.parametrize("mode", MODES)
def test_the_rule_hands_a_large_optimum_over_to_the_pair_table(mode):
    # weights 1 and 100..399: the optimum (498) lies far beyond the 16 probes the rule gives the counter
    ts = _irregular_system(3, 40, [1, *range(100, 400)])
    automaton = gf_all("upload")
    got = solve(ts, automaton, UPLOAD, mode)
    # the rule chose the counter (an irregular relation), which handed over
    assert prefers_counter(got.stats["relation_nodes"], got.stats["state_bits"])
    assert (got.stats["method"], got.stats["method_rule"]) == ("pairs", "rule")
    ref = explicit_solve(ts, automaton, UPLOAD, mode)
    assert KEY[mode](got) == KEY[mode](ref)
    # asked for by name, the counter searches on to the same optimum
    assert KEY[mode](solve(ts, automaton, UPLOAD, mode, method="counter")) == KEY[mode](ref)
    check_lasso(ts, automaton, UPLOAD, got)


# -- neighbourhoods: regions an encoding gives the probes instead of the balls ----------------------

def test_a_grid_neighbourhood_is_the_box_of_intersections_around_the_start():
    from symplan.symbolic.layout import Layout
    from symplan.symbolic.manager import Manager

    spec = grid_spec(12, seed=1).with_start(9, 2, 1)
    enc = grid_encoding(spec)
    mgr = Manager()
    lay = Layout(mgr.bdd, enc.fields, 1, bit_order=enc.bit_order)
    x, y = lay.cur("x"), lay.cur("y")
    want = mgr.false
    for xv in range(6, 12):  # 9 ± 3, cut at the grid's edge
        for yv in range(0, 6):  # 2 ± 3, cut at 0
            want |= x.eq_const(xv) & y.eq_const(yv)
    assert enc.neighbourhood(lay, 3) & enc.valid(lay) == want & enc.valid(lay)


@pytest.mark.parametrize("name", ["A", "B", "D"])
@pytest.mark.parametrize("seed, initial", [(0, None), (2, (20, 17, 0))])
def test_counter_plans_grids_wider_than_the_first_boxes_like_the_explicit_engine(name, seed, initial):
    # 40×40: the boxes of 16 (from a corner or the middle) hold part of the grid only, so probes
    # are answered inside them, and a better cycle may lie outside
    spec = grid_spec(40, seed=seed, length_period=None)
    if initial is not None:
        spec = spec.with_start(*initial)
    m = mission(name)
    explicit = explicit_system(spec)
    automaton = translate(specification(m.formula, m.pi))
    for mode in MODES:
        got = solve(grid_encoding(spec), automaton, m.pi, mode, method="counter")
        ref = explicit_solve(explicit, automaton, m.pi, mode)
        assert KEY[mode](got) == KEY[mode](ref), (name, seed, mode)
        assert got.stats["regions"] == "neighbourhoods"
        assert not check(explicit, m.formula, m.pi, got)


class _UnreachableNearby(ExplicitEncoding):
    """An explicit system whose neighbourhood is a better cycle no run reaches, and the start."""

    def __init__(self, ts, near):
        super().__init__(ts, "given")
        self.near = near

    def neighbourhood(self, layout, radius):
        return layout.set_from_indices("q", [self.code[i] for i in self.near])


@pytest.mark.parametrize("mode", MODES)
def test_a_better_cycle_in_the_neighbourhood_that_no_run_reaches_is_not_the_answer(mode):
    # b (upload) loops at 1 inside the neighbourhood but nothing leads to it; the start's cycle costs 5
    ts = system({"a": ("upload",), "c": (), "b": ("upload",)},
                [("a", "c", 2), ("c", "a", 3), ("b", "b", 1), ("b", "a", 1)], "a")
    enc = _UnreachableNearby(ts, [ts.names.index("a"), ts.names.index("b")])
    got = solve(enc, gf_all("upload"), UPLOAD, mode, method="counter")
    assert (got.cost, got.cost_run) == (5, 5)
    check_lasso(ts, gf_all("upload"), UPLOAD, got)


def test_a_forward_search_asked_within_some_rings_stops_there():
    from symplan.symbolic.fixpoints import ForwardSearch
    from symplan.symbolic.layout import Layout
    from symplan.symbolic.manager import Manager
    from symplan.symbolic.product import Product

    states, edges = chain(30)
    ts = system(states, edges, "c0")
    enc = ExplicitEncoding(ts, "given")
    automaton = gf_all("upload")
    mgr = Manager()
    p = Product(mgr, Layout(mgr.bdd, enc.fields, automaton.num_states), enc, automaton, UPLOAD)
    target = p.layout.cur("q").eq_const(20)
    search = ForwardSearch(p, p.initial)
    assert search.meet(target, 10) == mgr.false and len(search.rings) == 11
    assert search.meet(target) != mgr.false and len(search.rings) == 21
