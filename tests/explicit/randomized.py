"""Seeded generators of tiny systems and Büchi automata for the cross-checks."""

from __future__ import annotations

import random
from fractions import Fraction

from symplan.automata.buchi import Buchi
from symplan.ltl.syntax import TRUE, And, Not, Or, Prop
from symplan.systems.ts import WeightedTS

P, Q = Prop("p"), Prop("q")
GUARDS = (TRUE, TRUE, TRUE, P, Not(P), Q, Not(Q), And((P, Q)), And((P, Not(Q))), Or((P, Q)), Or((Not(P), Q)))
PIS = (P, P, P, Or((P, Q)), Not(Q))


def random_system(rng: random.Random, n_min: int = 2, n_max: int = 6, max_out: int = 3) -> WeightedTS:
    """Return a random non-blocking system over props p, q with small integer or half weights."""
    n = rng.randint(n_min, n_max)
    labels = tuple(frozenset(x for x in ("p", "q") if rng.random() < 0.4) for _ in range(n))
    edges = []
    for u in range(n):
        for v in sorted(rng.sample(range(n), rng.randint(1, min(max_out, n)))):
            edges.append((u, v, Fraction(rng.randint(1, 6), rng.choice((1, 1, 2)))))
    return WeightedTS(tuple(f"q{i}" for i in range(n)), 0, labels, tuple(edges))


def random_buchi(rng: random.Random, k_max: int = 3) -> Buchi:
    """Return a random state-based Büchi automaton over p, q (possibly empty language)."""
    k = rng.randint(1, k_max)
    initial = {0} if rng.random() < 0.8 else set(rng.sample(range(k), min(2, k)))
    accepting = set(rng.sample(range(k), rng.randint(1, k)))
    edges = []
    for s in range(k):
        for t in range(k):
            if rng.random() < 0.7:
                edges.append((s, rng.choice(GUARDS), t))
        if rng.random() < 0.3:  # parallel edges with overlapping guards
            edges.append((s, rng.choice(GUARDS), rng.randrange(k)))
    return Buchi(tuple(f"b{i}" for i in range(k)), initial, accepting, tuple(edges), frozenset({"p", "q"}))
