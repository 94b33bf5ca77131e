"""``symplan plan``: an optimal run of a weighted transition system under an LTL mission."""

from __future__ import annotations

import argparse
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from .. import numbers
from .frame import UsageError, Output, warn

if TYPE_CHECKING:
    from ..automata.buchi import Buchi

NAME = "plan"
HELP = "plan an optimal run of a weighted transition system under an LTL mission"


def add(p: argparse.ArgumentParser) -> None:
    from ..engine_choice import ENGINE_CHOICES
    from ..result import COST_MODES

    p.add_argument("system", metavar="SYSTEM.json",
                   help="the weighted transition system (JSON: docs/formats.md in the repository)")
    p.add_argument("-f", "--formula", help="the LTL mission; G F pi is conjoined when it is absent")
    p.add_argument("--pi", required=True, help="the optimizing proposition, a propositional formula (e.g. 'u1 | u2')")
    p.add_argument("--automaton", metavar="FILE.hoa",
                   help="the mission as a Büchi automaton (HOA v1, or a SPIN never claim) instead of --formula")
    p.add_argument("--engine", choices=ENGINE_CHOICES, default="auto",
                   help="auto (default): the engine measured faster for this system — on a system file symbolic "
                        "up to 10,000 product states (it starts sooner), explicit beyond while its estimated memory "
                        "fits what the machine has available (and with --cost average), else symbolic; the output "
                        "names the engine that ran and why")
    p.add_argument("--cost", choices=COST_MODES, default="suffix",
                   help="suffix: minimize C (eq. 2, default); run: C' (eq. 5); lex: C' among the runs minimizing C; "
                        "average: the long-run average time between successive pi's (explicit engine)")
    p.add_argument("--epsilon", default=None, metavar="E",
                   help="with --cost average: when no lasso attains the optimal average, return one within "
                        "the relative tolerance E (exact, > 0, e.g. 0.01 or 1/100; default 0.01)")
    p.add_argument("--max-states", type=int, default=5000, metavar="N",
                   help="Büchi automaton size limit, for the translation of --formula and for the --automaton "
                        "file alike (a HOA header declaring more is refused before its body is read; default 5000)")
    p.add_argument("--json", action="store_true", help="print the plan as one JSON document")


def run(args: argparse.Namespace, out: Output) -> int:
    import warnings

    from ..ltl.parse import parse_propositional
    from ..plan import plan as make_plan
    from ..systems.json_io import load_system

    if (args.formula is None) == (args.automaton is None):
        raise UsageError("give the mission with either --formula or --automaton FILE.hoa")
    if args.max_states < 1:
        raise UsageError(f"--max-states must be at least 1, not {args.max_states}")
    epsilon = _epsilon(args)
    engine = args.engine
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            system = load_system(args.system)
            pi = parse_propositional(args.pi, what="--pi")
            automaton = None
            if args.automaton is not None:
                automaton = _load_automaton(args.automaton, args.max_states)
            result = make_plan(system, args.formula, pi, automaton=automaton, engine=engine,
                               cost=args.cost, epsilon=epsilon, max_states=args.max_states)
        finally:
            for w in caught:  # the library warns (duplicate edges); the user sees one line each
                if issubclass(w.category, UserWarning):
                    warn(str(w.message))
    if args.json:
        out.json(result.to_json())
        return 0

    def num(x: Any) -> str:
        return numbers.decimal_text(x) or f"{x.numerator}/{x.denominator}"

    if result.cost_mode == "average":
        out.write(f"cost {num(result.cost)} (the optimal long-run average time between successive states "
                  f"where {args.pi} holds)")
        how = ("it attains the optimum" if result.attained else
               f"no lasso attains the optimum; this one is within {num(result.epsilon)} of it, relative")
        out.write(f"cost_lasso {num(result.cost_lasso)} (the returned lasso's average; {how})")
        out.write(f"cost_run {num(result.cost_run)} (C': the longest time between such states over the returned run)")
    else:
        out.write(f"cost {num(result.cost)} (C: the longest time between successive states where {args.pi} holds, "
                  "in the repeated suffix)")
        out.write(f"cost_run {num(result.cost_run)} (C': the longest such time over the whole run)")
    out.write(f"prefix: {' '.join(result.prefix) or '(empty)'}")
    out.write(f"suffix: {' '.join(result.suffix)}  (repeated)")
    backend = f", backend {result.backend}" if result.backend else ""
    why = f" (auto: {result.engine_choice})" if result.engine_choice else ""
    out.write(f"engine {result.engine}{backend}{why}, cost mode {result.cost_mode}, "
              f"{'verified' if result.verified else 'not verified'}")
    reachable = "" if result.reachable_states is None else f", {result.reachable_states} reachable"
    out.write(f"sizes: {result.buchi_states} Büchi states, {result.product_states} product states{reachable}")
    out.write("seconds: " + ", ".join(f"{k} {v:.3f}" for k, v in result.seconds.items()))
    return 0


def _epsilon(args: argparse.Namespace) -> Fraction | None:
    """Return --epsilon as an exact positive number, or None when not given (UsageError when bad)."""
    if args.epsilon is None:
        return None
    if args.cost != "average":
        raise UsageError(f"--epsilon applies to --cost average only, not to --cost {args.cost}")
    try:
        value = numbers.to_fraction(args.epsilon)
    except ValueError as err:
        raise UsageError(f"--epsilon must be an exact positive number: {err}") from None
    if value <= 0:
        raise UsageError(f"--epsilon must be positive, not {args.epsilon}")
    return value


def _load_automaton(path: str, max_states: int) -> Buchi:
    """Read a Büchi automaton file: a SPIN never claim if it says ``never``, else HOA v1 (at most ``max_states``)."""
    import re

    from ..automata.hoa import read_hoa
    from ..automata.neverclaim import read_never_claim
    from ..textfile import read_text

    text = read_text(path)
    # A never claim starts with ``never`` after optional comments; HOA with ``HOA:``.
    body = re.sub(r"/\*.*?\*/|//[^\n]*", "", text, flags=re.S).lstrip()
    if body.startswith("never"):
        return read_never_claim(text, where=path)  # plan() applies max_states to what it read
    return read_hoa(text, where=path, max_states=max_states)
