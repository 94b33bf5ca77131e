"""Encode a team of robots for the symbolic engine: per-robot bits, never the team TS.

The team system is the event-based one of ``symplan.team.model``: a team state is, per robot
``i``, a pair ``(q_i, r_i)`` — ``r_i = 0`` *at* state ``q_i``, ``r_i > 0`` travelling into
``q_i`` with ``r_i`` team time units left. ``TeamEncoding`` gives every robot

- its own system's fields, renamed ``a{i}_<field>`` (robot ``i``'s encoding — an
  ``ExplicitEncoding`` of a ``WeightedTS``, or the arithmetic ``GridEncoding`` of a road grid —
  builds its predicates through ``_RobotLayout``, a view of the team layout that renames its
  fields; it never learns that other robots exist), and
- a remaining-time field ``a{i}__r`` of ``bits_for(W_i)`` bits, ``W_i`` the robot's largest
  weight in team units (a robot whose every edge lasts one unit has none: ``r_i`` is always 0).

The team edge of weight ``w`` (one relation per ``w``, as the engine's cost-layered searches
want) is a conjunction of per-robot parts and one shared constraint::

    R_w = ⋀_i P_i(w)  ∧  ⋁_i r_i' = 0
    P_i(w) = (r_i = 0 ∧ ⋁_{c ≥ w} E_i^c(q_i, q_i') ∧ r_i' = c − w)       the robot picks an edge
           ∨ (r_i ≥ w ∧ q_i' = q_i ∧ r_i = r_i' + w)                     or keeps travelling

``E_i^c`` is the robot's own relation of weight ``c`` (in team units). Every robot moves on by
``w``; one that reaches zero arrives, and the disjunction says some robot does, so ``w`` is the
least remaining time — exactly ``Team.moves``. Labels: ``r.p`` is robot ``r``'s ``p`` with
``r_r = 0``; ``p`` is their disjunction over the robots.

**Time units** (``steps="unit"``, the default). The same team, one time unit per step: a single
relation of weight 1, robots fully independent of each other,

    R_1 = ⋀_i (r_i = 0 ∧ ⋁_c E_i^c(q_i, q_i') ∧ r_i' = c − 1)  ∨  (r_i > 0 ∧ q_i' = q_i ∧ r_i' = r_i − 1)

and the codes where every robot travels (⋀_i r_i > 0) are *silent*: moments between two team
states, which the automaton does not read (``SystemEncoding.silent``). A team edge of weight
``w`` is then ``w`` unit steps through ``w − 1`` silent codes, so costs, runs and team states are
those of the event-based relations; what changes is the work. The event-based form needs one
relation per team weight and its cost-layered searches image each of them at every cost layer
(1,140 of them on the exact testbed); in time units every cost layer is one image of one
relation with no shared "some robot arrives" constraint, whose BDD is about the sum of the
robots' parts. ``steps="event"`` keeps the event-based relations (benchmarks/team.md compares).

**Variable order.** ``order="blocks"`` (default) puts each robot's bits together — its own
system's order, then its remaining time — robot after robot; ``"interleaved"`` interleaves every
field of every robot by significance. Each bit keeps its primed copy beside it either way (the
``Layout`` does that). The parts of different robots share no variable, so in blocks the
relation is about the sum of the robots' parts, while interleaving mixes robots that move
independently; benchmarks/team.md has the measured sizes and times.

A team state's index (``state_index``) is the mixed-radix number of its ``(q_i, r_i)``:
``team_state`` decodes it.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any, Iterable, Mapping, cast

from ..errors import ModelError
from ..systems.grid import GridView
from ..systems.ts import WeightedTS
from ..team.model import Team, TeamState
from .encoding import ExplicitEncoding, SystemEncoding
from .grid_encoding import GridEncoding
from .layout import Field, Layout, Vec, bits_for

__all__ = ["TeamEncoding", "robot_encoding", "ORDERS", "STEPS"]

ORDERS = ("blocks", "times-first", "times-last", "interleaved")
#: ``steps``: one relation of weight 1 with silent codes between arrivals, or one per team weight.
STEPS = ("unit", "event")


def robot_encoding(system: Any) -> tuple[SystemEncoding, frozenset[int]]:
    """Return a robot system's symbolic encoding and the integer weights its relation uses.

    A ``WeightedTS`` gets an ``ExplicitEncoding``; a road grid (``GridView``) its arithmetic
    ``GridEncoding``, so a large grid is never enumerated.
    """
    if isinstance(system, WeightedTS):
        ints, _ = system.integer_weights
        return ExplicitEncoding(system), frozenset(ints)
    if isinstance(system, GridView):
        spec = system.spec
        return GridEncoding(spec), frozenset(spec.row_lengths) | frozenset(spec.col_lengths)
    raise ModelError(f"the symbolic team engine needs a WeightedTS or a road grid per robot, "
                     f"not {type(system).__name__}")


class _RobotLayout:
    """The team layout as one robot's encoding sees it: its field ``f`` is the team's ``a{i}_f``.

    It offers what an encoding may use of a ``Layout`` (``bdd``, ``cur``/``nxt``/``src``,
    ``field_bits``, ``width``, ``set_from_indices``, ``relation_from_pairs``).
    """

    def __init__(self, layout: Layout, prefix: str):
        self.layout, self.prefix, self.bdd = layout, prefix, layout.bdd

    def cur(self, name: str) -> Vec:
        return self.layout.cur(self.prefix + name)

    def nxt(self, name: str) -> Vec:
        return self.layout.nxt(self.prefix + name)

    def src(self, name: str) -> Vec:
        return self.layout.src(self.prefix + name)

    def field_bits(self, name: str, copy: str = "cur") -> tuple[str, ...]:
        return self.layout.field_bits(self.prefix + name, copy)

    def width(self, name: str) -> int:
        return self.layout.width(self.prefix + name)

    def set_from_indices(self, name: str, indices: Iterable[int], copy: str = "cur") -> Any:
        return self.layout.set_from_indices(self.prefix + name, indices, copy)

    def relation_from_pairs(self, name: str, pairs: Iterable[tuple[int, int]]) -> Any:
        return self.layout.relation_from_pairs(self.prefix + name, pairs)


class _Member:
    """One robot inside the team encoding: its encoding, field names and weights in team units."""

    def __init__(self, i: int, team: Team):
        robot = team.robots[i]
        self.name = robot.name
        self.encoding, own_weights = robot_encoding(robot.system)
        factor = Fraction(self.encoding.weight_scale) / team.unit
        if factor.denominator != 1:  # cannot happen: the unit divides every robot's scale
            raise ModelError(f"robot {robot.name}: its weight scale is not a multiple of the team's time unit")
        self.factor = int(factor)
        self.prefix = f"a{i}_"
        self.fields = tuple(Field(self.prefix + f.name, f.width) for f in self.encoding.fields)
        #: ``W_i``: remaining times are 0 .. W_i - 1 after any team step.
        self.max_weight = max(own_weights) * self.factor if own_weights else 1
        self.r_field = Field(self.prefix + "_r", bits_for(self.max_weight)) if self.max_weight > 1 else None
        self.num_states = self.encoding.num_states

    def view(self, layout: Layout) -> Layout:
        """Return the team layout as this robot's encoding sees it (``_RobotLayout``: its own field names)."""
        return cast(Layout, _RobotLayout(layout, self.prefix))

    def own_bit_order(self) -> list[tuple[str, int]]:
        """Return the robot's system bits, top first: its encoding's order, else interleaved by significance."""
        order = self.encoding.bit_order
        if order is not None:
            return [(self.prefix + f, level) for f, level in order]
        top = max(f.width for f in self.fields)
        return [(f.name, level) for level in reversed(range(top)) for f in self.fields if level < f.width]

    def r(self, layout: Layout, copy: str) -> Vec | None:
        if self.r_field is None:
            return None
        return Vec(layout.bdd, layout.field_bits(self.r_field.name, copy))

    def r_is(self, layout: Layout, copy: str, k: int) -> Any:
        """Return ``r_i == k`` (no field: ``r_i`` is always 0)."""
        r = self.r(layout, copy)
        if r is None:
            return layout.bdd.true if k == 0 else layout.bdd.false
        return r.eq_const(k)


class TeamEncoding(SystemEncoding):
    """The team of ``team`` as one ``SystemEncoding`` (see the module docstring)."""

    def __init__(self, team: Team, order: str = "blocks", steps: str = "unit"):
        if order not in ORDERS:
            raise ValueError(f"unknown team variable order {order!r}; choose one of {', '.join(ORDERS)}")
        if steps not in STEPS:
            raise ValueError(f"unknown team steps {steps!r}; choose one of {', '.join(STEPS)}")
        self.team, self.order, self.steps = team, order, steps
        self.members = tuple(_Member(i, team) for i in range(team.size))
        self._fields = tuple(f for m in self.members for f in (*m.fields, *((m.r_field,) if m.r_field else ())))
        #: mixed radix of ``state_index``: robot i's digit is ``q_i * W_i + r_i``.
        self._radix = [m.num_states * m.max_weight for m in self.members]
        self._stride = [math.prod(self._radix[i + 1:]) for i in range(len(self.members))]
        self._labels: dict[tuple[int, str], Any] = {}
        self._labels_layout: Layout | None = None

    # -- the interface ----------------------------------------------------------------------
    @property
    def fields(self) -> tuple[Field, ...]:
        return self._fields

    @property
    def num_states(self) -> int:
        return math.prod(self._radix)

    @property
    def weight_scale(self) -> Fraction:
        return self.team.unit

    @property
    def propositions(self) -> frozenset[str]:
        return self.team.propositions

    @property
    def bit_order(self) -> tuple[tuple[str, int], ...] | None:
        if self.order == "interleaved":
            return None
        times = {m.name: [(m.r_field.name, level) for level in reversed(range(m.r_field.width))]
                 if m.r_field is not None else [] for m in self.members}
        out: list[tuple[str, int]] = []
        if self.order == "times-first":
            out += [b for m in self.members for b in times[m.name]]
        for m in self.members:
            out += m.own_bit_order()
            if self.order == "blocks":
                out += times[m.name]
        if self.order == "times-last":
            out += [b for m in self.members for b in times[m.name]]
        return tuple(out)

    @property
    def prune_unreachable(self) -> bool:
        # Every combination of positions and remaining times is declared, few are reachable
        # (169,344 of 4,194,304 codes for two robots on 8×8): the fair fixpoints over all of them
        # cost more than one forward fixpoint over the team relation plus fair ones inside it.
        return True

    @property
    def components(self) -> int:
        return len(self.members)

    def valid(self, layout: Layout) -> Any:
        u = layout.bdd.true
        for m in self.members:
            u &= m.encoding.valid(m.view(layout))
            r = m.r(layout, "cur")
            if r is not None:
                u &= r.lt_const(m.max_weight)
        return u

    def silent(self, layout: Layout) -> Any:
        if self.steps == "event":
            return layout.bdd.false
        u = layout.bdd.true
        for m in self.members:
            u &= ~m.r_is(layout, "cur", 0)
        return u

    def initial(self, layout: Layout) -> Any:
        u = layout.bdd.true
        for m in self.members:
            u &= m.encoding.initial(m.view(layout)) & m.r_is(layout, "cur", 0)
        return u

    def label(self, layout: Layout, prop: str) -> Any:
        head, dot, tail = prop.partition(".")
        names = [m.name for m in self.members]
        if dot and head in names:
            return self._robot_label(layout, names.index(head), tail)
        u = layout.bdd.false
        for i in range(len(self.members)):
            u |= self._robot_label(layout, i, prop)
        return u

    def relation(self, layout: Layout) -> dict[int, Any]:
        bdd = layout.bdd
        moves = []  # per robot: {c in team units: E_i^c}, and "its system state stays"
        for m in self.members:
            own = m.encoding.relation(m.view(layout))
            moves.append({w * m.factor: e for w, e in own.items()})
        same = []
        for m in self.members:
            u = bdd.true
            for f in m.fields:
                u &= layout.nxt(f.name).eq(layout.cur(f.name))
            same.append(u)
        if self.steps == "unit":
            r_1 = bdd.true
            for m, edges, stay in zip(self.members, moves, same):
                r_1 &= self._robot_tick(layout, m, edges, stay)
            return {1: r_1} if r_1 != bdd.false else {}
        arrives = bdd.false
        for m in self.members:
            arrives |= m.r_is(layout, "nxt", 0)
        top = max(m.max_weight for m in self.members)
        parts: dict[int, Any] = {}
        for w in range(1, top + 1):
            r_w = arrives
            for m, edges, stay in zip(self.members, moves, same):
                r_w &= self._robot_part(layout, m, edges, stay, w)
                if r_w == bdd.false:
                    break
            if r_w != bdd.false:
                parts[w] = r_w
        return parts

    def state_index(self, values: Mapping[str, int]) -> int:
        index = 0
        for m, stride in zip(self.members, self._stride):
            q = m.encoding.state_index({f.name[len(m.prefix):]: values[f.name] for f in m.fields})
            r = values[m.r_field.name] if m.r_field is not None else 0
            index += (q * m.max_weight + r) * stride
        return index

    def state_name(self, index: int) -> str:
        return self.team.state_name(self.team_state(index))

    # -- team states ------------------------------------------------------------------------
    def team_state(self, index: int) -> TeamState:
        """Return the team state ``(q_i, r_i)`` per robot of a ``state_index``."""
        out = []
        for m, radix, stride in zip(self.members, self._radix, self._stride):
            q, r = divmod(index // stride % radix, m.max_weight)
            out.append((q, r))
        return tuple(out)

    # -- parts ------------------------------------------------------------------------------
    def _robot_label(self, layout: Layout, i: int, prop: str) -> Any:
        if self._labels_layout is not layout:  # the cache holds one layout's BDDs
            self._labels, self._labels_layout = {}, layout
        key = (i, prop)
        u = self._labels.get(key)
        if u is None:
            m = self.members[i]
            if prop in m.encoding.propositions:
                u = m.encoding.label(m.view(layout), prop) & m.r_is(layout, "cur", 0)
            else:
                u = layout.bdd.false
            self._labels[key] = u
        return u

    @staticmethod
    def _robot_tick(layout: Layout, m: _Member, edges: Mapping[int, Any], stay: Any) -> Any:
        """Return robot ``m``'s part of one time unit: at a state it picks an edge, else travels on by 1."""
        bdd = layout.bdd
        pick = bdd.false
        for c, e in edges.items():
            pick |= e & m.r_is(layout, "nxt", c - 1)
        u = m.r_is(layout, "cur", 0) & pick
        r, r1 = m.r(layout, "cur"), m.r(layout, "nxt")
        if r is not None and r1 is not None:
            u |= stay & r.ge_const(1) & r.eq_plus(r1, 1)
        return u

    @staticmethod
    def _robot_part(layout: Layout, m: _Member, edges: Mapping[int, Any], stay: Any, w: int) -> Any:
        """Return P_i(w): robot ``m`` at a state picks an edge of weight ≥ w, or travels on by w."""
        bdd = layout.bdd
        pick = bdd.false
        for c, e in edges.items():
            if c >= w:
                pick |= e & m.r_is(layout, "nxt", c - w)
        u = m.r_is(layout, "cur", 0) & pick
        r, r1 = m.r(layout, "cur"), m.r(layout, "nxt")
        if r is not None and r1 is not None:
            u |= stay & r.ge_const(w) & r.eq_plus(r1, w)
        return u

