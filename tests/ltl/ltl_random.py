"""Seeded random formulas and lassos for the LTL tests (imported by the test modules here)."""

from __future__ import annotations

import random

from symplan.ltl.syntax import (
    FALSE, TRUE, And, Equiv, Finally, Formula, Globally, Implies, Next, Not, Or, Prop, Release,
    StrongRelease, Until, WeakUntil, Xor,
)

UNARY = (Not, Next, Finally, Globally)
BINARY = (Xor, Implies, Equiv, Until, Release, WeakUntil, StrongRelease)


def random_formula(rng: random.Random, names: tuple[str, ...], depth: int) -> Formula:
    """Return a random formula over ``names`` of nesting depth at most ``depth``, every node type.

    And/Or operands are never And/Or of the same kind, as in the parser's output.
    """
    if depth <= 0 or rng.random() < 0.15:
        r = rng.random()
        if r < 0.08:
            return rng.choice((TRUE, FALSE))
        return Prop(rng.choice(names))
    r = rng.random()
    if r < 0.35:
        return rng.choice(UNARY)(random_formula(rng, names, depth - 1))
    if r < 0.55:
        kind = rng.choice((And, Or))
        args = []
        for _ in range(rng.choice((2, 2, 3))):
            a = random_formula(rng, names, depth - 1)
            args.extend(a.args if isinstance(a, kind) else (a,))
        return kind(tuple(args))
    kind = rng.choice(BINARY)
    return kind(random_formula(rng, names, depth - 1), random_formula(rng, names, depth - 1))


def random_lasso(rng: random.Random, names: tuple[str, ...], max_prefix: int = 3, max_cycle: int = 4):
    """Return a random (prefix, cycle) of letters over ``names``; the cycle is never empty."""
    def letter():
        return frozenset(n for n in names if rng.random() < 0.5)

    prefix = [letter() for _ in range(rng.randint(0, max_prefix))]
    cycle = [letter() for _ in range(rng.randint(1, max_cycle))]
    return prefix, cycle


# Legal proposition names that look like the translator's internal BDD variables (auxiliaries
# _acc, _init, _m<k>, _c<k>; propositions become p<i>), or need quoting ("a b", "x'", "G").
ODD_NAMES = ("_acc", "_init", "_c0", "_m1", "a b", "x'", "p0", "p1", "G")


def random_names(rng: random.Random, pool: tuple[str, ...] = ODD_NAMES) -> tuple[str, ...]:
    """Return 2–4 distinct names from ``pool``, in a random order."""
    return tuple(rng.sample(pool, rng.randint(2, 4)))
