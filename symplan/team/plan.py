"""The team front door: ``plan_team(robots, formula, pi) -> TeamPlan``, verified before it is returned.

Steps, each timed into ``TeamPlan.seconds``: ``translate`` (parse, check that every proposition
is a team proposition, conjoin ``G F pi``, LTL → Büchi), ``plan`` (the team engine), ``verify``
(``symplan.team.verify``, which merges the robots' runs and trusts nothing the engine computed).
A plan that fails verification is a planner bug and raises ``VerificationError``.

Engines, each a module with ``solve_team(team, automaton, pi, cost="suffix", **options) -> TeamLasso``:
``symbolic`` (``symplan.symbolic.team``: per-robot relations, never the team TS) and
``explicit`` (``symplan.explicit.team``: the reachable team TS, then the single-robot optimal
run on it). ``auto`` picks by the team (``choose_engine``): options only one engine takes
decide for it; a team with a road-grid robot, or whose robots' positions combine to more than
``AUTO_EXPLICIT_POSITIONS``, goes to ``symbolic`` — the team TS grows as n^k with k robots, so
holding it explicitly stops being possible long before a conjunction of per-robot relations
does (two robots on an 8×8 grid: 93 s and 5.5 GB explicit, 0.9 s symbolic); a few small
explicit systems go to ``explicit``, whose fixpoint search does not mind the many arrival
phases of long, irregular edges that the symbolic engine steps through one time unit at a time
(two robots on the 26-state testbed, lengths rounded to 1 in, case A: 4.7 s against 34 s wall;
the exact testbed: 25 s, where the symbolic engine had not finished in 25 minutes).
"""

from __future__ import annotations

import importlib
import math
import time
from dataclasses import replace
from typing import Any, Callable, Mapping, Sequence

from ..errors import ModelError, SymplanError, UnknownPropositionError, VerificationError
from ..ltl.syntax import Formula, props
from ..result import MAX_GAP_MODES
from ..verify import specification
from .model import Team, team_of
from .result import TeamLasso, TeamPlan, period, robot_runs
from .verify import check_team

__all__ = ["plan_team", "TEAM_ENGINES", "choose_engine", "AUTO_EXPLICIT_POSITIONS"]

#: Engine name → module providing ``solve_team``.
TEAM_ENGINES = {"symbolic": "symplan.symbolic.team", "explicit": "symplan.explicit.team"}


#: ``auto``: at most this many combined robot positions (∏ |Q_i|) and no road grid → explicit.
AUTO_EXPLICIT_POSITIONS = 4096
#: options only one team engine takes (the rest go to both single-robot engines' ``solve``)
_ONLY = {"symbolic": frozenset({"order", "steps", "count_team_states", "backend", "reordering", "method",
                                "max_memory"}),
         "explicit": frozenset({"max_team_states", "max_team_edges", "initial_limit", "chunk_bytes",
                                "dense_entries", "max_pairs", "procedure"})}


def choose_engine(engine: str, team: Team, options: Mapping[str, Any] | None = None) -> str:
    """Return the engine ``engine`` names for ``team``: itself, or for ``auto`` the module docstring's rule."""
    if engine == "auto":
        named = set(options or ())
        for name, only in _ONLY.items():
            if named & only:
                return name
        from ..systems.ts import WeightedTS

        systems = [robot.system for robot in team.robots]
        if not all(isinstance(s, WeightedTS) for s in systems):
            return "symbolic"  # a road grid (GridView) is never enumerated by the symbolic engine
        return "explicit" if math.prod(s.num_states for s in systems) <= AUTO_EXPLICIT_POSITIONS else "symbolic"
    if engine not in TEAM_ENGINES:
        raise ModelError(f"unknown engine {engine!r}; choose one of auto, {', '.join(TEAM_ENGINES)}")
    return engine


def _solver(engine: str) -> Callable[..., TeamLasso]:
    module_name = TEAM_ENGINES[engine]
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as err:
        if err.name != module_name:
            raise
        raise SymplanError(f"the {engine} team engine is not available in this version of symplan") from None
    return module.solve_team


def _check_propositions(team: Team, used: frozenset[str]) -> None:
    unknown = sorted(used - team.propositions)
    if unknown:
        message = "; ".join(team.unknown_proposition_message(name) for name in unknown)
        raise UnknownPropositionError(unknown, team.propositions, message)


def _check_arguments(formula: Any, pi: Any, cost: Any, max_states: Any, verify: Any) -> None:
    if not isinstance(formula, (str, Formula)):
        raise ModelError(f"formula must be LTL text or a Formula, not {type(formula).__name__}")
    if not isinstance(pi, (str, Formula)):
        raise ModelError(f"pi must be a propositional formula (text or a Formula), not {type(pi).__name__}")
    if cost not in MAX_GAP_MODES:
        # the team checker recomputes gaps, not averages: ``average`` is a single-robot mode for now
        raise ModelError(f"unknown cost mode {cost!r} for a team; choose one of {', '.join(MAX_GAP_MODES)}")
    if not isinstance(max_states, int) or isinstance(max_states, bool) or max_states < 1:
        raise ModelError(f"max_states must be a positive integer, not {max_states!r}")
    if not isinstance(verify, bool):
        raise ModelError(f"verify must be True or False, not {verify!r}")


def plan_team(
    robots: Mapping[str, Any] | Sequence[Any] | Team,
    formula: Formula | str,
    pi: Formula | str,
    *,
    engine: str = "auto",
    cost: str = "suffix",
    max_states: int = 5000,
    verify: bool = True,
    **engine_options: Any,
) -> TeamPlan:
    """Return a team run satisfying ``formula ∧ G F pi`` that minimizes the cost ``cost``, per robot.

    Parameters
    ----------
    robots : ``{name: system}``, a list of ``(name, system)`` pairs, or a list of systems (named
        ``r1``, ``r2``, …); see ``symplan.team.team_of``. Names are identifiers.
    formula : the mission (LTL text or a ``Formula``) over the team propositions: ``r.p``
        (robot ``r`` is at a ``p``-state) and ``p`` (some robot is).
    pi : the optimizing proposition, a propositional formula over the team propositions.
    engine : ``"auto"`` (the rule of the module docstring), ``"symbolic"`` or ``"explicit"``; the plan's
        ``engine`` names the one that ran.
    cost : ``"suffix"`` minimizes C, ``"run"`` C′, ``"lex"`` C′ among the runs minimizing C, all
        on the team run (times between successive team states where π holds).
    max_states : the largest Büchi automaton the translation may build (``ResourceLimit``).
    verify : re-check the plan with ``symplan.team.verify`` (``TeamPlan.verified``).
    engine_options : passed to the engine's ``solve_team``: ``max_team_states`` for the explicit one,
        ``order``, ``max_memory``, ``backend`` for the symbolic one (an option it does not take is a ``ModelError``).

    Raises ``ModelError`` for a bad argument or team (``UnknownPropositionError`` when the
    formula or pi names an unknown robot or proposition), ``Infeasible`` when no team run
    satisfies the specification, ``ResourceLimit`` when a limit is hit, ``VerificationError``
    when the engine's answer does not check out.
    """
    _check_arguments(formula, pi, cost, max_states, verify)
    team = team_of(robots)
    used = choose_engine(engine, team, engine_options)
    solve_team = _solver(used)
    seconds: dict[str, float] = {}

    start = time.perf_counter()
    from ..ltl.parse import as_formulas  # lazily: ``import symplan`` stays cheap (lark)
    from ..ltl.translate import translate

    mission, pi = as_formulas(formula, pi)
    assert mission is not None  # checked above: formula is text or a Formula
    _check_propositions(team, props(mission) | props(pi))
    automaton = translate(specification(mission, pi), max_states=max_states)
    seconds["translate"] = time.perf_counter() - start

    start = time.perf_counter()
    lasso = solve_team(team, automaton, pi, cost=cost, **engine_options)
    try:
        runs = robot_runs(team, lasso.prefix, lasso.suffix)
        lasts = period(team, lasso.suffix) * team.unit
    except (ValueError, ModelError) as err:  # the engine's team run does not read as robots' runs
        raise VerificationError(f"the {used} team engine returned a run that is not a team run: {err}") from None
    seconds["plan"] = time.perf_counter() - start

    result = TeamPlan(
        robots=runs,
        cost=lasso.cost,
        cost_run=lasso.cost_run,
        period=lasts,
        cost_mode=cost,
        engine=used,
        backend=lasso.stats.get("backend"),
        buchi_states=automaton.num_states,
        team_states=lasso.team_states,
        seconds=seconds,
        team_prefix=lasso.prefix,
        team_suffix=lasso.suffix,
        stats=lasso.stats,
    )
    if not verify:
        return result
    start = time.perf_counter()
    reasons = check_team(team, mission, pi, result)
    seconds["verify"] = time.perf_counter() - start
    if reasons:
        raise VerificationError(
            f"the {used} team engine returned a plan that does not verify: {'; '.join(reasons)}")
    return replace(result, seconds=dict(seconds), verified=True)
