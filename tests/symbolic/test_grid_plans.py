"""The structured road-grid encoding plans exactly like its explicit form, in every mission and cost mode."""

from __future__ import annotations

import pytest

from symplan.explicit import solve as explicit_solve
from symplan.workloads.grid_missions import mission
from symplan.ltl.translate import translate
from symplan.symbolic import solve
from symplan.symbolic.grid_encoding import grid_encoding
from symplan.systems.grid import explicit_system, grid_spec
from symplan.verify import check, specification

KEY = {"suffix": lambda l: (l.cost,), "run": lambda l: (l.cost_run,), "lex": lambda l: (l.cost, l.cost_run)}


@pytest.mark.parametrize("name", ["A", "B", "D", "F"])
@pytest.mark.parametrize("n, seed", [(3, 0), (5, 1), (6, 2)])
@pytest.mark.parametrize("method", ["pairs", "seg", "counter"])
def test_grid_encoding_plans_like_the_explicit_grid(name, n, seed, method):
    m = mission(name)
    spec = grid_spec(n, seed=seed)
    explicit = explicit_system(spec)
    automaton = translate(specification(m.formula, m.pi))
    for mode in ("suffix", "run", "lex"):
        got = solve(grid_encoding(spec), automaton, m.pi, mode, method=method, count_reachable=True)
        ref = explicit_solve(explicit, automaton, m.pi, mode)
        assert KEY[mode](got) == KEY[mode](ref), (name, n, seed, mode)
        assert got.reachable_states == ref.reachable_states and got.product_states == ref.product_states
        assert not check(explicit, m.formula, m.pi, got)


def _far_lots(n: int, seed: int):
    """One gather and one upload lot at opposite corners (the far-lots benchmark's grid)."""
    from dataclasses import replace

    return replace(grid_spec(n, seed=seed), period=n, pattern=((0, 0, 3, "gather"), (n - 1, n - 1, 0, "upload")))


@pytest.mark.parametrize("name", ["A", "D"])
@pytest.mark.parametrize("n, seed", [(4, 0), (8, 3)])
@pytest.mark.parametrize("method", ["pairs", "seg"])
def test_far_lots_put_the_sources_at_the_bottom_and_plan_like_the_explicit_grid(name, n, seed, method):
    m = mission(name)
    spec = _far_lots(n, seed)
    enc = grid_encoding(spec)
    assert enc.lot_count == 2 and enc.source_placement == "bottom"
    explicit = explicit_system(spec)
    automaton = translate(specification(m.formula, m.pi))
    for mode in ("suffix", "run", "lex"):
        got = solve(enc, automaton, m.pi, mode, method=method)
        ref = explicit_solve(explicit, automaton, m.pi, mode)
        assert got.stats["sources"] == "bottom"
        assert KEY[mode](got) == KEY[mode](ref), (name, n, seed, mode)
        assert not check(explicit, m.formula, m.pi, got)


def test_grids_with_more_than_a_few_lots_keep_the_sources_interleaved():
    dense = grid_encoding(grid_spec(64, seed=0))
    assert dense.lot_count > 4 and dense.source_placement == "interleaved"
    from dataclasses import replace

    spec = grid_spec(16, seed=0)
    repeated = grid_encoding(replace(spec, period=8, pattern=((0, 0, 3, "gather"), (7, 7, 0, "upload"))))
    assert repeated.lot_count == 8 and repeated.source_placement == "interleaved"


@pytest.mark.parametrize("name", ["A", "D"])
@pytest.mark.parametrize("n, seed", [(6, 3), (9, 4), (12, 5)])
@pytest.mark.parametrize("method", ["pairs", "counter"])
def test_blocked_coordinates_plan_like_the_explicit_grid(monkeypatch, name, n, seed, method):
    # irregular road lengths with x's bits above y's (from BLOCKED_FROM, lowered here to these sizes)
    import symplan.symbolic.grid_encoding as ge

    monkeypatch.setattr(ge, "BLOCKED_FROM", 1)
    m = mission(name)
    spec = grid_spec(n, seed=seed, length_period=None)
    assert ge.grid_encoding(spec).blocked
    explicit = explicit_system(spec)
    automaton = translate(specification(m.formula, m.pi))
    for mode in ("suffix", "run", "lex"):
        got = solve(ge.grid_encoding(spec), automaton, m.pi, mode, method=method, count_reachable=True)
        ref = explicit_solve(explicit, automaton, m.pi, mode)
        assert KEY[mode](got) == KEY[mode](ref), (name, n, seed, mode)
        assert got.reachable_states == ref.reachable_states and got.stats["coordinates"] == "blocked"
        assert not check(explicit, m.formula, m.pi, got)


@pytest.mark.parametrize("side, length_period, blocked", [
    (128, None, True), (300, 512, True), (256, 8, False), (64, None, False), (4096, 64, False)])
def test_only_large_grids_whose_lengths_do_not_repeat_put_the_coordinates_in_blocks(side, length_period, blocked):
    spec = grid_spec(side, seed=0, length_period=length_period)
    assert grid_encoding(spec).blocked == blocked
    assert (grid_encoding(spec).bit_order is not None) == blocked
    assert grid_encoding(spec, heading_on_top=True).bit_order[:2] == (("h", 1), ("h", 0))
