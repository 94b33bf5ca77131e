"""Motion primitives: each edge of a road network's system as the manoeuvre the car performs.

The paper's car executes motion primitives (section 5.1): drive along a road, turn at an
intersection, park in a lot, leave it. Here every edge of the compiled system is exactly one
primitive, named from the road geometry (``RoadNetwork.legs``):

==============  ==============================================================================
``straight``    from an intersection state, through the arm opposite the arrival arm, then along
``turn_left``   the road to its next state (a branching point or the next intersection); the
``turn_right``  turn is decided by the arrival heading and the departure arm
``follow_road`` from a lot's branching point along the lane to the next state (passing the lot)
``enter_lot``   from a branching point into the lot, and park
``leave_lot``   out of the lot onto the same lane, then along it to the next state
==============  ==============================================================================

A primitive lasts ``distance × metres-per-unit ÷ speed`` plus a fixed overhead for its kind
(seconds, exact; zero unless given — the paper reports none), so times are exact ``Fraction``s.
From one state each kind leads to at most one successor, which is what lets the car follow a
plan as a list of commands (``symplan.sim.recovery``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from functools import cached_property
from typing import Mapping

from ..errors import ModelError
from ..numbers import to_fraction
from ..systems.roads import Leg, RoadNetwork, StateInfo
from .kinds import KINDS

__all__ = ["KINDS", "Primitive", "Timing", "PrimitiveTable", "path_points"]

_TURN_KIND = {"straight": "straight", "left": "turn_left", "right": "turn_right"}


@dataclass(frozen=True)
class Primitive:
    """One motion primitive: the edge ``src -> dst`` of the system driven as ``kind`` along ``leg``."""

    kind: str
    src: str
    dst: str
    leg: Leg

    @property
    def distance(self) -> Fraction:
        """The edge's weight: the distance driven, in the network's unit."""
        return self.leg.length


def _kind(leg: Leg) -> str:
    if leg.turn is not None:
        return _TURN_KIND[leg.turn]
    if leg.enters is not None:
        return "enter_lot"
    if leg.leaves is not None:
        return "leave_lot"
    return "follow_road"


@dataclass(frozen=True)
class Timing:
    """How long primitives take: constant ``speed`` (m/s) plus a fixed ``overheads[kind]`` (s).

    ``metres_per_unit`` converts the network's lengths to metres. Every number is exact.
    """

    speed: Fraction
    metres_per_unit: Fraction
    overheads: Mapping[str, Fraction] = field(default_factory=dict)

    def __post_init__(self) -> None:
        try:
            speed = to_fraction(self.speed)
        except ValueError:
            raise ModelError(f"speed {self.speed!r} is not a number") from None
        if speed <= 0:
            raise ModelError(f"speed {self.speed} m/s is not positive")
        object.__setattr__(self, "speed", speed)
        clean: dict[str, Fraction] = {}
        for kind, value in dict(self.overheads).items():
            if kind not in KINDS:
                raise ModelError(f"overhead for {kind!r}: not a primitive (primitives: {', '.join(KINDS)})")
            try:
                seconds = to_fraction(value)
            except ValueError:
                raise ModelError(f"overhead for {kind}: {value!r} is not a number") from None
            if seconds < 0:
                raise ModelError(f"overhead for {kind}: {value} s is negative")
            clean[kind] = seconds
        object.__setattr__(self, "overheads", clean)

    def overhead(self, kind: str) -> Fraction:
        """Return the fixed extra seconds of a primitive of ``kind`` (0 unless given)."""
        return self.overheads.get(kind, Fraction(0))

    def duration(self, prim: Primitive) -> Fraction:
        """Return the seconds ``prim`` takes: distance ÷ speed + its kind's overhead."""
        return prim.distance * self.metres_per_unit / self.speed + self.overhead(prim.kind)

    def distance(self, seconds: Fraction) -> Fraction:
        """Return ``seconds`` of driving as a distance in the network's unit (the plans' cost unit)."""
        return seconds * self.speed / self.metres_per_unit


class PrimitiveTable:
    """The primitives of a road network, looked up by edge or by (state, kind)."""

    def __init__(self, net: RoadNetwork) -> None:
        self.net = net
        by_edge: dict[tuple[str, str], Primitive] = {}
        moves: dict[str, dict[str, Primitive]] = {}
        for leg in net.legs:
            prim = Primitive(_kind(leg), leg.src, leg.dst, leg)
            by_edge[leg.src, leg.dst] = prim
            # One successor per kind: the compiler gives one leg per arm and one per lot exit.
            moves.setdefault(leg.src, {})[prim.kind] = prim
        self._by_edge = by_edge
        self._moves = moves

    @cached_property
    def states(self) -> dict[str, StateInfo]:
        """``name -> StateInfo`` of every state of the compiled system."""
        return {st.name: st for st in self.net.states}

    def between(self, src: str, dst: str) -> Primitive:
        """Return the primitive driving ``src -> dst``; ``ModelError`` if that is no edge of the network."""
        prim = self._by_edge.get((src, dst))
        if prim is None:
            if src not in self.states or dst not in self.states:
                missing = src if src not in self.states else dst
                raise ModelError(f"state {missing!r} is not a state of the road network")
            raise ModelError(f"{src!r} -> {dst!r} is not a road-network move (from {src!r} the car can reach "
                             f"{', '.join(sorted(p.dst for p in self._moves.get(src, {}).values()))})")
        return prim

    def moves(self, state: str) -> Mapping[str, Primitive]:
        """Return ``kind -> primitive`` for every move out of ``state``."""
        return self._moves.get(state, {})

    def path(self, states: tuple[str, ...] | list[str]) -> list[Primitive]:
        """Return the primitives driving ``states`` in order; ``ModelError`` at the first non-move."""
        out = []
        for k, (a, b) in enumerate(zip(states, states[1:])):
            try:
                out.append(self.between(a, b))
            except ModelError as err:
                raise ModelError(f"step {k + 1} of the run: {err}") from None
        return out


def path_points(net: RoadNetwork, prim: Primitive, *, per_road: int = 32) -> list[tuple[float, float]]:
    """Return the drawn path of ``prim``: from its state's position along the lane's polyline to the next.

    A lot entry is the short stretch from the branching point into the lot; an exit goes from
    the lot back onto the lane and along it. ``per_road`` points sample a whole road's length.
    """
    import math

    states = {st.name: st for st in net.states}
    a, b = states[prim.src].pos, states[prim.dst].pos
    leg = prim.leg
    if leg.enters is not None:
        return [a, b]
    road = net.road(leg.road)
    forward = leg.s1 > leg.s0
    span = abs(leg.s1 - leg.s0)
    n = max(2, math.ceil(per_road * span / road.length) + 1)
    lane = [net.point_along(road, leg.s0 + (leg.s1 - leg.s0) * Fraction(k, n - 1), forward) for k in range(n)]
    return [a, *lane, b]
