"""What the car does next, and after a failure: follow the plan blindly, or re-plan.

A recovery policy starts one ``Navigator`` per run; the car asks it for the next primitive
at every state and tells it what actually happened.

``none`` — **blind**, as the paper's car: the plan is turned into the list of commands the car
was sent (turn left, go straight, enter the lot, …; the suffix's commands repeat forever) and
the car executes them in order, each *from wherever it is*, without knowing it went astray: a
failed left turn that went straight on is followed by the next command, applied at the
intersection the car actually reaches. When the command cannot be carried out where the car is
(a "leave the lot" on a road, a turn into an arm without a road) the car is **stuck** and the
run ends there — a finite run satisfies no infinite mission, so it counts as a violation. A
delay failure (a lot exit that did not happen) is retried: the same command again.

``replan`` — the car knows where it is (the paper's car senses intersections, roads and lots)
and, after every failure that put it in an unplanned state, re-plans from the current product
state: the system state it is in and the automaton states the monitor tracks, with the same
engine and cost mode (``symplan.plan`` on a copy of the system and of the automaton whose
initial states are those; the new plan is verified like any other). It then follows the new
plan's states. When the monitor finds the mission already lost there is nothing to re-plan.
Plans are cached by product state, so repeated failures at the same place re-plan once.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Protocol

from ..automata.buchi import Buchi
from ..errors import Infeasible, ModelError
from ..ltl.syntax import Formula
from ..result import Plan
from ..systems.ts import WeightedTS
from .monitor import Tracking
from .primitives import Primitive, PrimitiveTable

__all__ = ["RECOVERIES", "Navigator", "Recovery", "Blind", "Replanner", "Replan", "recovery_policy"]

#: The recovery policies by name (``symplan simulate --recover``).
RECOVERIES = ("none", "replan")


class Navigator(Protocol):
    """One run's guide: the next primitive from a state, and what to do after each move."""

    replans: int

    def next(self, state: str) -> Primitive | str:
        """Return the primitive to attempt from ``state``, or why the car is stuck (a message)."""

    def moved(self, intended: Primitive, actual: Primitive, tracking: Tracking | None) -> bool:
        """Record the move made (``actual`` differs from ``intended`` after a failure); True if re-planned."""

    def delayed(self, intended: Primitive) -> None:
        """Record that ``intended`` failed without moving the car (it will be tried again)."""


class Recovery(Protocol):
    """A recovery policy: ``begin`` makes the navigator of one run of ``plan``."""

    name: str

    def begin(self, plan: Plan, table: PrimitiveTable) -> Navigator: ...


def _route(plan: Plan) -> tuple[tuple[str, ...], int]:
    """Return the plan's states (prefix then suffix) and where the repeated part starts."""
    return plan.prefix + plan.suffix, len(plan.prefix)


# ---- none: the command list, executed blindly -----------------------------------------------
class _BlindNavigator:
    def __init__(self, plan: Plan, table: PrimitiveTable) -> None:
        states, loop = _route(plan)
        prims = table.path(states + (states[loop],))  # the last suffix state steps to the first
        self.table = table
        self.commands = [p.kind for p in prims]
        self.loop = loop
        self.k = 0
        self.replans = 0

    def _command(self) -> str:
        k = self.k
        if k >= len(self.commands):
            k = self.loop + (k - self.loop) % (len(self.commands) - self.loop)
        return self.commands[k]

    def next(self, state: str) -> Primitive | str:
        kind = self._command()
        prim = self.table.moves(state).get(kind)
        if prim is None:
            can = ", ".join(sorted(self.table.moves(state))) or "nothing"
            return f"command {kind} cannot be carried out at {state!r} (there the car can: {can})"
        return prim

    def moved(self, intended: Primitive, actual: Primitive, tracking: Tracking | None) -> bool:
        self.k += 1
        return False

    def delayed(self, intended: Primitive) -> None:
        pass  # the same command again


@dataclass(frozen=True)
class Blind:
    """``--recover none``: execute the plan's commands in order, wherever the car is."""

    name: str = "none"

    def begin(self, plan: Plan, table: PrimitiveTable) -> Navigator:
        """Return the navigator of one blind run of ``plan``."""
        return _BlindNavigator(plan, table)


# ---- replan: re-plan from the current product state -----------------------------------------
class Replanner:
    """Plan from any product state (system state, automaton states) with one engine; cached."""

    def __init__(self, system: WeightedTS, automaton: Buchi, pi: Formula, *, engine: str = "symbolic",
                 cost: str = "suffix") -> None:
        self.system = system
        self.automaton = automaton
        self.pi = pi
        self.engine = engine
        self.cost = cost
        self._cache: dict[tuple[str, frozenset[int]], Plan | None] = {}
        self.calls = 0

    def plan_from(self, state: str, pending: frozenset[int]) -> Plan | None:
        """Return an optimal verified plan starting in ``state`` with automaton states ``pending``, or None."""
        from ..plan import plan  # the library's front door: every re-plan is verified

        key = (state, frozenset(pending))
        if key in self._cache:
            return self._cache[key]
        self.calls += 1
        try:
            system = replace(self.system, initial=self.system.index(state))
        except KeyError:
            raise ModelError(f"state {state!r} is not a state of the system") from None
        automaton = replace(self.automaton, initial=frozenset(pending))
        try:
            found: Plan | None = plan(system, pi=self.pi, automaton=automaton, engine=self.engine, cost=self.cost)
        except Infeasible:
            found = None
        self._cache[key] = found
        return found


class _ReplanNavigator:
    def __init__(self, plan: Plan, table: PrimitiveTable, replanner: Replanner) -> None:
        self.table = table
        self.replanner = replanner
        self._follow(plan)
        self.replans = 0
        self.lost: str | None = None

    def _follow(self, plan: Plan) -> None:
        self.states, self.loop = _route(plan)
        self.k = 0  # index in ``states`` of the state the car is in

    def _target(self) -> str:
        k = self.k + 1
        if k >= len(self.states):
            k = self.loop + (k - self.loop) % (len(self.states) - self.loop)
        return self.states[k]

    def next(self, state: str) -> Primitive | str:
        if self.lost is not None:
            return self.lost
        return self.table.between(state, self._target())

    def moved(self, intended: Primitive, actual: Primitive, tracking: Tracking) -> bool:
        if actual.dst == intended.dst:
            self.k += 1
            if self.k >= len(self.states):
                self.k = self.loop + (self.k - self.loop) % (len(self.states) - self.loop)
            return False
        if tracking is None or not tracking.alive:
            return False  # the mission is lost: nothing to re-plan (the monitor reports it)
        found = self.replanner.plan_from(tracking.state, tracking.pending)
        self.replans += 1
        if found is None:  # live states always have a plan; an engine saying otherwise is reported
            self.lost = f"no plan from {tracking.state!r} although the monitor finds the mission live"
            return True
        self._follow(found)
        return True

    def delayed(self, intended: Primitive) -> None:
        pass  # still where the plan says: try the same move again


@dataclass(frozen=True)
class Replan:
    """``--recover replan``: after a failure, re-plan from the current product state."""

    replanner: Replanner
    name: str = "replan"

    def begin(self, plan: Plan, table: PrimitiveTable) -> Navigator:
        """Return the navigator of one run of ``plan`` that re-plans after failures."""
        return _ReplanNavigator(plan, table, self.replanner)


def recovery_policy(name: str, *, system: WeightedTS | None = None, automaton: Buchi | None = None,
                    pi: Formula | None = None, engine: str = "symbolic", cost: str = "suffix") -> Recovery:
    """Return the policy called ``name`` (``none`` or ``replan``; ``replan`` needs the mission)."""
    if name == "none":
        return Blind()
    if name == "replan":
        if system is None or automaton is None or pi is None:
            raise ModelError("recovery 'replan' needs the system, the mission's automaton and pi")
        return Replan(Replanner(system, automaton, pi, engine=engine, cost=cost))
    raise ModelError(f"unknown recovery {name!r}; choose one of {', '.join(RECOVERIES)}")
