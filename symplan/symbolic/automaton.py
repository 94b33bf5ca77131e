"""Encode a Büchi automaton over a layout: its states in binary, its guards over system states.

A guard is a propositional formula over AP; replacing each proposition by the BDD of the
system states it labels turns it into the set of system states whose label the guard accepts.
The alphabet 2^AP is never enumerated. The transition relation reads the label of the *source*
system state (paper, Def. 4.1): Δ(x, b, b') holds iff b –L(x)→ b'.
"""

from __future__ import annotations

from typing import Any, Callable

from ..automata.buchi import Buchi
from .encoding import formula_bdd
from .layout import BUCHI, Layout

__all__ = ["BuchiEncoding"]


class BuchiEncoding:
    """The automaton's initial, accepting and transition BDDs over ``layout``'s Büchi field."""

    def __init__(self, automaton: Buchi, layout: Layout, label: Callable[[str], Any]):
        bdd = layout.bdd
        self.automaton = automaton
        cur, nxt = layout.cur(BUCHI), layout.nxt(BUCHI)
        self.valid = cur.lt_const(automaton.num_states)
        self.initial = bdd.false
        for s in sorted(automaton.initial):
            self.initial |= cur.eq_const(s)
        self.accepting = bdd.false
        for s in sorted(automaton.accepting):
            self.accepting |= cur.eq_const(s)
        guards: dict[Any, Any] = {}
        delta = bdd.false
        for src in range(automaton.num_states):
            out = bdd.false
            for guard, dst in automaton.out_edges[src]:
                g = guards.get(guard)
                if g is None:
                    g = guards[guard] = formula_bdd(bdd, guard, label)
                out |= g & nxt.eq_const(dst)
            delta |= cur.eq_const(src) & out
        #: Δ(x, b, b') over the system's cur bits and the Büchi cur and nxt bits.
        self.delta = delta
