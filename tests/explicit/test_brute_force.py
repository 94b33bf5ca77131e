"""The explicit engine against brute force over all lassos, on ≥ 300 random tiny instances per mode."""

from __future__ import annotations

import random

import pytest
from randomized import PIS, random_buchi, random_system

from symplan.errors import Infeasible
from symplan.explicit import solve
from tests.oracle import brute_force_costs, check_lasso

MAX_LEN = 8
N_CASES = 704


def _case(seed: int):
    rng = random.Random(seed)
    return random_system(rng, 2, 5, 3), random_buchi(rng), rng.choice(PIS)


@pytest.mark.parametrize("block", range(16))
def test_engine_matches_brute_force(block):
    long_runs = feasible = 0
    for seed in range(block * N_CASES // 16, (block + 1) * N_CASES // 16):
        system, automaton, pi = _case(seed)
        brute = brute_force_costs(system, automaton, pi, MAX_LEN)
        # odd seeds: the all-sources layered search (the default only on large products)
        options = {"dense_entries": 0, "initial_limit": 1} if seed % 2 else {}
        for mode in ("suffix", "run", "lex"):
            try:
                lasso = solve(system, automaton, pi, mode, **options)
            except Infeasible:
                assert brute[mode] is None, f"seed {seed} {mode}: engine infeasible, brute force {brute[mode]}"
                continue
            feasible += mode == "suffix"
            assert lasso.stats["backend"] == ("numpy" if seed % 2 else "scipy")
            c, c_run = check_lasso(system, automaton, pi, lasso)
            got = c if mode == "suffix" else c_run
            if mode == "lex":
                # the lex run must also be optimal for C
                assert brute["suffix"] is None or c <= brute["suffix"], f"seed {seed} lex: C {c} > {brute['suffix']}"
            if len(lasso.prefix) + len(lasso.suffix) <= MAX_LEN:
                assert got == brute[mode], f"seed {seed} {mode}: engine {got}, brute force {brute[mode]}"
            else:
                long_runs += 1
                assert brute[mode] is None or got <= brute[mode], f"seed {seed} {mode}: engine {got} > {brute[mode]}"
    # the bound covers the engine's own answer almost always, so equality is what is tested
    assert long_runs <= 0.1 * 3 * N_CASES / 16, f"block {block}: {long_runs} runs longer than {MAX_LEN}"
    assert feasible >= 5, f"block {block}: only {feasible} feasible instances, the generator is too strict"
