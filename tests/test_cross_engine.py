"""Seeded cross-engine check: symbolic and explicit optima agree on random systems, every symbolic run verified.

360 instances: 240 random Büchi automata and 120 random LTL formulas (translated), each in all
three cost modes. Every symbolic lasso is checked by ``symplan.verify`` (the formula by lasso
semantics, or the automaton's acceptance) and by the oracle's independent recomputation. The
``cudd`` backend runs every instance, ``autoref`` every fifth, the ``seg`` decision procedure
(instead of ``pairs``) every fourth and the ``counter`` one every second; ``engine="auto"``'s
choice every instance; the explicit engine by its pair table and by its fixpoint procedure
(``procedure``) every instance. A failure message
names the seed.
"""

from __future__ import annotations

import random
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.symbolic.random_instances import PIS, random_buchi, random_formula, random_system  # noqa: E402

from symplan.engine_choice import solve as auto_solve  # noqa: E402
from symplan.errors import Infeasible, ResourceLimit  # noqa: E402
from symplan.explicit import solve as explicit_solve  # noqa: E402
from symplan.ltl.translate import translate  # noqa: E402
from symplan.symbolic import solve as symbolic_solve  # noqa: E402
from symplan.verify import check, specification  # noqa: E402
from tests.oracle import brute_force_costs, check_lasso  # noqa: E402

AUTOMATA, FORMULAS, BLOCKS = 240, 120, 12
KEY = {"suffix": lambda l: (l.cost,), "run": lambda l: (l.cost_run,), "lex": lambda l: (l.cost, l.cost_run)}


def instance(seed: int):
    """Return (system, automaton, pi, formula or None) for ``seed``; formula instances come after the automata."""
    rng = random.Random(seed)
    system = random_system(rng)
    pi = rng.choice(PIS)
    if seed < AUTOMATA:
        return system, random_buchi(rng), pi, None
    formula = random_formula(rng)
    try:
        return system, translate(specification(formula, pi), max_states=300), pi, formula
    except ResourceLimit:
        return None


def solve_or_none(solve, *args, **kw):
    try:
        return solve(*args, **kw)
    except Infeasible:
        return None


@pytest.mark.parametrize("block", range(BLOCKS))
def test_symbolic_matches_explicit_and_verifies(block):
    total = AUTOMATA + FORMULAS
    checked = 0
    for seed in range(block * total // BLOCKS, (block + 1) * total // BLOCKS):
        case = instance(seed)
        if case is None:
            continue
        system, automaton, pi, formula = case
        brute = brute_force_costs(system, automaton, pi, 5) if seed % 3 == 0 else None
        backends = [("cudd", "pairs")] + [("autoref", "pairs")] * (seed % 5 == 0) + [("cudd", "seg")] * (seed % 4 == 1)
        backends += [("cudd", "counter")] * (seed % 2 == 0)
        for mode in ("suffix", "run", "lex"):
            ref = solve_or_none(explicit_solve, system, automaton, pi, mode, procedure="pairs")
            # the explicit engine's other decision procedure: the same optimum, its own run
            fix = solve_or_none(explicit_solve, system, automaton, pi, mode, procedure="fixpoint")
            assert (fix is None) == (ref is None) and (fix is None or KEY[mode](fix) == KEY[mode](ref)), seed
            if fix is not None:
                check_lasso(system, automaton, pi, fix)
            auto = solve_or_none(auto_solve, system, automaton, pi, mode)
            assert (auto is None) == (ref is None) and (auto is None or KEY[mode](auto) == KEY[mode](ref)), seed
            for backend, method in backends:
                where = f"seed {seed}, {mode}, {backend}, {method}, formula {formula}, pi {pi}"
                # the reachable set is counted in one mode only: the plan must not depend on it
                count = mode == "suffix"
                got = solve_or_none(symbolic_solve, system, automaton, pi, mode, backend=backend, method=method,
                                    count_reachable=count)
                assert (got is None) == (ref is None), where
                if got is None:
                    continue
                assert KEY[mode](got) == KEY[mode](ref), where
                assert got.reachable_states == (ref.reachable_states if count else None), where
                reasons = check(system, formula, pi, got, automaton=None if formula is not None else automaton)
                assert not reasons, f"{where}: {reasons}"
                check_lasso(system, automaton, pi, got)
                if brute is not None and brute[mode] is not None:
                    assert KEY[mode](got)[-1] <= brute[mode], where
                checked += 1
    assert checked > 0
