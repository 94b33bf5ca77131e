"""Seeded random Büchi automata and guard comparison for the automata format tests."""

from __future__ import annotations

import random
from itertools import product

from symplan.automata.buchi import Buchi
from symplan.ltl.syntax import (
    FALSE, TRUE, And, Equiv, Formula, Implies, Not, Or, Prop, Xor, evaluate,
)


def random_guard(rng: random.Random, ap: list[str], depth: int = 3) -> Formula:
    """Return a random propositional formula over ``ap``, every connective possible."""
    if depth == 0 or rng.random() < 0.3:
        r = rng.random()
        if r < 0.08:
            return TRUE
        if r < 0.12:
            return FALSE
        return Prop(rng.choice(ap))
    kind = rng.choice(["not", "and", "or", "and3", "xor", "implies", "equiv"])
    sub = lambda: random_guard(rng, ap, depth - 1)  # noqa: E731
    if kind == "not":
        return Not(sub())
    if kind == "and":
        return And((sub(), sub()))
    if kind == "and3":
        return And((sub(), sub(), sub()))
    if kind == "or":
        return Or((sub(), sub()))
    return {"xor": Xor, "implies": Implies, "equiv": Equiv}[kind](sub(), sub())


def random_buchi(rng: random.Random, ap: list[str] | None = None, max_states: int = 6,
                 initial: int | None = 1) -> Buchi:
    """Return a random automaton; ``initial`` initial states (None: 0..3 at random)."""
    ap = ap if ap is not None else ["a", "b", "c"][: rng.randint(1, 3)]
    n = rng.randint(1, max_states)
    k = rng.randint(0, min(3, n)) if initial is None else min(initial, n)
    edges = [(rng.randrange(n), random_guard(rng, ap), rng.randrange(n))
             for _ in range(rng.randint(0, 3 * n))]
    return Buchi(tuple(f"s{i}" for i in range(n)), frozenset(rng.sample(range(n), k)),
                 frozenset(s for s in range(n) if rng.random() < 0.4), tuple(edges), frozenset(ap))


def letters(ap) -> list[frozenset[str]]:
    """Return every letter of 2^ap."""
    ap = sorted(ap)
    return [frozenset(p for p, v in zip(ap, bits) if v) for bits in product((0, 1), repeat=len(ap))]


def same_guard(g: Formula, h: Formula, ap) -> bool:
    """Tell whether ``g`` and ``h`` agree on every letter of 2^ap."""
    return all(evaluate(g, x) == evaluate(h, x) for x in letters(ap))


def random_lassos(rng: random.Random, ap, count: int, length: int = 4):
    """Yield ``count`` random ultimately periodic words (prefix, cycle) over 2^ap."""
    alphabet = letters(ap)
    for _ in range(count):
        prefix = [rng.choice(alphabet) for _ in range(rng.randint(0, length))]
        cycle = [rng.choice(alphabet) for _ in range(rng.randint(1, length))]
        yield prefix, cycle


def same_language_on(a: Buchi, b: Buchi, lassos) -> list:
    """Return the lassos on which ``a`` and ``b`` disagree."""
    return [w for w in lassos if a.accepts_lasso(*w) != b.accepts_lasso(*w)]


def mutations(rng: random.Random, text: str, count: int):
    """Yield ``count`` copies of ``text`` with one to three random edits (delete, insert, splice)."""
    for _ in range(count):
        t = list(text)
        for _ in range(rng.randint(1, 3)):
            i = rng.randrange(len(t) + 1)
            op = rng.random()
            if op < 0.4 and t:
                del t[min(i, len(t) - 1)]
            elif op < 0.8:
                t.insert(i, rng.choice('{}()[]:;!&|@"01 \n-abtfx*/'))
            else:
                j = rng.randrange(len(text))
                t[i:i] = text[j:j + rng.randint(1, 8)]
        yield "".join(t)
