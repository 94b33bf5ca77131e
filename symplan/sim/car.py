"""Execute a plan on the road network: the car, its event log and the time between uploads.

The car drives the plan's states as motion primitives (``symplan.sim.primitives``) at a
constant speed — by default ``symplan.cases.CAR_SPEED``, the 4.225 cm/s that reproduces
Table 1's travel times — along the lanes' polylines. It starts at the plan's first state at
time 0 and drives the prefix once, then the suffix ``cycles`` times (the same number of moves
when failures and re-plans change the route). Every arrival is an ``Event``: time (exact
seconds), state, the primitive that brought the car there, the propositions true there.

**Time between uploads.** An upload is an arrival at a state where π holds (a failed lot exit
that left the car parked is no new arrival). The *steady state* is the run after the plan's
prefix: the measured ``max_gap`` is the largest time between successive uploads whose first
upload is at move ``len(prefix)`` or later — the same gaps as the cost C (eq. 2), now in
seconds. Without failures it equals ``planned_gap``: the plan's cost ÷ speed, plus the fixed
overheads of the primitives in the longest gap, computed from the plan alone.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Mapping

from ..errors import ModelError
from ..ltl.syntax import Formula, evaluate
from ..result import Plan
from ..systems.roads import RoadNetwork
from .failures import FailureSource, failure_outcome
from .monitor import Monitor
from .primitives import Primitive, PrimitiveTable, Timing
from .recovery import Blind, Recovery

__all__ = ["DEFAULT_CYCLES", "Event", "Run", "Car", "default_speed"]

#: Suffix cycles a run drives unless told otherwise.
DEFAULT_CYCLES = 20

# A run gives up after this many attempts per planned move (only delay failures repeat).
_ATTEMPTS_PER_MOVE = 50


def default_speed() -> Fraction:
    """Return the car's speed in m/s: ``symplan.cases.CAR_SPEED`` (Table 1's lengths over its times)."""
    from ..cases import CAR_SPEED

    return CAR_SPEED


@dataclass(frozen=True)
class Event:
    """One entry of the log: the car is at ``state`` at time ``t`` (seconds) after move ``step``.

    ``primitive`` is the kind that brought it there (``None`` at the start). ``failed``: the
    primitive failed — the car is not at ``intended``, where it meant to go (for a ``delay`` it
    did not move at all and will try again). ``replanned``: the car re-planned here.
    ``violation``: here the monitor found the mission's violation inevitable.
    """

    t: Fraction
    state: str
    primitive: str | None
    props: frozenset[str]
    upload: bool
    step: int
    failed: bool = False
    delay: bool = False
    intended: str | None = None
    replanned: bool = False
    violation: bool = False

    def to_json(self) -> dict[str, Any]:
        """Return the event as ``symplan simulate --json`` writes it (``t`` rounded to the millisecond)."""
        doc: dict[str, Any] = {"t": round(float(self.t), 3), "step": self.step, "state": self.state,
                               "primitive": self.primitive, "props": sorted(self.props), "upload": self.upload}
        if self.failed:
            doc["failed"] = True
            doc["intended"] = self.intended
            if self.delay:
                doc["delay"] = True
        if self.replanned:
            doc["replanned"] = True
        if self.violation:
            doc["violation"] = True
        return doc


@dataclass(frozen=True)
class Run:
    """An executed run: the log, its steady-state gaps, and the monitor's verdict.

    ``steady_from`` is the move where the steady state starts (the plan's prefix length).
    ``violation_step`` is the move at which the monitor found a violation inevitable (None if
    never); ``stuck`` says why the car could not go on (None if it could). The run is
    ``kept`` when neither happened within the horizon. ``promised_gap`` (seconds, None without
    re-plans) is the worst gap the re-plans promised, each counted from the last upload before
    its failure (the elapsed time included) at the car's speed without overheads: the gaps the
    car lives after a failure are those, unless another failure comes first. ``planned_gap``
    stays the original plan's steady bound.
    """

    events: tuple[Event, ...]
    planned_gap: Fraction | None
    steady_from: int
    violation_step: int | None
    stuck: str | None
    replans: int
    failures: int
    recovery: str
    promised_gap: Fraction | None = None

    @property
    def kept(self) -> bool:
        """Tell whether the mission is still satisfiable at the end of the horizon (no violation, not stuck)."""
        return self.violation_step is None and self.stuck is None

    @property
    def upload_times(self) -> tuple[Fraction, ...]:
        """Times of every upload (arrival at a π-state), prefix included."""
        return tuple(e.t for e in self.events if e.upload)

    @property
    def gaps(self) -> tuple[tuple[Fraction, Fraction], ...]:
        """``(start, end)`` times of the steady-state gaps between successive uploads."""
        times = [e.t for e in self.events if e.upload and e.step >= self.steady_from]
        return tuple(zip(times, times[1:]))

    @property
    def max_gap(self) -> Fraction | None:
        """The measured maximum time between uploads on the steady state (None: fewer than two uploads)."""
        gaps = [b - a for a, b in self.gaps]
        return max(gaps) if gaps else None

    @property
    def duration(self) -> Fraction:
        """The time the run took, seconds."""
        return self.events[-1].t

    def to_json(self) -> dict[str, Any]:
        """Return the run as ``symplan simulate --json`` writes it (gaps exact, in seconds)."""
        return {
            "planned_gap_seconds": self.planned_gap,
            "max_gap_seconds": self.max_gap,
            "planned_gap_minutes": None if self.planned_gap is None else round(float(self.planned_gap) / 60, 3),
            "max_gap_minutes": None if self.max_gap is None else round(float(self.max_gap) / 60, 3),
            "duration_seconds": round(float(self.duration), 3),
            "uploads": len(self.upload_times),
            "steady_from_step": self.steady_from,
            "kept": self.kept,
            "violation_step": self.violation_step,
            "stuck": self.stuck,
            "failures": self.failures,
            "replans": self.replans,
            "promised_gap_seconds": self.promised_gap,
            "recovery": self.recovery,
            "events": [e.to_json() for e in self.events],
        }


class Car:
    """The simulated car on road network ``net``: speed (m/s) and fixed primitive overheads (s)."""

    def __init__(self, net: RoadNetwork, *, speed: Fraction | str | None = None,
                 overheads: Mapping[str, Fraction] | None = None) -> None:
        self.net = net
        self.table = PrimitiveTable(net)
        self.timing = Timing(default_speed() if speed is None else speed, net.metres_per_unit, overheads or {})

    def duration(self, prim: Primitive) -> Fraction:
        """Return the seconds primitive ``prim`` takes."""
        return self.timing.duration(prim)

    def planned_gap(self, plan: Plan, pi: Formula) -> Fraction | None:
        """Return the plan's longest steady gap between uploads in seconds, from the plan alone."""
        states = plan.prefix + plan.suffix + plan.suffix + plan.suffix[:1]
        prims = self.table.path(states)
        labels = {st.name: st.props for st in self.net.states}
        start = len(plan.prefix)
        t = Fraction(0)
        last: tuple[int, Fraction] | None = None
        gaps = []
        for i, state in enumerate(states):
            if i:
                t += self.duration(prims[i - 1])
            if evaluate(pi, labels[state]):
                if last is not None and last[0] >= start:
                    gaps.append(t - last[1])
                last = (i, t)
        return max(gaps) if gaps else None

    def drive(self, plan: Plan, pi: Formula, *, monitor: Monitor | None = None,
              failures: FailureSource | None = None, rng: random.Random | None = None,
              recovery: Recovery | None = None, cycles: int = DEFAULT_CYCLES) -> Run:
        """Drive ``plan`` for its prefix and ``cycles`` suffix cycles' worth of moves; return the run.

        ``failures`` decides which attempted primitives fail (drawing from ``rng``); ``recovery``
        (default blind) picks every next primitive; ``monitor`` tracks the executed word and the
        run stops at the first inevitable violation. Raises ``ModelError`` when the plan is not
        a path of the road network.
        """
        if cycles < 1:
            raise ModelError(f"cycles must be at least 1, not {cycles}")
        if not plan.suffix:
            raise ModelError("the plan has an empty suffix")
        if failures is not None and rng is None:
            raise ModelError("failures need a random.Random (rng) to draw from")
        self.table.path(plan.prefix + plan.suffix + plan.suffix[:1])  # a path of the network, or ModelError
        recovery = recovery if recovery is not None else Blind()
        if recovery.name == "replan" and monitor is None:
            raise ModelError("re-planning needs the monitor (it re-plans from the tracked automaton states)")
        nav = recovery.begin(plan, self.table)
        labels = {st.name: st.props for st in self.net.states}

        def upload(state: str) -> bool:
            return evaluate(pi, labels[state])

        state = plan.run[0]
        tracking = monitor.start() if monitor is not None else None
        if tracking is not None and tracking.state != state:
            raise ModelError(f"the plan starts at {state!r} but the system's initial state is {tracking.state!r}")
        t = Fraction(0)
        events = [Event(t, state, None, labels[state], upload(state), 0,
                        violation=tracking is not None and not tracking.alive)]
        last_upload: Fraction | None = t if upload(state) else None
        moves_total = len(plan.prefix) + cycles * len(plan.suffix)
        moves = attempts = failed_count = 0
        violation = 0 if tracking is not None and not tracking.alive else None
        stuck = None
        while moves < moves_total and violation is None:
            if attempts >= _ATTEMPTS_PER_MOVE * moves_total:
                stuck = f"gave up after {attempts} attempts (failures keep the car where it is)"
                break
            intended = nav.next(state)
            if isinstance(intended, str):
                stuck = intended
                break
            failed = failures is not None and failures.fails(intended, attempts, rng)
            attempts += 1
            actual = failure_outcome(self.table, intended) if failed else intended
            failed_count += failed
            if actual is None:  # a delay: the car stays, spends the manoeuvre's time, tries again
                t += self.duration(intended)
                events.append(Event(t, state, intended.kind, labels[state], False, moves,
                                    failed=True, delay=True, intended=intended.dst))
                nav.delayed(intended)
                continue
            t += self.duration(actual)
            state = actual.dst
            moves += 1
            uploaded = upload(state)
            if uploaded:
                last_upload = t
            # The time since the last upload, as the distance the plans count it in (a re-plan
            # continues that gap; delays and overheads are in it as the car lived them).
            elapsed = None if last_upload is None else self.timing.distance(t - last_upload)
            replanned = False
            if tracking is not None:
                tracking = monitor.advance(tracking, state)
                replanned = nav.moved(intended, actual, tracking, elapsed)
                if not tracking.alive:
                    violation = moves
            else:
                replanned = nav.moved(intended, actual, None, elapsed)
            events.append(Event(t, state, actual.kind, labels[state], uploaded, moves,
                                failed=failed, intended=intended.dst if failed else None,
                                replanned=replanned, violation=violation is not None))
        promise = nav.promise
        promised = None if promise is None else promise * self.timing.metres_per_unit / self.timing.speed
        return Run(tuple(events), self.planned_gap(plan, pi), len(plan.prefix), violation, stuck,
                   nav.replans, failed_count, recovery.name, promised)
