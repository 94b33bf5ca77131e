"""The explicit team engine against the brute-force oracle, on seeded random tiny teams, all cost modes.

For every instance and mode the engine's value v (in team units) is proved optimal by the
oracle (``team_oracle``: a team run with cost ≤ v exists, none with cost ≤ v − 1), its plan is
re-checked by ``check_team`` at its reported costs, and an engine's "infeasible" must be the
oracle's "no fair cycle".
"""

from __future__ import annotations

import random
from functools import lru_cache

import pytest
from random_teams import FORMULAS, PIS, random_team
from team_oracle import TeamProduct, feasible, has_fair_cycle, in_units

from symplan.errors import Infeasible
from symplan.explicit.team import solve_team
from symplan.ltl.parse import parse, parse_propositional
from symplan.ltl.translate import translate
from symplan.team.result import TeamPlan, period, robot_runs
from symplan.team.verify import check_team
from symplan.verify import specification

N_CASES = 240
BLOCKS = 8


@lru_cache(maxsize=None)
def _automaton(formula: str, pi: str):
    return translate(specification(parse(formula), parse_propositional(pi)))


def _plan(team, lasso, mode) -> TeamPlan:
    return TeamPlan(robot_runs(team, lasso.prefix, lasso.suffix), lasso.cost, lasso.cost_run,
                    period(team, lasso.suffix) * team.unit, mode, "explicit", None, 0, lasso.team_states, {})


@pytest.mark.parametrize("block", range(BLOCKS))
def test_explicit_team_engine_is_optimal(block):
    feasible_cases = 0
    for seed in range(block * N_CASES // BLOCKS, (block + 1) * N_CASES // BLOCKS):
        rng = random.Random(seed)
        team = random_team(rng)
        formula, pi_text = rng.choice(FORMULAS), rng.choice(PIS)
        automaton, pi = _automaton(formula, pi_text), parse_propositional(pi_text)
        product = TeamProduct(team, automaton, pi)
        where = f"seed {seed}: {formula!r}, pi {pi_text!r}"
        c_star = None
        for mode in ("suffix", "run", "lex"):
            try:
                # odd seeds: the fixpoint decision procedure instead of the pair table
                lasso = solve_team(team, automaton, pi, mode, procedure="fixpoint" if seed % 2 else "pairs")
            except Infeasible:
                assert not has_fair_cycle(product), f"{where} {mode}: engine infeasible, a fair cycle exists"
                continue
            assert lasso.team_states == len(product.team_states), where
            assert check_team(team, formula, pi, _plan(team, lasso, mode)) == [], f"{where} {mode}"
            c, c_run = in_units(team, lasso.cost), in_units(team, lasso.cost_run)
            value = c if mode == "suffix" else c_run
            if mode == "suffix":
                c_star = c
            else:
                assert c_star is not None, f"{where}: {mode} feasible, suffix not"
            if mode == "lex":
                assert c == c_star, f"{where}: lex run has C = {c}, the optimum is {c_star}"
            assert feasible(product, mode, value, c_star), f"{where} {mode}: oracle finds no run of cost {value}"
            assert not feasible(product, mode, value - 1, c_star), f"{where} {mode}: {value} is not optimal"
            feasible_cases += mode == "suffix"
    assert feasible_cases >= N_CASES // BLOCKS // 3  # most instances have a plan: the check has teeth
