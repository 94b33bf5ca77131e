"""The symbolic team engine: the team encoded per robot (``TeamEncoding``), then the single-robot engine.

The team system of ``symplan.team.model`` is a weighted transition system like any other, so C,
C′ and lex on the team run are C, C′ and lex of a run of it. ``TeamEncoding`` encodes it as
per-robot bits and a conjunction of per-robot relations — the team TS is never enumerated — and
``symplan.symbolic.solve`` runs on that encoding unchanged: product with the automaton,
reachability, fair states, threshold search and witness. This module reads the witness back as
team states.

``team_states`` is the number of reachable team states: the engine's own count when it searched
the fair states among them (``TeamEncoding.prune_unreachable``), else one more forward fixpoint
over the team relation alone (no automaton); ``count_team_states=False`` skips the latter (then
``team_states`` is 0) for callers that only want the plan.
"""

from __future__ import annotations

import time
from typing import Any

from ..automata.buchi import Buchi
from ..errors import ModelError
from ..ltl.syntax import Formula
from ..result import MAX_GAP_MODES
from ..team.model import Team
from ..team.result import TeamLasso
from .fixpoints import reachable
from .layout import Layout
from .manager import Manager, resource_guard
from .solve import solve
from .team_encoding import ORDERS, TeamEncoding

__all__ = ["solve_team", "team_reachable_states", "ORDERS", "SOLVE_OPTIONS"]

#: The options passed on to ``symplan.symbolic.solve``.
SOLVE_OPTIONS = frozenset({"backend", "reordering", "method", "max_memory"})


def solve_team(team: Team, automaton: Buchi, pi: Formula, cost: str = "suffix", *, order: str = "blocks",
               steps: str = "unit", count_team_states: bool = True, **options: Any) -> TeamLasso:
    """Return an optimal team run accepted by ``automaton`` for the cost mode ``cost``.

    ``order`` is the team's variable order (``"blocks"``: robot after robot, or
    ``"interleaved"``; see ``symplan.symbolic.team_encoding``); ``steps`` its relation: ``"unit"``
    (one time unit per step, silent codes between arrivals) or ``"event"`` (one relation per team
    weight) — the same plans either way. ``options`` go to
    ``symplan.symbolic.solve`` (``backend``, ``reordering``, ``method``, ``max_memory``): they
    change the time, never the answer. Raises ``Infeasible`` when no team run satisfies the
    specification, ``ResourceLimit`` when the BDD manager runs out of its memory limit.
    ``stats`` holds the single-robot engine's statistics plus ``order``, ``product_states``
    (declared), ``reachable_product_states`` and ``seconds["team_states"]``.
    """
    if cost not in MAX_GAP_MODES:
        raise ValueError(f"cost must be one of {', '.join(MAX_GAP_MODES)}, not {cost!r}")
    unknown = sorted(set(options) - SOLVE_OPTIONS)
    if unknown:  # before any work; e.g. max_team_states belongs to the explicit engine
        raise ModelError(f"unknown option(s) of the symbolic team engine: {', '.join(unknown)} "
                         f"(it takes order, steps, count_team_states, {', '.join(sorted(SOLVE_OPTIONS))})")
    encoding = TeamEncoding(team, order=order, steps=steps)
    lasso = solve(encoding, automaton, pi, cost, **options)
    stats = dict(lasso.stats)
    stats["order"], stats["steps"] = order, steps
    stats["product_states"] = lasso.product_states
    stats["reachable_product_states"] = lasso.reachable_states
    team_states = 0
    if count_team_states and stats.get("reachable_system_states") is not None:
        team_states = stats["reachable_system_states"]  # the engine counted them on its way
    elif count_team_states:
        start = time.perf_counter()
        team_states = team_reachable_states(encoding, backend=options.get("backend"),
                                            max_memory=options.get("max_memory"))
        stats["seconds"] = {**stats.get("seconds", {}), "team_states": time.perf_counter() - start}
    # Read the run back as team states: a silent code (every robot travelling) is a moment between
    # two of them, and the automaton did not move there, so dropping it drops nothing of the word.
    states = [encoding.team_state(v) for v in (*lasso.prefix, *lasso.suffix)]
    keep = [i for i, x in enumerate(states) if any(r == 0 for _, r in x)]
    cut = len(lasso.prefix)
    return TeamLasso(
        prefix=tuple(states[i] for i in keep if i < cut),
        suffix=tuple(states[i] for i in keep if i >= cut),
        cost=lasso.cost,
        cost_run=lasso.cost_run,
        team_states=team_states,
        buchi_path=tuple(lasso.buchi_path[i] for i in keep),
        stats=stats,
    )


class _TeamGraph:
    """The team relation alone (no automaton), with the ``post`` the forward fixpoint asks for."""

    def __init__(self, mgr: Manager, encoding: TeamEncoding):
        self.mgr = mgr
        lay = self.layout = Layout(mgr.bdd, encoding.fields, 0, bit_order=encoding.bit_order)
        valid = encoding.valid(lay)
        frame = valid & mgr.let(lay.cur_to_nxt, valid)
        step = mgr.false
        for r in encoding.relation(lay).values():
            step |= r
        self.step = step & frame
        self.initial = encoding.initial(lay) & valid

    def post(self, x: Any) -> Any:
        lay = self.layout
        return self.mgr.let(lay.nxt_to_cur, self.mgr.and_exists(x, self.step, lay.cur_vars))


def team_reachable_states(encoding: TeamEncoding, *, backend: str | None = None,
                          max_memory: int | None = None) -> int:
    """Return the number of team states reachable from the initial one (a forward fixpoint on BDDs)."""
    with resource_guard("symbolic team engine", max_memory):
        mgr = Manager(backend, False, max_memory, size_hint=encoding.num_states)
        g = _TeamGraph(mgr, encoding)
        reach = reachable(g, g.initial)
        return mgr.count(reach & ~encoding.silent(g.layout), g.layout.state_bits)
