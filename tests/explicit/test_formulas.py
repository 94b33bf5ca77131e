"""The explicit engine against brute force on random LTL formulas (through the translator)."""

from __future__ import annotations

import random

import pytest
from randomized import random_system

from symplan.errors import Infeasible
from symplan.explicit import solve
from symplan.ltl.syntax import And, Finally, Globally, Next, Not, Or, Prop, Until
from symplan.ltl.translate import translate
from tests.oracle import brute_force_costs, check_lasso

MAX_LEN = 7
ATOMS = (Prop("p"), Prop("q"))


def random_formula(rng: random.Random, depth: int):
    if depth == 0 or rng.random() < 0.25:
        atom = rng.choice(ATOMS)
        return Not(atom) if rng.random() < 0.3 else atom
    op = rng.choice(("and", "or", "X", "F", "G", "U", "GF", "FG"))
    sub = lambda: random_formula(rng, depth - 1)  # noqa: E731
    if op == "and":
        return And((sub(), sub()))
    if op == "or":
        return Or((sub(), sub()))
    if op == "U":
        return Until(sub(), sub())
    if op == "GF":
        return Globally(Finally(sub()))
    if op == "FG":
        return Finally(Globally(sub()))
    return {"X": Next, "F": Finally, "G": Globally}[op](sub())


@pytest.mark.parametrize("block", range(4))
def test_random_formulas(block):
    feasible = 0
    for seed in range(1000 + 40 * block, 1000 + 40 * (block + 1)):
        rng = random.Random(seed)
        system = random_system(rng, 2, 5, 3)
        pi = Prop("p")
        phi = And((random_formula(rng, 3), Globally(Finally(pi))))
        automaton = translate(phi)
        brute = brute_force_costs(system, automaton, pi, MAX_LEN)
        for mode in ("suffix", "run", "lex"):
            try:
                lasso = solve(system, automaton, pi, mode)
            except Infeasible:
                assert brute[mode] is None, f"seed {seed} {phi} {mode}: engine infeasible, brute {brute[mode]}"
                continue
            feasible += 1
            c, c_run = check_lasso(system, automaton, pi, lasso)
            got = c if mode == "suffix" else c_run
            assert brute[mode] is None or got <= brute[mode], f"seed {seed} {phi} {mode}: {got} > {brute[mode]}"
            if len(lasso.prefix) + len(lasso.suffix) <= MAX_LEN:
                assert got == brute[mode], f"seed {seed} {phi} {mode}: engine {got}, brute force {brute[mode]}"
    assert feasible >= 30, f"block {block}: only {feasible} feasible (instance, mode) pairs"
