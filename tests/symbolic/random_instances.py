"""Seeded random systems, Büchi automata and LTL formulas for the symbolic engine's cross-checks.

Kept here (not shared with the other test folders) so that the cross-engine test does not move
when their helpers do.
"""

from __future__ import annotations

import random
from fractions import Fraction

from symplan.automata.buchi import Buchi
from symplan.ltl.syntax import (
    TRUE, And, Finally, Formula, Globally, Implies, Next, Not, Or, Prop, Release, Until,
)
from symplan.systems.ts import WeightedTS

P, Q = Prop("p"), Prop("q")
GUARDS = (TRUE, TRUE, P, Not(P), Q, Not(Q), And((P, Q)), And((P, Not(Q))), Or((P, Q)), Or((Not(P), Q)))
PIS = (P, P, Or((P, Q)), Not(Q), And((P, Not(Q))))
WEIGHTS = ("1", "2", "3", "5", "0.5", "1.25", "2.54", "7")


def random_system(rng: random.Random, n_min: int = 2, n_max: int = 7, max_out: int = 3) -> WeightedTS:
    """Return a non-blocking system over p, q with integer and decimal weights (self-loops allowed)."""
    n = rng.randint(n_min, n_max)
    labels = tuple(frozenset(x for x in ("p", "q") if rng.random() < 0.4) for _ in range(n))
    edges = []
    for u in range(n):
        for v in sorted(rng.sample(range(n), rng.randint(1, min(max_out, n)))):
            edges.append((u, v, Fraction(rng.choice(WEIGHTS))))
    return WeightedTS(tuple(f"q{i}" for i in range(n)), 0, labels, tuple(edges))


def random_buchi(rng: random.Random, k_max: int = 4) -> Buchi:
    """Return a state-based Büchi automaton over p, q, sometimes with several initial states or an empty language."""
    k = rng.randint(1, k_max)
    initial = {0} if rng.random() < 0.8 else set(rng.sample(range(k), min(2, k)))
    accepting = set(rng.sample(range(k), rng.randint(1, k)))
    edges = [(s, rng.choice(GUARDS), t) for s in range(k) for t in range(k) if rng.random() < 0.6]
    return Buchi(tuple(f"b{i}" for i in range(k)), initial, accepting, tuple(edges), frozenset({"p", "q"}))


def random_formula(rng: random.Random, depth: int = 3) -> Formula:
    """Return a random LTL formula over p, q of nesting depth at most ``depth``."""
    if depth == 0 or rng.random() < 0.2:
        return rng.choice((P, Q, Not(P), Not(Q), TRUE))
    kind = rng.choice((Next, Finally, Globally, Not, And, Or, Implies, Until, Release))
    if kind in (Next, Finally, Globally, Not):
        return kind(random_formula(rng, depth - 1))
    left, right = random_formula(rng, depth - 1), random_formula(rng, depth - 1)
    return kind((left, right)) if kind in (And, Or) else kind(left, right)
