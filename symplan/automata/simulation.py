"""Compute simulation preorders of a labelled automaton by signature refinement.

The method of Babiak, Křetínský, Řehák and Strejček (TACAS 2012), as in Spot: each class of
states gets a BDD variable; a state's signature is the disjunction, over its edges, of
label ∧ marks ∧ (the classes that simulate the target's class). Then "q simulates p" holds
exactly when sig(p) ⇒ sig(q), and the states with equal signatures form the next partition.
Iterating from the total relation reaches the direct simulation preorder. Run on reversed
edges (with the initial states as edges from a virtual source) it gives the reverse one.

The same refinement runs in two forms: on BDDs (``_refine``, any alphabet, marks) and, for
unmarked edges over a small alphabet, on letter sets (``_refine_letters``: labels as integers,
``letters.py``), where a signature cannot outgrow its budget the way a BDD over many class
variables can. Both give the same classes, numbered alike.
"""

from __future__ import annotations

from typing import Any, Hashable, Sequence

from .bddvars import aux
from .letters import LetterSets
from .limits import Work

__all__ = ["simulation_classes", "SimulationMemo", "TooCostly", "SIGNATURE_NODES", "SIMULATION_STEPS"]

Bdd = Any  # a dd Function
# A round's signatures may take this many BDD nodes per edge (and at least the floor) before
# the simulation is given up: a signature is a disjunction of one term per edge, which is
# usually small, but in a reverse simulation of G(p0 -> F q0) & … & G(p4 -> F q4) it grows
# to gigabytes. A reduction is optional: giving it up leaves a correct, larger automaton. On
# the formulas of benchmarks/translator_sizes.py a round's signatures take at most 16,905
# nodes, a third of the floor.
SIGNATURE_NODES = (16, 50_000)
# Steps one simulation may take per edge and state (and at least the floor) before it is
# given up: refinement takes a round per state of a chain (X X … X a, 350 deep: 350 rounds of
# 350 signatures), which a reduction is not worth. On the formulas of
# benchmarks/translator_sizes.py a simulation takes at most 25 steps per edge and state and
# 12,400 in all, so these bounds change none of their automata.
SIMULATION_STEPS = (200, 100_000)
_SIZE_EVERY = 8  # unions between two readings of a signature's size
_CHARGE_EVERY = 64  # edges of one state between two charges of its signature's size
_SIFT_ABOVE_MARKS = 6  # more marks than this: let CUDD reorder while signatures are built


# What simulation_classes computed, by its arguments: the classes, the classes above each, and
# the steps it took.
SimulationMemo = dict[tuple[Any, ...], tuple[tuple[int, ...], tuple[frozenset[int], ...], int]]


class TooCostly(Exception):
    """The signatures outgrew ``SIGNATURE_NODES`` or the refinement its ``SIMULATION_STEPS``:
    this simulation is not worth computing (callers keep the automaton as it is)."""


def _vars(bdd: Any, prefix: str, count: int) -> list[Bdd]:
    # Auxiliary names (bddvars.aux) can never be a proposition's variable.
    names = [aux(f"{prefix}{i}") for i in range(count)]
    known = bdd.vars  # a new set per reading
    missing = [v for v in names if v not in known]
    if missing:
        bdd.declare(*missing)
    return [bdd.var(v) for v in names]


def simulation_classes(
    bdd: Any,
    num_states: int,
    edges: Sequence[tuple[int, Bdd, int, int]],
    num_marks: int,
    state_sig: Sequence[Bdd],
    work: Work | None = None,
    memo: SimulationMemo | None = None,
    by_letters: bool = False,
) -> tuple[list[int], list[set[int]]]:
    """Return ``(cls, above)``: the class of each state and, per class, the classes that simulate it.

    ``edges`` are ``(src, label, marks, dst)`` with ``marks`` a bit mask of ``num_marks``
    marks; q may simulate p only where ``state_sig[p] ⇒ state_sig[q]`` (acceptance, initial
    flags) — those BDDs must not use the labels' variables. Edges whose source has
    ``state_sig`` false are ignored. Two states get the same class exactly when they simulate
    each other; ``above[c]`` contains ``c``. Each round spends a step of ``work`` (when
    given) per edge and per pair of classes compared, and one per node of each signature
    as it grows. Raises ``TooCostly`` when a round's signatures pass ``SIGNATURE_NODES`` or
    the simulation's steps pass ``SIMULATION_STEPS`` (callers then skip the reduction), and
    ResourceLimit when ``work`` runs out.

    With ``by_letters``, edges with no marks over at most ``letters.MAX_LETTER_VARS`` variables
    are refined with labels as letter sets (``_refine_letters``): the same result, and no
    signature BDD to outgrow its budget (what reverse simulations, with their many
    predecessors per state, need); elsewhere the BDD refinement, which is faster when the
    signatures stay small.

    With a ``memo`` (one per BDD manager and translation), a simulation asked again of the same
    automaton (the translator's candidate degeneralizations and the rounds of a reduction
    often meet the same one) returns what it returned, charging ``work`` the steps it took
    then; where those steps no longer fit its budget it is computed again, as without a memo.
    """
    if num_states == 1:  # nothing to compare: the one state simulates itself
        return [0], [{0}]
    key = None
    if memo is not None and num_marks <= _SIFT_ABOVE_MARKS:  # no reordering: nothing else changes
        key = (num_states, tuple(edges), num_marks, tuple(state_sig))
        known = memo.get(key)
        if known is not None:
            known_cls, known_above, known_steps = known
            budget = _Steps(work, len(edges) + num_states)
            if known_steps <= budget.limit:
                budget.spend(known_steps)
                return list(known_cls), [set(a) for a in known_above]
    mark_vars = _vars(bdd, "m", num_marks)
    # A signature relates an edge's marks to its label: for GF p1 & … & GF pn the marks must
    # sit beside the labels, for p0 U (p1 U … U p19) above them, else a signature takes
    # millions of nodes. So CUDD's sifting may reorder while signatures are built; the order
    # is put back afterwards, so guards (and everything else) do not depend on it. With few
    # marks the blow-up is at most 2^marks and sifting costs more than it saves (u-left n=7:
    # 0.3 s without, 0.5 s with).
    if num_marks <= _SIFT_ABOVE_MARKS:
        steps = _Steps(work, len(edges) + num_states)
        letters = None
        if by_letters and all(m == 0 for _, _, m, _ in edges):
            letters = LetterSets.of(bdd, (label for _, label, _, _ in edges))
        if letters is not None:
            cls, above = _refine_letters(bdd, num_states, edges, state_sig, steps, letters)
        else:
            cls, above = _refine(bdd, num_states, edges, num_marks, state_sig, steps, mark_vars)
        if key is not None and memo is not None:
            memo[key] = (tuple(cls), tuple(frozenset(a) for a in above), steps.used)
        return cls, above
    saved = sorted(bdd.vars, key=bdd.level_of_var)
    bdd.configure(reordering=True)
    try:
        return _classes(bdd, num_states, edges, num_marks, state_sig, work, mark_vars)
    finally:
        bdd.configure(reordering=False)
        new = sorted(set(bdd.vars) - set(saved), key=bdd.level_of_var)  # class variables
        bdd.reorder({v: i for i, v in enumerate(saved + new)})


class _Steps:
    """The steps of one simulation: charged to the translation's ``work`` too, and given up
    (``TooCostly``) past their own budget, ``SIMULATION_STEPS`` per edge and state but at
    most half of what is left of ``work`` (a reduction never uses the translation's last
    steps: without it the translation still finishes)."""

    def __init__(self, work: Work | None, size: int):
        self.work = work
        per_item, floor = SIMULATION_STEPS
        self.limit = max(floor, per_item * size)
        if work is not None:
            self.limit = min(self.limit, (work.limit - work.used) // 2)
        self.used = 0

    def spend(self, steps: int) -> None:
        self.used += steps
        if self.used > self.limit:  # first: a reduction gives up before the translation must
            raise TooCostly()
        if self.work is not None:
            self.work.spend(steps)


def _classes(bdd: Any, num_states: int, edges: Sequence[tuple[int, Bdd, int, int]], num_marks: int,
             state_sig: Sequence[Bdd], work: Work | None, mark_vars: list[Bdd]) -> tuple[list[int], list[set[int]]]:
    steps = _Steps(work, len(edges) + num_states)
    return _refine(bdd, num_states, edges, num_marks, state_sig, steps, mark_vars)


def _refine(bdd: Any, num_states: int, edges: Sequence[tuple[int, Bdd, int, int]], num_marks: int,
            state_sig: Sequence[Bdd], work: _Steps, mark_vars: list[Bdd]) -> tuple[list[int], list[set[int]]]:
    work.spend(len(edges) * (num_marks + 1))
    out: list[list[tuple[Bdd, int]]] = [[] for _ in range(num_states)]
    for src, label, marks, dst in edges:
        m = bdd.true
        for k in range(num_marks):
            if not marks >> k & 1:
                m &= ~mark_vars[k]
        out[src].append((label & m, dst))

    per_edge, floor = SIGNATURE_NODES
    cap = max(floor, per_edge * (len(edges) + num_states))
    cls, above = _partition(bdd, list(state_sig))
    while True:
        class_vars = _vars(bdd, "c", len(above))
        image = []
        for c in range(len(above)):
            r = bdd.true
            for d in sorted(above[c]):
                r &= class_vars[d]
            image.append(r)
        sig = []
        nodes = 0  # in the signatures of this round so far
        for p in range(num_states):
            s = bdd.false
            size = 0
            last = len(out[p])
            for i, (term, dst) in enumerate(out[p], 1):
                s |= term & image[cls[dst]]
                # Signatures growing to millions of nodes stop here, not at the memory's end
                # (reading the size costs about what a union does: every few unions).
                if i % _SIZE_EVERY == 0 or i == last:
                    size = s.dag_size
                    if nodes + size > cap:
                        raise TooCostly()
                    if i % _CHARGE_EVERY == 0:
                        # A union costs about the size of what it builds: charge that for
                        # states with many edges (the others are paid for per edge).
                        work.spend(size)
            nodes += size
            sig.append(state_sig[p] & s)
        new_cls, new_above = _partition(bdd, sig, cls, above, work)
        work.spend(len(edges))
        if new_cls == cls and new_above == above:
            return cls, above
        cls, above = new_cls, new_above


def _number_signatures(sigs: Sequence[Hashable]) -> tuple[list[int], list[int]]:
    """Number the distinct signatures in order of first appearance: each state's class, each class's first state."""
    ids: dict[Hashable, int] = {}
    cls: list[int] = []
    reps: list[int] = []
    for p, s in enumerate(sigs):
        c = ids.get(s)
        if c is None:
            c = ids[s] = len(reps)
            reps.append(p)
        cls.append(c)
    return cls, reps


def _partition(bdd: Any, sig: Sequence[Bdd], old_cls: list[int] | None = None, old_above: list[set[int]] | None = None,
               work: Work | _Steps | None = None) -> tuple[list[int], list[set[int]]]:
    cls, reps = _number_signatures(sig)
    # The relation only shrinks: q can simulate p now only if q's old class simulated p's.
    # Comparing just those pairs keeps a round near-linear when the relation is sparse.
    by_old: dict[int, list[int]] = {}
    if old_cls is not None:
        for j, q in enumerate(reps):
            by_old.setdefault(old_cls[q], []).append(j)
    above: list[set[int]] = []
    for i, p in enumerate(reps):
        candidates: Sequence[int]
        if old_cls is None or old_above is None:
            candidates = range(len(reps))
        else:
            candidates = [j for c in old_above[old_cls[p]] for j in by_old.get(c, ())]
        if work is not None:
            work.spend(len(candidates))
        row = set()
        for j in candidates:
            if i == j or (sig[p] & ~sig[reps[j]]) == bdd.false:
                row.add(j)
        above.append(row)
    return cls, above


# A signature over letter sets: None when it is false (no edges, or a state_sig that is
# false), else (the state's state_sig, its terms (class, letters)).
_LetterSig = tuple[Bdd, frozenset[tuple[int, int]]] | None


def _refine_letters(bdd: Any, num_states: int, edges: Sequence[tuple[int, Bdd, int, int]],
                    state_sig: Sequence[Bdd], work: _Steps, letters: LetterSets) -> tuple[list[int], list[set[int]]]:
    """The refinement of ``_refine`` for edges with no marks, labels as letter sets (``letters``).

    A signature is a union of terms label ∧ (the classes above the target's class): on each
    letter, a function of the class variables that is positive, so its prime terms are its
    smallest ones, those of the classes no other class read on that letter is above. Keeping,
    per class, the letters where no class above it is read gives a form two states share
    exactly when their signature BDDs are equal; and one signature implies another when the
    letters of each of its classes c are read by the other's classes above c. So the classes
    (numbered as ``_refine`` numbers them) and the relation are those of ``_refine``, with
    no BDD whose size grows with the class variables (the reverse simulation of
    G(p0 -> F q0) & … & G(p4 -> F q4) is given up at the node budget with BDDs, done in a
    tenth of the time with letters). Steps are charged as ``_refine`` charges them, and one
    for each class compared beside another.
    """
    work.spend(len(edges))
    is_false = [s == bdd.false for s in state_sig]
    out: list[list[tuple[int, int]]] = [[] for _ in range(num_states)]
    for src, label, _, dst in edges:
        if not is_false[src]:
            b = letters.bits(label)
            if b:
                out[src].append((b, dst))
    cls, above = _partition(bdd, list(state_sig))
    sig_implies: dict[tuple[Bdd, Bdd], bool] = {}

    def state_implies(a: Bdd, b: Bdd) -> bool:
        r = sig_implies.get((a, b))
        if r is None:
            r = sig_implies[(a, b)] = a == b or (a & ~b) == bdd.false
        return r

    while True:
        sigs: list[_LetterSig] = []
        rows: list[dict[int, int]] = []  # per state: class -> letters, the terms of sigs
        for p in range(num_states):
            if is_false[p] or not out[p]:
                sigs.append(None)
                rows.append({})
                continue
            read: dict[int, int] = {}  # class -> letters of the edges into it
            for b, d in out[p]:
                c = cls[d]
                read[c] = read.get(c, 0) | b
            kept: dict[int, int] = {}
            steps = 0
            for c, b in read.items():
                ups = above[c].intersection(read)  # c among them
                if len(ups) > 1:
                    for c2 in ups:
                        if c2 != c:
                            b &= ~read[c2]
                    steps += len(ups) - 1
                if b:
                    kept[c] = b
            if steps:
                work.spend(steps)
            sigs.append((state_sig[p], frozenset(kept.items())))
            rows.append(kept)
        new_cls, new_above = _partition_letters(sigs, rows, above, cls, state_implies, work)
        work.spend(len(edges))
        if new_cls == cls and new_above == above:
            return cls, above
        cls, above = new_cls, new_above


def _partition_letters(sigs: Sequence[_LetterSig], rows: Sequence[dict[int, int]], old_above: list[set[int]],
                       old_cls: list[int], state_implies: Any, work: _Steps) -> tuple[list[int], list[set[int]]]:
    """``_partition`` on letter-set signatures (``_refine_letters``; ``rows`` holds their terms)."""
    cls, reps = _number_signatures(sigs)
    by_old: dict[int, list[int]] = {}
    for j, q in enumerate(reps):
        by_old.setdefault(old_cls[q], []).append(j)
    covers: dict[tuple[int, int], int] = {}  # (state, class) -> letters it reads into classes above

    def implies(p: int, q: int) -> bool:
        """Whether the signature of state p implies that of state q (neither false)."""
        rq = rows[q]
        for c, b in rows[p].items():
            r = covers.get((q, c))
            if r is None:
                r = 0
                ups = old_above[c].intersection(rq)
                for c2 in ups:
                    r |= rq[c2]
                if len(ups) > 1:
                    work.spend(len(ups) - 1)
                covers[(q, c)] = r
            if b & ~r:
                return False
        return True

    above: list[set[int]] = []
    for i, p in enumerate(reps):
        candidates = [j for c in old_above[old_cls[p]] for j in by_old.get(c, ())]
        work.spend(len(candidates))
        sp = sigs[p]
        row = set()
        for j in candidates:
            q = reps[j]
            sq = sigs[q]
            if i == j or sp is None or (sq is not None and state_implies(sp[0], sq[0]) and implies(p, q)):
                row.add(j)
        above.append(row)
    return cls, above
