"""Compute simulation preorders of a labelled automaton by signature refinement.

The method of Babiak, Křetínský, Řehák and Strejček (TACAS 2012), as in Spot: each class of
states gets a BDD variable; a state's signature is the disjunction, over its edges, of
label ∧ marks ∧ (the classes that simulate the target's class). Then "q simulates p" holds
exactly when sig(p) ⇒ sig(q), and the states with equal signatures form the next partition.
Iterating from the total relation reaches the direct simulation preorder. Run on reversed
edges (with the initial states as edges from a virtual source) it gives the reverse one.
"""

from __future__ import annotations

from typing import Any, Sequence

__all__ = ["simulation_classes"]

Bdd = Any  # a dd Function


def _vars(bdd, prefix: str, count: int) -> list[Bdd]:
    names = [f"{prefix}{i}" for i in range(count)]
    missing = [v for v in names if v not in bdd.vars]
    if missing:
        bdd.declare(*missing)
    return [bdd.var(v) for v in names]


def simulation_classes(
    bdd,
    num_states: int,
    edges: Sequence[tuple[int, Bdd, int, int]],
    num_marks: int,
    state_sig: Sequence[Bdd],
) -> tuple[list[int], list[set[int]]]:
    """Return ``(cls, above)``: the class of each state and, per class, the classes that simulate it.

    ``edges`` are ``(src, label, marks, dst)`` with ``marks`` a bit mask of ``num_marks``
    marks; q may simulate p only where ``state_sig[p] ⇒ state_sig[q]`` (acceptance, initial
    flags) — those BDDs must not use the labels' variables. Edges whose source has
    ``state_sig`` false are ignored. Two states get the same class exactly when they simulate
    each other; ``above[c]`` contains ``c``.
    """
    mark_vars = _vars(bdd, "_m", num_marks)
    out: list[list[tuple[Bdd, int, int]]] = [[] for _ in range(num_states)]
    for src, label, marks, dst in edges:
        m = bdd.true
        for k in range(num_marks):
            if not marks >> k & 1:
                m &= ~mark_vars[k]
        out[src].append((label & m, dst))

    cls, above = _partition(bdd, list(state_sig))
    while True:
        class_vars = _vars(bdd, "_c", len(above))
        image = []
        for c in range(len(above)):
            r = bdd.true
            for d in sorted(above[c]):
                r &= class_vars[d]
            image.append(r)
        sig = []
        for p in range(num_states):
            s = bdd.false
            for term, dst in out[p]:
                s |= term & image[cls[dst]]
            sig.append(state_sig[p] & s)
        new_cls, new_above = _partition(bdd, sig, cls, above)
        if new_cls == cls and new_above == above:
            return cls, above
        cls, above = new_cls, new_above


def _partition(bdd, sig, old_cls=None, old_above=None):
    ids: dict[Bdd, int] = {}
    cls = []
    reps = []
    for p, s in enumerate(sig):
        c = ids.get(s)
        if c is None:
            c = ids[s] = len(reps)
            reps.append(p)
        cls.append(c)
    above: list[set[int]] = []
    for i, p in enumerate(reps):
        row = set()
        for j, q in enumerate(reps):
            if old_cls is not None and old_cls[q] not in old_above[old_cls[p]]:
                continue  # the relation only shrinks
            if i == j or (sig[p] & ~sig[q]) == bdd.false:
                row.add(j)
        above.append(row)
    return cls, above
