"""The library's front door: ``plan(system, formula, pi) -> Plan``, verified before it is returned.

Steps, each timed into ``Plan.seconds``: ``translate`` (parse, check the propositions, conjoin
``G F pi``, LTL → Büchi), ``plan`` (the engine), ``verify`` (``symplan.verify``, which trusts
nothing the engine computed). A plan that fails verification is a planner bug and raises
``VerificationError`` instead of being returned.
"""

from __future__ import annotations

import importlib
import inspect
import time
import warnings
from dataclasses import replace
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from .arguments import positive_int, require, system_like, text_or_formula
from .engine_choice import AUTO, choose
from .errors import ArgumentError, ModelError, ResourceLimit, SymplanError, UnknownPropositionError, VerificationError
from .ltl.syntax import Formula, props
from .result import COST_MODES, Plan
from .verify import check, specification

if TYPE_CHECKING:
    from .automata.buchi import Buchi
    from .result import Lasso
    from .systems.ts import WeightedTS

__all__ = ["plan", "ENGINES", "UnusedPropositionWarning"]


class UnusedPropositionWarning(UserWarning):
    """A mission automaton names propositions that label no state of the system."""

#: Engine name → module providing ``solve(system, automaton, pi, cost="suffix", **options) -> Lasso``.
ENGINES = {"symbolic": "symplan.symbolic", "explicit": "symplan.explicit"}


def _solver(engine: str) -> Callable[..., Lasso]:
    if engine not in ENGINES:
        raise ArgumentError(f"unknown engine {engine!r}; choose one of {', '.join(ENGINES)}")
    solve = getattr(importlib.import_module(ENGINES[engine]), "solve", None)
    if solve is None:
        raise SymplanError(f"the {engine} engine is not available in this version of symplan")
    return solve


def _check_arguments(system: Any, formula: Any, pi: Any, automaton: Any, engine: Any, cost: Any,
                     max_states: Any, verify: Any) -> None:
    """Raise ``ArgumentError`` naming the first argument of ``plan`` that is of the wrong type or value."""
    from .automata.buchi import Buchi

    system_like(system, "plan", ("names", "labels", "propositions", "num_states", "initial"))
    text_or_formula(formula, "plan", "formula", optional=True)
    if pi is None:
        raise ArgumentError("plan: pi, the optimizing proposition, is required (e.g. \"upload\")")
    text_or_formula(pi, "plan", "pi")
    if automaton is not None:
        require(automaton, Buchi, "plan", "automaton",
                "a Buchi (e.g. symplan.automata.hoa.load_hoa(path)) or None")
    names = ", ".join((AUTO, *ENGINES))
    require(engine, str, "plan", "engine", f"one of {names}")
    if engine != AUTO and engine not in ENGINES:
        raise ArgumentError(f"plan: unknown engine {engine!r}; choose one of {names}")
    require(cost, str, "plan", "cost", f"one of {', '.join(map(repr, COST_MODES))}")
    if cost not in COST_MODES:
        raise ArgumentError(f"plan: unknown cost mode {cost!r}; choose one of {', '.join(COST_MODES)}")
    positive_int(max_states, "plan", "max_states")
    require(verify, bool, "plan", "verify", "True or False")


def _accepted_options(engine: str, cost: str) -> set[str]:
    """Return the names of the options the engine's ``solve`` takes in cost mode ``cost``."""
    params = inspect.signature(_solver(engine)).parameters
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        taken = getattr(importlib.import_module(ENGINES[engine]), "options", None)
        return set(taken(cost)) if taken is not None else {"*"}
    return {n for n, p in params.items() if p.kind is inspect.Parameter.KEYWORD_ONLY}


def _check_engine_options(engine: str, cost: str, options: dict[str, Any]) -> None:
    """Refuse options the engine does not take, before any work (``ArgumentError``)."""
    if not options:
        return
    accepted = _accepted_options(engine, cost)
    unknown = sorted(set(options) - accepted) if "*" not in accepted else []
    if unknown:
        raise ArgumentError(f"plan: unknown option{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))} "
                            f"for the {engine} engine (cost {cost}); it takes {', '.join(sorted(accepted)) or 'none'}")


def _engine_of_options(cost: str, options: dict[str, Any]) -> tuple[str, str] | None:
    """With ``engine="auto"``: return (engine, reason) when the options are one engine's only, else ``None``.

    Options are engine-specific (``method="seg"`` is the symbolic engine's), so naming them
    names the engine; options that neither engine takes are refused (``ArgumentError``).
    """
    if not options:
        return None
    engines = ("explicit",) if cost == "average" else tuple(ENGINES)
    takers = []
    for name in engines:
        accepted = _accepted_options(name, cost)
        if "*" in accepted or set(options) <= accepted:
            takers.append(name)
    if not takers:
        unknown = sorted(options)
        raise ArgumentError(f"plan: unknown option{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))} "
                            f"for either engine (cost {cost}); name the engine whose options they are")
    if len(takers) > 1:
        return None
    named = ", ".join(sorted(options))
    return takers[0], f"the option{'s' if len(options) > 1 else ''} {named} only the {takers[0]} engine takes"


def _check_propositions(system: WeightedTS, used: frozenset[str]) -> None:
    unknown = used - system.propositions
    if unknown:
        raise UnknownPropositionError(unknown, system.propositions)


def plan(
    system: WeightedTS,
    formula: Formula | str | None = None,
    pi: Formula | str | None = None,
    *,
    automaton: Buchi | None = None,
    engine: str = "auto",
    cost: str = "suffix",
    epsilon: Any = None,
    max_states: int = 5000,
    verify: bool = True,
    **engine_options: Any,
) -> Plan:
    """Return a run of ``system`` satisfying ``formula ∧ G F pi`` that minimizes the cost ``cost``.

    Parameters
    ----------
    system : the weighted transition system T.
    formula : the mission ϕ (LTL text or a ``Formula``); ``G F pi`` is conjoined unless it is
        already a top-level conjunct (the paper's form (1)).
    pi : the optimizing proposition, a propositional formula over the system's propositions.
    automaton : the mission as a Büchi automaton instead of a formula (``formula`` must then be
        ``None``; nothing is conjoined). The engines still only return runs on which π holds
        infinitely often — any other run has infinite cost — so the automaton need not say GF π.
    engine : ``"auto"`` (the default: the engine ``symplan.engine_choice`` predicts faster for
        this system and automaton — on explicit systems symbolic up to 10,000 product states
        while the explicit engine is not imported yet (it starts sooner), explicit beyond while
        its estimated memory fits what is available and for cost average, symbolic otherwise;
        engine options only one engine takes,
        such as ``method="seg"``, choose that engine; ``Plan.engine_choice`` says why),
        ``"symbolic"`` (BDDs) or ``"explicit"`` (the paper's Algorithms 1–2).
    cost : ``"suffix"`` minimizes C (eq. 2), ``"run"`` C′ (eq. 5), ``"lex"`` C′ among the
        runs minimizing C (Remark 4.12); ``"average"`` (explicit engine only) the long-run
        average time between successive π's, λ* = inf lim sup (time of the n-th π)/n:
        ``Plan.cost`` is λ*, ``cost_lasso`` the returned lasso's average, ``attained``
        whether they are equal (otherwise the lasso is within ``epsilon`` of λ*).
    epsilon : cost ``"average"`` only: the relative tolerance of the lasso's average when no
        lasso attains λ* (exact, > 0; default 1/100).
    max_states : the largest Büchi automaton the translation may build, or ``automaton`` may
        have (``ResourceLimit``); a positive integer.
    verify : re-check the plan with ``symplan.verify`` (``Plan.verified``).
    engine_options : passed to the engine's ``solve``.

    Raises ``ArgumentError`` (a ``ModelError`` and a ``TypeError``) naming the argument when one
    is of the wrong type or value (``plan(None, ...)``, a list for ``pi``, a string for
    ``automaton``, an option the engine does not take, ``max_states=0``), before any work;
    ``UnknownPropositionError`` when the formula or pi names a proposition no state
    carries, ``Infeasible`` when no run satisfies the specification, ``VerificationError``
    when the engine's answer does not check out.
    """
    _check_arguments(system, formula, pi, automaton, engine, cost, max_states, verify)
    if (formula is None) == (automaton is None):
        raise ArgumentError("plan needs the mission as either a formula or an automaton")
    if cost == "average" and engine == "symbolic":  # said before translating, and before any option reaches it
        raise ModelError("the symbolic engine does not plan cost average; use the explicit engine")
    if epsilon is not None:
        if cost != "average":
            raise ArgumentError(f"plan: epsilon applies to cost average only, not to cost {cost!r}")
        engine_options = {**engine_options, "epsilon": epsilon}
    reason = None
    if engine == AUTO:
        by_options = _engine_of_options(cost, engine_options)
        if by_options is not None:
            engine, reason = by_options
    if engine != AUTO:
        _check_engine_options(engine, cost, engine_options)
    seconds: dict[str, float] = {}

    start = time.perf_counter()
    from .ltl.parse import as_formulas  # lazily: ``import symplan`` stays cheap (lark)

    mission, pi = as_formulas(formula, pi)
    _check_propositions(system, props(pi) | (props(mission) if mission is not None else frozenset()))
    if mission is not None:
        from .ltl.translate import translate

        try:
            automaton = translate(specification(mission, pi), max_states=max_states)
        except MemoryError:
            from .memory import out_of_memory

            raise out_of_memory("the translation of the formula") from None
    else:
        assert automaton is not None  # _check_arguments: exactly one of formula and automaton
        if automaton.num_states > max_states:
            raise ResourceLimit(f"the automaton has {automaton.num_states} states, more than the limit of "
                                f"{max_states} (max_states)")
        # An automaton may declare propositions no state carries (tools often keep the whole AP):
        # they are simply false on every run, so say so instead of refusing the automaton.
        unused = automaton.ap - system.propositions
        if unused:
            warnings.warn(
                f"the automaton's proposition{'s' if len(unused) > 1 else ''} "
                f"{', '.join(map(repr, sorted(unused)))} label no state of the system: false on every run",
                UnusedPropositionWarning,
                stacklevel=2,
            )
    seconds["translate"] = time.perf_counter() - start

    if engine == AUTO:
        choice = choose(system, automaton.num_states, cost)
        engine, reason = choice.engine, choice.reason
    solve = _solver(engine)
    start = time.perf_counter()
    try:
        lasso = solve(system, automaton, pi, cost=cost, **engine_options)
    except MemoryError:  # the product outgrew this process's memory: a resource limit, not a bug
        from .memory import out_of_memory

        raise out_of_memory(f"the {engine} engine on {system.num_states} states × {automaton.num_states} "
                            "Büchi states") from None
    seconds["plan"] = time.perf_counter() - start

    names = system.names
    result = Plan(
        prefix=tuple(names[q] for q in lasso.prefix),
        suffix=tuple(names[q] for q in lasso.suffix),
        cost=lasso.cost,
        cost_run=lasso.cost_run,
        cost_mode=cost,
        engine=engine,
        backend=lasso.stats.get("backend"),
        buchi_states=automaton.num_states,
        product_states=system.num_states * automaton.num_states,
        reachable_states=lasso.reachable_states,
        seconds=seconds,
        buchi_path=lasso.buchi_path,
        stats=lasso.stats,
        cost_lasso=lasso.cost_lasso,
        attained=lasso.attained,
        epsilon=lasso.epsilon,
        engine_choice=reason,
    )
    if not verify:
        return result
    start = time.perf_counter()
    # A formula is checked by lasso semantics (independent of its translation); a user's
    # automaton by its own acceptance.
    reasons = check(system, mission, pi, result, automaton=automaton if mission is None else None)
    seconds["verify"] = time.perf_counter() - start
    if reasons:
        raise VerificationError(
            f"the {engine} engine returned a plan that does not verify: {'; '.join(reasons)}"
        )
    return replace(result, seconds=dict(seconds), verified=True)
