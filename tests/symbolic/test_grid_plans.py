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
