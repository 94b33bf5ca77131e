"""Road networks — intersections, two-way roads, parking lots — and their weighted transition system.

A road network is written by hand as TOML (``load_roads``) and compiled to a ``WeightedTS`` the
way the paper models its testbed (section 5.1, Fig. 6):

- **Intersections** are four-way. Each arm (``N``, ``E``, ``S``, ``W``) holds at most one road
  end. An intersection is one state per arm that has a road: ``i1.N`` is "at i1, having arrived
  heading north" (so through the south arm). From there the car goes straight or turns left or
  right, through any other arm with a road — never back out of the arm it came in by (no U-turn).
- **Roads** join two arms (of two intersections, or two arms of one intersection: a loop) and
  are two-way with right-hand traffic: a lane in each direction, both of the road's length.
- **Parking lots** sit on one side of a road, so on one lane: a branching-point state ``b.g1``
  on that lane where the car may turn in, and the lot state ``g1``. The car leaves the lot onto
  the same lane and drives on in the same direction. Entering and leaving each cost ``depth``.
- **Labels**: an intersection's states carry its name (``i1``), a lot carries its name (``g1``),
  each plus its optional ``props``. Branching points carry nothing: passing a lot is not visiting
  it, and a road without lots has no state between its intersections, so ``i4 & X i2`` (the
  paper's case F) says exactly "the car drives the road from i4 to i2".
- **Weights** are distances along the lane, in the network's ``unit``: from an intersection
  state to the next state on the lane it turns into, from a branching point to the next, and
  into and out of lots. Turning is part of the road's length.

The TOML file (``encodings/testbed/roads.toml`` is a full example)::

    [network]
    unit = "in"            # m, cm, mm, in, ft
    initial = "u1"         # the state the car starts in
    lot_depth = 10         # default depth of a lot

    [intersections]
    i1 = { pos = [0, 45] }                    # optional props = [...]

    [[roads]]
    name = "north"
    from = "i1.E"          # leaves i1 through its east arm ...
    to = "i2.W"            # ... and enters i2 through its west arm
    length = 48.3          # exact decimal
    points = [[20, 47]]    # optional interior polyline points

    [[lots]]
    name = "g3"
    road = "north"
    at = 7                 # from the road's `from` end (or fraction = 0.15)
    side = "left"          # right (default) of a car driving from -> to, or left: the lane back
    props = ["gather"]     # optional; depth = ... overrides lot_depth

Geometry for pictures and the simulator: intersection positions, optional polyline ``points``
per road, ``Road.polyline``, ``RoadNetwork.point_along`` (a point on a lane at a distance) and
``RoadNetwork.legs`` (each edge of the compiled system as a stretch of one lane).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from decimal import Decimal
from fractions import Fraction
from functools import cached_property
from pathlib import Path
from typing import Any, Iterator


from ...errors import FormatError, ModelError
from ...textfile import parse_toml, read_text
from ...numbers import decimal_text, to_fraction
from ..builder import SystemBuilder
from ..ts import WeightedTS

__all__ = [
    "ARMS",
    "UNITS",
    "Intersection",
    "Road",
    "Lot",
    "Leg",
    "StateInfo",
    "RoadNetwork",
    "read_roads",
    "load_roads",
    "compile_network",
]

#: Arms of an intersection, and the unit vector pointing out of the intersection through each.
ARMS = ("N", "E", "S", "W")
_ARM_VECTOR = {"N": (0.0, 1.0), "E": (1.0, 0.0), "S": (0.0, -1.0), "W": (-1.0, 0.0)}
_OPPOSITE = {"N": "S", "S": "N", "E": "W", "W": "E"}

#: Length units a network may be measured in, as metres per unit (exact).
UNITS = {
    "m": Fraction(1),
    "cm": Fraction(1, 100),
    "mm": Fraction(1, 1000),
    "in": Fraction(254, 10000),  # the international inch, 2.54 cm exactly
    "ft": Fraction(3048, 10000),
}

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


# ---------------------------------------------------------------------------------------------
# The value types
@dataclass(frozen=True)
class Intersection:
    """A four-way intersection at ``pos``; its states carry ``name`` and ``props``."""

    name: str
    pos: tuple[float, float]
    props: tuple[str, ...] = ()


@dataclass(frozen=True)
class Road:
    """A two-way road from arm ``start_arm`` of ``start`` to arm ``end_arm`` of ``end``.

    ``length`` is the driving distance of either lane (exact); ``points`` are the polyline's
    interior points (the intersections' positions are its ends), for pictures and the simulator.
    Distances along the road are measured from ``start``.
    """

    name: str
    start: str
    start_arm: str
    end: str
    end_arm: str
    length: Fraction
    points: tuple[tuple[float, float], ...] = ()


@dataclass(frozen=True)
class Lot:
    """A parking lot beside ``road``, ``at`` units from the road's start.

    ``forward`` is True when the lot is on the right of a car driving from the road's start to
    its end (so on that lane), False when it is on the other side (on the lane back).
    ``depth`` is the distance from the branching point into the lot, and from the lot back
    out onto the lane.
    """

    name: str
    road: str
    at: Fraction
    forward: bool
    depth: Fraction
    props: tuple[str, ...] = ()

    @property
    def branch(self) -> str:
        """The name of the lot's branching-point state."""
        return f"b.{self.name}"


@dataclass(frozen=True)
class Leg:
    """One edge of the compiled system as a stretch of one lane (for the simulator).

    The car drives ``road`` from distance ``s0`` to ``s1`` (measured from the road's start;
    ``s0 > s1`` on the lane back), after leaving lot ``leaves`` (if any) and before entering
    lot ``enters`` (if any); ``turn`` is ``"straight"``, ``"left"`` or ``"right"`` when the edge
    starts at an intersection, else ``None``. ``length`` is the edge's weight.
    """

    src: str
    dst: str
    road: str
    s0: Fraction
    s1: Fraction
    length: Fraction
    turn: str | None = None
    leaves: str | None = None
    enters: str | None = None


@dataclass(frozen=True)
class StateInfo:
    """What a compiled state is: ``kind`` is ``"approach"``, ``"branch"`` or ``"lot"``.

    ``place`` is the intersection (for ``approach``) or the lot (otherwise); ``heading`` is the
    arrival heading of an approach state; ``road`` and ``at`` locate branch points and lots.
    """

    name: str
    kind: str
    place: str
    props: frozenset[str]
    pos: tuple[float, float]
    heading: str | None = None
    road: str | None = None
    at: Fraction | None = None


@dataclass(frozen=True)
class RoadNetwork:
    """A validated road network (see the module docstring); build it with ``read_roads``.

    ``unit`` names the length unit (a key of ``UNITS``); ``initial`` is the state the car
    starts in; ``lane_offset`` is the drawing distance from a road's median to a lane's centre.
    """

    intersections: tuple[Intersection, ...]
    roads: tuple[Road, ...]
    lots: tuple[Lot, ...]
    initial: str
    unit: str = "m"
    name: str = ""
    lane_offset: float = 0.0

    def __post_init__(self) -> None:
        _validate(self)

    # -- lookups ------------------------------------------------------------------------------
    @property
    def metres_per_unit(self) -> Fraction:
        """How many metres one length unit of this network is (exact)."""
        return UNITS[self.unit]

    def intersection(self, name: str) -> Intersection:
        """Return the intersection called ``name`` (``KeyError`` if none)."""
        return {i.name: i for i in self.intersections}[name]

    def road(self, name: str) -> Road:
        """Return the road called ``name`` (``KeyError`` if none)."""
        return {r.name: r for r in self.roads}[name]

    def lot(self, name: str) -> Lot:
        """Return the lot called ``name`` (``KeyError`` if none)."""
        return {g.name: g for g in self.lots}[name]

    @cached_property
    def arm_roads(self) -> dict[tuple[str, str], tuple[Road, bool]]:
        """``(intersection, arm) -> (road, True if the road starts there)`` for every used arm."""
        out: dict[tuple[str, str], tuple[Road, bool]] = {}
        for road in self.roads:
            out[road.start, road.start_arm] = (road, True)
            out[road.end, road.end_arm] = (road, False)
        return out

    # -- geometry -----------------------------------------------------------------------------
    def polyline(self, road: Road | str) -> tuple[tuple[float, float], ...]:
        """Return the road's median from its start intersection to its end intersection.

        Without ``points`` a road is drawn straight; a loop without ``points`` is drawn as a
        small square leaving and entering through its two arms.
        """
        r = self.road(road) if isinstance(road, str) else road
        a = self.intersection(r.start).pos
        b = self.intersection(r.end).pos
        if r.points:
            return (a, *r.points, b)
        if r.start == r.end:
            k = float(r.length) / 4
            da, db = _ARM_VECTOR[r.start_arm], _ARM_VECTOR[r.end_arm]
            p1 = (a[0] + da[0] * k, a[1] + da[1] * k)
            p2 = (p1[0] + db[0] * k, p1[1] + db[1] * k)
            p3 = (a[0] + db[0] * k, a[1] + db[1] * k)
            return (a, p1, p2, p3, b)
        return (a, b)

    def point_along(self, road: Road | str, s: Fraction | float, forward: bool = True,
                    offset: float | None = None) -> tuple[float, float]:
        """Return the point of a lane ``s`` units from the road's start.

        ``forward`` picks the lane (start to end, or back); the point lies ``offset`` (default
        ``lane_offset``) to the right of the driving direction. The road's nominal ``length`` is
        spread evenly over its drawn polyline, so ``s = length`` is the road's end.
        """
        r = self.road(road) if isinstance(road, str) else road
        line = self.polyline(r)
        seglen = [math.dist(p, q) for p, q in zip(line, line[1:])]
        total = sum(seglen) or 1.0
        target = min(max(float(s) / float(r.length), 0.0), 1.0) * total
        k = 0
        while k < len(seglen) - 1 and target > seglen[k]:
            target -= seglen[k]
            k += 1
        (px, py), (qx, qy), n = line[k], line[k + 1], seglen[k] or 1.0
        t = min(target / n, 1.0)
        x, y = px + (qx - px) * t, py + (qy - py) * t
        dx, dy = (qx - px) / n, (qy - py) / n
        if not forward:
            dx, dy = -dx, -dy
        off = self.lane_offset if offset is None else offset
        return (x + dy * off, y - dx * off)  # right of the direction (dx, dy) is (dy, -dx)

    # -- the compiled system ------------------------------------------------------------------
    @cached_property
    def states(self) -> tuple[StateInfo, ...]:
        """Every state of the compiled system, in the system's order (intersections, then lots)."""
        out: list[StateInfo] = []
        off = self.lane_offset
        for node in self.intersections:
            for arm in ARMS:
                if (node.name, arm) not in self.arm_roads:
                    continue
                heading = _OPPOSITE[arm]  # arrived through ``arm``, so driving away from it
                v = _ARM_VECTOR[arm]
                h = _ARM_VECTOR[heading]
                # Drawn just inside the arm it arrived by, on the right-hand lane.
                pos = (node.pos[0] + v[0] * 2 * off + h[1] * off, node.pos[1] + v[1] * 2 * off - h[0] * off)
                out.append(StateInfo(f"{node.name}.{heading}", "approach", node.name,
                                     frozenset((node.name, *node.props)), pos, heading=heading))
        for lot in self.lots:
            bpos = self.point_along(lot.road, lot.at, lot.forward)
            lpos = self.point_along(lot.road, lot.at, lot.forward, offset=3 * off)
            out.append(StateInfo(lot.branch, "branch", lot.name, frozenset(), bpos,
                                 road=lot.road, at=lot.at))
            out.append(StateInfo(lot.name, "lot", lot.name, frozenset((lot.name, *lot.props)), lpos,
                                 road=lot.road, at=lot.at))
        return tuple(out)

    def state(self, name: str) -> StateInfo:
        """Return what the compiled state ``name`` is (``KeyError`` if there is none)."""
        return self._state_index[name]

    @cached_property
    def _state_index(self) -> dict[str, StateInfo]:
        return {st.name: st for st in self.states}

    def leg(self, src: str, dst: str) -> Leg:
        """Return the lane stretch of the compiled edge ``src -> dst`` (``KeyError`` if none)."""
        return self._leg_index[src, dst]

    @cached_property
    def _leg_index(self) -> dict[tuple[str, str], Leg]:
        return {(g.src, g.dst): g for g in self.legs}

    @cached_property
    def legs(self) -> tuple[Leg, ...]:
        """Every edge of the compiled system as a stretch of one lane, sorted by (src, dst) name."""
        legs: list[Leg] = []
        for road in self.roads:
            for forward in (True, False):
                legs.extend(self._lane_legs(road, forward))
        return tuple(sorted(legs, key=lambda g: (g.src, g.dst)))

    def _lane_legs(self, road: Road, forward: bool) -> Iterator[Leg]:
        if forward:
            origin, out_arm, dest, in_arm = road.start, road.start_arm, road.end, road.end_arm
        else:
            origin, out_arm, dest, in_arm = road.end, road.end_arm, road.start, road.start_arm
        length = road.length
        lots = sorted((g for g in self.lots if g.road == road.name and g.forward == forward),
                      key=lambda g: g.at if forward else -g.at)
        # Stops along the lane: (state name, distance from the lane's beginning, lot or None).
        stops = [(g.branch, g.at if forward else length - g.at, g) for g in lots]
        stops.append((f"{dest}.{_OPPOSITE[in_arm]}", length, None))

        def s(d: Fraction) -> Fraction:  # lane distance -> distance from the road's start
            return d if forward else length - d

        first, d0, _ = stops[0]
        for arm in ARMS:
            if arm == out_arm or (origin, arm) not in self.arm_roads:
                continue
            heading = _OPPOSITE[arm]
            yield Leg(f"{origin}.{heading}", first, road.name, s(Fraction(0)), s(d0), d0,
                      turn=_turn(heading, out_arm))
        for (name, d, lot), (nxt, d_next, _) in zip(stops, stops[1:]):
            yield Leg(name, nxt, road.name, s(d), s(d_next), d_next - d)
            yield Leg(name, lot.name, road.name, s(d), s(d), lot.depth, enters=lot.name)
            yield Leg(lot.name, nxt, road.name, s(d), s(d_next), lot.depth + d_next - d,
                      leaves=lot.name)


def _turn(heading: str, out_arm: str) -> str:
    """Name the move of a car arriving with ``heading`` and leaving through ``out_arm``."""
    order = "NESW"  # clockwise: a right turn is one step on
    step = (order.index(out_arm) - order.index(heading)) % 4
    return {0: "straight", 1: "right", 3: "left"}[step]


def compile_network(net: RoadNetwork) -> WeightedTS:
    """Return the weighted transition system of ``net`` (module docstring; paper, Fig. 6)."""
    builder = SystemBuilder()
    for st in net.states:
        builder.add_state(st.name, props=sorted(st.props), pos=st.pos)
    for leg in net.legs:
        builder.add_edge(leg.src, leg.dst, leg.length)
    builder.set_initial(net.initial)
    return builder.build()


# ---------------------------------------------------------------------------------------------
# Validation of the value (independent of where it came from)
def _validate(net: RoadNetwork) -> None:
    if net.unit not in UNITS:
        raise ModelError(f"unit {net.unit!r} is not one of {', '.join(UNITS)}")
    seen: dict[str, str] = {}
    for kind, items in (("intersection", net.intersections), ("lot", net.lots)):
        for item in items:
            _check_name(item.name, kind)
            if item.name in seen:
                raise _item_error(kind, item.name, f"the name is already used by {seen[item.name]} {item.name!r}")
            seen[item.name] = kind
    if not net.intersections:
        raise ModelError("the network has no intersections")
    nodes = {i.name for i in net.intersections}
    arms: dict[tuple[str, str], str] = {}
    road_names: set[str] = set()
    for road in net.roads:
        _check_name(road.name, "road")
        if road.name in road_names:
            raise _item_error("road", road.name, "duplicate road name")
        road_names.add(road.name)
        for node, arm in ((road.start, road.start_arm), (road.end, road.end_arm)):
            if node not in nodes:
                raise _item_error("road", road.name, f"unknown intersection {node!r} (known: {', '.join(sorted(nodes))})")
            if arm not in ARMS:
                raise _item_error("road", road.name, f"arm {arm!r} of {node!r} is not one of N, E, S, W")
            if (node, arm) in arms:
                raise _item_error("road", road.name, f"arm {node}.{arm} already holds road {arms[node, arm]!r}")
            arms[node, arm] = road.name
        if not isinstance(road.length, Fraction) or road.length <= 0:
            raise _item_error("road", road.name, f"length {_show(road.length)} is not positive")
    roads = {r.name: r for r in net.roads}
    spots: dict[tuple[str, bool, Fraction], str] = {}
    for lot in net.lots:
        if lot.road not in roads:
            raise _item_error("lot", lot.name, f"unknown road {lot.road!r} (known: {', '.join(sorted(roads)) or 'none'})")
        length = roads[lot.road].length
        if not 0 < lot.at < length:
            raise _item_error("lot", lot.name, f"position {_show(lot.at)} is not strictly inside road {lot.road!r} (length {_show(length)})")
        if not isinstance(lot.depth, Fraction) or lot.depth <= 0:
            raise _item_error("lot", lot.name, f"depth {_show(lot.depth)} is not positive")
        key = (lot.road, lot.forward, lot.at)
        if key in spots:
            raise _item_error("lot", lot.name, f"lot {spots[key]!r} is at the same place on the same lane")
        spots[key] = lot.name
    # Every intersection state needs an exit that is not a U-turn.
    for node in net.intersections:
        used = [a for a in ARMS if (node.name, a) in arms]
        if len(used) == 1:
            raise _item_error("intersection", node.name, f"only arm {used[0]} has a road, so a car "
                              "arriving there cannot leave without a U-turn")
    names = {st.name for st in net.states}
    if net.initial not in names:
        raise ModelError(f"initial state {net.initial!r} is not a state of the network "
                         f"(states are like {', '.join(sorted(names)[:4])}, ...)")


def _item_error(kind: str, name: str, message: str) -> ModelError:
    """Return a ModelError about ``kind`` ``name``; ``.item`` lets the TOML reader add the line."""
    err = ModelError(f"{kind} {name!r}: {message}")
    err.item = (kind, name)
    return err


def _check_name(name: Any, kind: str) -> None:
    if not isinstance(name, str) or not _NAME.match(name):
        raise ModelError(f"{kind} name {name!r} must be letters, digits and '_' (not starting with a digit)")


def _show(value: Any) -> str:
    if isinstance(value, Fraction):
        return decimal_text(value) or f"{value.numerator}/{value.denominator}"
    return repr(value)


# ---------------------------------------------------------------------------------------------
# Reading TOML
_TOP_KEYS = ("network", "intersections", "roads", "lots")
_NETWORK_KEYS = ("name", "unit", "initial", "lot_depth", "lane_offset")
_INTERSECTION_KEYS = ("pos", "props")
_ROAD_KEYS = ("name", "from", "to", "length", "points")
_LOT_KEYS = ("name", "road", "at", "fraction", "side", "depth", "props")


class _Reader:
    """Turn a parsed TOML document into a ``RoadNetwork``, naming file:line in every complaint."""

    def __init__(self, text: str, where: str):
        self.text = text
        self.where = where
        self.lines = text.splitlines()

    # Where is it? tomllib keeps no positions, so find the item's line in the text.
    def _header_line(self, header: str, k: int) -> int | None:
        """Return the 1-based line of the ``k``-th ``[[header]]`` table, if written that way."""
        pat = re.compile(r"\s*\[\[\s*" + re.escape(header) + r"\s*\]\]")
        hits = [i + 1 for i, line in enumerate(self.lines) if pat.match(line)]
        return hits[k] if k < len(hits) else None

    def _table_line(self, header: str) -> int | None:
        """Return the 1-based line of the ``[header]`` table, if there is one."""
        pat = re.compile(r"\s*\[\s*" + re.escape(header) + r"\s*\]")
        for i, line in enumerate(self.lines):
            if pat.match(line):
                return i + 1
        return None

    def _key_line(self, key: str) -> int | None:
        pat = re.compile(r"\s*(\[\s*intersections\s*\.\s*)?\"?" + re.escape(key) + r"\"?\s*[=\]]")
        for i, line in enumerate(self.lines):
            if pat.match(line):
                return i + 1
        return None

    def place(self, line: int | None) -> str:
        return f"{self.where}:{line}" if line else self.where

    def fail(self, message: str, line: int | None = None) -> FormatError:
        return FormatError(message, self.place(line))

    def model_fail(self, message: str, line: int | None = None) -> ModelError:
        return ModelError(f"{self.place(line)}: {message}")

    def item_line(self, kind: str, name: str, names: dict[str, list[str]]) -> int | None:
        """Return the line of the item a validation error is about, when it can be found."""
        if kind == "intersection":
            return self._key_line(name)
        plural = {"road": "roads", "lot": "lots"}[kind]
        if name in names[plural]:  # the last one with the name: for a duplicate, the second
            k = len(names[plural]) - 1 - names[plural][::-1].index(name)
            return self._header_line(plural, k)
        return None

    # -- pieces -------------------------------------------------------------------------------
    def number(self, value: Any, what: str, line: int | None) -> Fraction:
        if isinstance(value, bool) or not isinstance(value, (int, Decimal)):
            raise self.fail(f"{what} must be a number, not {value!r}", line)
        try:
            return to_fraction(value)
        except ValueError as err:
            raise self.fail(f"{what}: {err}", line) from None

    def point(self, value: Any, what: str, line: int | None) -> tuple[float, float]:
        if (not isinstance(value, list) or len(value) != 2
                or any(isinstance(v, bool) or not isinstance(v, (int, Decimal)) for v in value)):
            raise self.fail(f"{what} must be a pair of numbers [x, y], not {value!r}", line)
        x, y = (float(v) for v in value)
        if not (math.isfinite(x) and math.isfinite(y)):
            raise self.fail(f"{what} must be finite", line)
        return (x, y)

    def props(self, value: Any, what: str, line: int | None) -> tuple[str, ...]:
        if not isinstance(value, list) or not all(isinstance(p, str) and _NAME.match(p) for p in value):
            raise self.fail(f"{what}: props must be a list of proposition names, not {value!r}", line)
        return tuple(value)

    def keys(self, table: dict, allowed: tuple[str, ...], what: str, line: int | None) -> None:
        extra = sorted(set(table) - set(allowed))
        if extra:
            raise self.fail(f"{what}: unknown key{'s' if len(extra) > 1 else ''} {', '.join(map(repr, extra))} "
                            f"(allowed: {', '.join(allowed)})", line)

    def string(self, table: dict, key: str, what: str, line: int | None) -> str:
        if key not in table:
            raise self.fail(f"{what}: missing {key!r}", line)
        value = table[key]
        if not isinstance(value, str):
            raise self.fail(f"{what}: {key} must be a string, not {value!r}", line)
        return value

    def table_list(self, doc: dict, key: str) -> list[dict]:
        value = doc.get(key, [])
        if not isinstance(value, list) or not all(isinstance(t, dict) for t in value):
            raise self.fail(f"{key!r} must be an array of tables ([[{key}]])", self._key_line(key))
        return value

    # -- the document -------------------------------------------------------------------------
    def network(self, doc: dict) -> RoadNetwork:
        self.keys(doc, _TOP_KEYS, "top level", None)
        head = doc.get("network", {})
        if not isinstance(head, dict):
            raise self.fail("'network' must be a table", self._key_line("network"))
        hline = self._table_line("network")
        self.keys(head, _NETWORK_KEYS, "[network]", hline)
        unit = head.get("unit", "m")
        if unit not in UNITS:
            raise self.fail(f"[network] unit {unit!r} is not one of {', '.join(UNITS)}", self._key_line("unit"))
        if "initial" not in head:
            raise self.fail("[network]: missing 'initial' (the state the car starts in, e.g. \"u1\" or \"i1.N\")", hline)
        initial = self.string(head, "initial", "[network]", self._key_line("initial"))
        default_depth = None
        if "lot_depth" in head:
            default_depth = self.number(head["lot_depth"], "[network] lot_depth", self._key_line("lot_depth"))
        net_name = head.get("name", "")
        if not isinstance(net_name, str):
            raise self.fail(f"[network] name must be a string, not {net_name!r}", self._key_line("name"))

        nodes_doc = doc.get("intersections", {})
        if not isinstance(nodes_doc, dict):
            raise self.fail("'intersections' must be a table of intersections", self._key_line("intersections"))
        nodes = []
        for key, spec in nodes_doc.items():
            line = self._key_line(key)
            what = f"intersection {key!r}"
            if not isinstance(spec, dict):
                raise self.fail(f"{what} must be a table like {{ pos = [0, 0] }}", line)
            self.keys(spec, _INTERSECTION_KEYS, what, line)
            if "pos" not in spec:
                raise self.fail(f"{what}: missing 'pos'", line)
            nodes.append(Intersection(key, self.point(spec["pos"], f"{what} pos", line),
                                      self.props(spec.get("props", []), what, line)))

        roads = []
        for k, spec in enumerate(self.table_list(doc, "roads")):
            line = self._header_line("roads", k)
            name = spec.get("name")
            what = f"road {name!r}" if isinstance(name, str) else f"road #{k + 1}"
            self.keys(spec, _ROAD_KEYS, what, line)
            name = self.string(spec, "name", what, line)
            ends = []
            for key in ("from", "to"):
                text = self.string(spec, key, what, line)
                m = re.fullmatch(r"\s*([^.\s]+)\s*\.\s*([A-Za-z]+)\s*", text)
                if not m or m.group(2).upper() not in ARMS:
                    raise self.fail(f"{what}: {key} = {text!r} must name an intersection's arm, like \"i1.E\"", line)
                ends.append((m.group(1), m.group(2).upper()))
            if "length" not in spec:
                raise self.fail(f"{what}: missing 'length'", line)
            length = self.number(spec["length"], f"{what} length", line)
            if length <= 0:
                raise self.model_fail(f"{what}: length {_show(length)} is not positive", line)
            points = spec.get("points", [])
            if not isinstance(points, list):
                raise self.fail(f"{what}: points must be a list of [x, y] pairs", line)
            pts = tuple(self.point(p, f"{what} point", line) for p in points)
            roads.append(Road(name, ends[0][0], ends[0][1], ends[1][0], ends[1][1], length, pts))
        lengths = {r.name: r.length for r in roads}

        lots = []
        for k, spec in enumerate(self.table_list(doc, "lots")):
            line = self._header_line("lots", k)
            name = spec.get("name")
            what = f"lot {name!r}" if isinstance(name, str) else f"lot #{k + 1}"
            self.keys(spec, _LOT_KEYS, what, line)
            name = self.string(spec, "name", what, line)
            road = self.string(spec, "road", what, line)
            if road not in lengths:
                raise self.model_fail(f"{what}: unknown road {road!r} (known: {', '.join(lengths) or 'none'})", line)
            if ("at" in spec) == ("fraction" in spec):
                raise self.fail(f"{what}: give exactly one of 'at' (distance from the road's start) "
                                "or 'fraction' (of its length)", line)
            if "at" in spec:
                at = self.number(spec["at"], f"{what} at", line)
            else:
                at = self.number(spec["fraction"], f"{what} fraction", line) * lengths[road]
            side = spec.get("side", "right")
            if side not in ("right", "left"):
                raise self.fail(f"{what}: side must be \"right\" or \"left\" (of a car driving from the "
                                f"road's start to its end), not {side!r}", line)
            if "depth" in spec:
                depth = self.number(spec["depth"], f"{what} depth", line)
            elif default_depth is not None:
                depth = default_depth
            else:
                raise self.fail(f"{what}: missing 'depth' (and no [network] lot_depth)", line)
            lots.append(Lot(name, road, at, side == "right", depth, self.props(spec.get("props", []), what, line)))

        offset = head.get("lane_offset")
        if offset is None:
            xs = [n.pos[0] for n in nodes] or [0.0]
            ys = [n.pos[1] for n in nodes] or [0.0]
            offset = 0.02 * max(max(xs) - min(xs), max(ys) - min(ys), 1.0)
        else:
            offset = float(self.number(offset, "[network] lane_offset", self._key_line("lane_offset")))
        try:
            return RoadNetwork(tuple(nodes), tuple(roads), tuple(lots), initial, unit, net_name, offset)
        except ModelError as err:
            item = getattr(err, "item", None)
            line = None
            if item is not None:
                names = {"roads": [r.name for r in roads], "lots": [g.name for g in lots]}
                line = self.item_line(*item, names)
            elif "initial" in str(err):
                line = self._key_line("initial")
            raise self.model_fail(str(err), line) from None


def read_roads(text: str, where: str = "<roads>") -> RoadNetwork:
    """Return the road network written in the TOML ``text``; ``where`` names it in errors.

    Malformed TOML raises ``FormatError`` with tomllib's line and column; a file that reads but
    is not a network (an unknown key, a missing field, a wrong type) raises ``FormatError`` naming
    the line or item; a network that is not a valid model (a road to an unknown intersection, a
    lot on a missing road, a non-positive length, a duplicate name) raises ``ModelError``.
    """
    doc = parse_toml(text, where)
    return _Reader(text, where).network(doc)


def load_roads(path: str | Path) -> RoadNetwork:
    """Return the road network in the TOML file at ``path``."""
    return read_roads(read_text(path), str(path))
