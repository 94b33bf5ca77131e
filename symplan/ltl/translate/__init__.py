"""Translate LTL formulas to state-based Büchi automata (paper, Def. 2.3), natively.

The pipeline of Gastin & Oddoux (CAV 2001, LTL2BA), each stage with its simplifications,
followed by simulation-based reductions:

    formula ─nnf/simplify─▶ very weak alternating automaton (alternating.py)
            ─▶ transition-based generalized Büchi (generalized.py) ─reduce─▶
            ─▶ state-based Büchi (degeneralize.py) ─reduce─▶ Buchi

An unsatisfiable formula gives the automaton with zero states (no initial state): it accepts
nothing. Same formula, same automaton: states are numbered q0, q1, … breadth first from the
initial states, q0 initial.
"""

from __future__ import annotations

from ...automata.buchi import Buchi
from ...automata.limits import Work
from ...automata.simulation import SimulationMemo
from ...errors import ResourceLimit
from ...automata.reduce import (
    Graph, clear_rejecting_marks, clear_transient_marks, new_manager, simulation_reduce, to_buchi, trim,
)
from ..normal import nnf, simplify as simplify_ltl
from ..syntax import And, Finally, Formula, Globally, Next, Or, conj, disj, props
from .alternating import build_alternating
from .degeneralize import degeneralize_best, drop_implied_marks
from .generalized import build_generalized

__all__ = ["translate"]


def split_globally(f: Formula) -> Formula:
    """Rewrite G(a ∧ b) to G a ∧ G b, G X a to X G a, and X G F a to G F a, everywhere.

    All three are LTL laws (the last because G F a does not depend on a prefix). They give
    each G F φ a state of its own, where the alternating automaton handles it best.
    """
    kids = f.children()
    if not kids:
        return f
    if isinstance(f, Globally):
        arg = split_globally(f.arg)
        if isinstance(arg, And):
            return conj(*(split_globally(Globally(a)) for a in arg.args))
        if isinstance(arg, Next):
            return split_globally(Next(Globally(arg.arg)))
        return f if arg is f.arg else Globally(arg)
    if isinstance(f, Next):
        arg = split_globally(f.arg)
        if isinstance(arg, Globally) and isinstance(arg.arg, Finally):
            return arg
        if isinstance(arg, And) and all(_is_recurrence(a) for a in arg.args):
            return arg
        return f if arg is f.arg else Next(arg)
    new = tuple(split_globally(k) for k in kids)
    # Identity, not ==: equal but distinct deep formulas compare by deep recursion.
    if all(a is b for a, b in zip(new, kids)):
        return f
    if isinstance(f, And):
        return conj(*new)
    if isinstance(f, Or):
        return disj(*new)
    return type(f)(*new)


def _is_recurrence(f: Formula) -> bool:
    return isinstance(f, Globally) and isinstance(f.arg, Finally)


def translate(formula: Formula | str, *, max_states: int = 5000, simplify: bool = True) -> Buchi:
    """Return a state-based Büchi automaton accepting exactly the words satisfying ``formula``.

    ``formula`` is a Formula or text (parsed with ``symplan.ltl.parse.parse``). Every
    intermediate automaton (alternating, generalized, Büchi) is limited to ``max_states``
    states, 20 × ``max_states`` transitions and 400 × max(``max_states``, 5000) steps of reduction work
    (``automata.limits``); beyond, ``ResourceLimit`` is raised before memory or patience runs
    out. ``simplify`` applies
    the sound LTL rewrites of ``symplan.ltl.normal`` first.
    """
    from ...arguments import positive_int, require, text_or_formula

    text_or_formula(formula, "translate", "formula")
    positive_int(max_states, "translate", "max_states")
    require(simplify, bool, "translate", "simplify", "True or False")
    if isinstance(formula, str):
        from ..parse import parse

        formula = parse(formula)
    try:
        return _translate(formula, max_states, simplify)
    except RecursionError:
        # The automaton stages walk formulas and guards iteratively; what is left recursive
        # (the rewrites, nested ∧/∨ in one transition) is bounded by the parser's depth limit,
        # but a Formula built in code can be deeper.
        raise ResourceLimit(
            "the formula is nested too deeply for the translator (Python's recursion limit); "
            "split it or flatten nested ∧/∨"
        ) from None


def _translate(formula: Formula, max_states: int, simplify: bool) -> Buchi:
    ap = tuple(sorted(props(formula)))
    f = nnf(formula)
    if simplify:
        f = nnf(simplify_ltl(f))
    f = split_globally(f)
    bdd = new_manager(ap)
    vwaa = build_alternating(f, ap, bdd, max_states)
    gba = build_generalized(vwaa, max_states)
    g = Graph(bdd, ap, len(gba.states), gba.initial, gba.edges, gba.num_marks, None)
    work = Work(max_states)
    # Reverse simulation pays on the Büchi automaton, hardly on the generalized one.
    g = drop_implied_marks(clear_rejecting_marks(clear_transient_marks(trim(g))))
    g = simulation_reduce(g, reverse=False, work=work)
    given_up: set[str] = set()  # simulations too costly on one candidate are so on the next
    memo: SimulationMemo = {}  # candidates (and rounds) often simulate the same automaton
    g = degeneralize_best(
        g, max_states, lambda h: simulation_reduce(h, work=work, given_up=given_up, memo=memo), work=work
    )
    return to_buchi(g)
