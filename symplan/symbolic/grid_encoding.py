"""Encode a road grid for the symbolic engine from coordinate arithmetic: no state is enumerated.

A state ``(x, y, h)`` of ``symplan.systems.grid`` is three bit vectors, and every part of the
model is an arithmetic predicate over them, so the BDDs grow with the number of bits:

- move east ``x' = x + 1 ∧ x' < n ∧ y' = y``, west ``x = x' + 1 ∧ y' = y``, north and south alike;
- the arrival heading is the direction driven, ``h' = d``, and "no U-turn" is ``h ≠ d + 2 (mod 4)``:
  one constant comparison per direction, so there is no modular arithmetic on ``h`` to get wrong;
- road length: ``row_lengths[y] = w`` for horizontal roads, ``col_lengths[x] = w`` for vertical
  ones — a table over one coordinate — giving one relation per distinct weight ``w``;
- lots: ``x mod P = px ∧ y mod P = py ∧ h = ph`` (the low ``log2 P`` bits) per pattern slot;
  ``fa``/``fb``: one intersection each.

The spec is the value the explicit form (``symplan.systems.grid.explicit_system``) is built from;
``tests/systems/test_grid.py`` decodes these relations and compares them edge by edge, per weight.

**Where the heading bits sit.** By default the engine's ``Layout`` interleaves the fields by bit
significance, least significant bits aligned, so the 2-bit heading lands at the bottom of the
order. ``heading_on_top=True`` asks for the heading above the coordinates instead (through
``SystemEncoding.bit_order``). The relation alone is smaller that way when the length tables are
irregular (24k against 380k nodes per weight on 4096×4096, aperiodic lengths), but the engine's sets
are not, and whole solves are slower with the heading on top — CPU seconds, top against default:
mission D 512×512 1.8 s / 0.56 s, 1024×1024 5.1 s / 1.2 s; mission A aperiodic 128×128 3.5 s /
1.1 s, 256×256 9.2 s / 6.3 s (largest sets 1.6–1.8× larger on top). So the heading stays at the bottom.

**Where the coordinates sit.** Where the road lengths repeat (every 8 blocks by default), x and
y are interleaved: the relation and the engine's sets are a few hundred nodes at any size, and
interleaving helps them 13–24×. Where every road's length is drawn on its own and the grid has
at least ``BLOCKED_FROM`` intersections on its longer side, all of x's bits go above all of y's
(``bit_order``; the heading still last). The length tables ``row_lengths[y] = w`` and
``col_lengths[x] = w`` are then irregular functions of every bit of one coordinate, and a set
or relation that joins both — the relation per weight, the states a given cost away from a lot
— is a product of the two: interleaved, its nodes multiply (a subfunction per pair of partial
x and y), blocked, they add (x's decisions, then y's). Measured on aperiodic grids
(benchmarks/README.md, "Aperiodic grids: the coordinates' order"): the relation 54k → 7.6k
nodes at 512² (mission D); whole solves in blocks against interleaved, CPU seconds, same runs,
missions A and D over eight seeds: 1.5–5.5× faster at 512², 8–20× at 2048². At 128² the two
orders were a toss-up (0.7–2.0×) while the counter procedure's probes looked near the start in
balls of reached states, which the interleaved order keeps small; with boxes of intersections
instead (``neighbourhood``), blocks won every cell at 128² (1.2–2.7×, missions A, B, D, F,
seeds 0–3, ``benchmarks/aperiodic_order.py``), and at 64² neither order did (0.7–1.9×; in
blocks the default rule picks the pair table on some of them). Hence ``BLOCKED_FROM`` = 128.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any, Mapping, cast

from ..systems.grid import FORBIDDEN_FROM, FORBIDDEN_TO, GATHER, UPLOAD, GridSpec
from .encoding import SystemEncoding
from .bitvec import Vec, bits_for, from_sorted_keys
from .layout import Field, Layout

__all__ = ["GridEncoding", "grid_encoding", "FEW_LOTS", "BLOCKED_FROM"]

#: Lots in the whole grid up to which the segment sources go below every other bit (``source_placement``).
FEW_LOTS = 4
#: Intersections on the longer side from which a grid whose road lengths do not repeat puts all
#: of x's bits above all of y's (module docstring, "Where the coordinates sit")
BLOCKED_FROM = 128


class GridEncoding(SystemEncoding):
    """The grid of ``spec`` as a ``SystemEncoding`` (see the module docstring)."""

    def __init__(self, spec: GridSpec, heading_on_top: bool = False):
        self.spec = spec
        self.heading_on_top = heading_on_top
        self._fields = (Field("h", 2), Field("x", bits_for(spec.n)), Field("y", bits_for(spec.m)))

    # -- the interface ----------------------------------------------------------------------
    @property
    def fields(self) -> tuple[Field, ...]:
        return self._fields

    @property
    def num_states(self) -> int:
        return self.spec.num_states

    @property
    def blocked(self) -> bool:
        """Whether x's bits all sit above y's (module docstring, "Where the coordinates sit")."""
        spec = self.spec
        return not self.heading_on_top and not spec.lengths_repeat and max(spec.n, spec.m) >= BLOCKED_FROM

    @property
    def coordinates_order(self) -> str:
        """``"blocked"`` or ``"interleaved"``: how x's and y's bits sit (``stats["coordinates"]``)."""
        return "blocked" if self.blocked else "interleaved"

    @property
    def bit_order(self) -> tuple[tuple[str, int], ...] | None:
        bx, by = self._fields[1].width, self._fields[2].width
        heading = [("h", 1), ("h", 0)]
        if self.blocked:
            return (*[("x", level) for level in reversed(range(bx))],
                    *[("y", level) for level in reversed(range(by))], *heading)
        if not self.heading_on_top:
            return None
        coords = [(f, level) for level in reversed(range(max(bx, by)))
                  for f, width in (("x", bx), ("y", by)) if level < width]
        return (*heading, *coords)

    @property
    def source_placement(self) -> str:
        """Return ``"bottom"`` when the grid holds at most ``FEW_LOTS`` lots, else ``"interleaved"``.

        With few lots the segment sources are a few states at one or two intersections (far lots:
        one upload lot, so S is that arrival state × the automaton's states): interleaved, their
        constant bits sit between every pair of state bits and double each cost layer's nodes
        (233 against 125 on average at 256², mission A), while at the bottom they are a small
        shared tail. Measured (mission A, symbolic solve, same runs): far lots 64² 0.20 → 0.15 s,
        256² 1.25 → 0.77 s; with more lots the sources spread and the bottom loses — 8 lots on
        256² 0.34 → 0.36 s, 32 lots 0.15 → 2.0 s, the default density 0.04 → 32 s.
        """
        return "bottom" if self.lot_count <= FEW_LOTS else "interleaved"

    @property
    def lot_count(self) -> int:
        """Return the number of lot states in the grid (the pattern's slots times their repetitions)."""
        spec = self.spec
        return sum(len(range(px, spec.n, spec.period)) * len(range(py, spec.m, spec.period))
                   for px, py, _, _ in spec.pattern)

    @property
    def weight_scale(self) -> Fraction:
        return Fraction(1)

    @property
    def propositions(self) -> frozenset[str]:
        return frozenset({GATHER, UPLOAD, FORBIDDEN_FROM, FORBIDDEN_TO})

    def valid(self, layout: Layout) -> Any:
        x, y, _ = self._vecs(layout, "cur")
        return x.lt_const(self.spec.n) & y.lt_const(self.spec.m)

    def initial(self, layout: Layout) -> Any:
        x, y, h = self._vecs(layout, "cur")
        x0, y0, h0 = self.spec.initial
        return x.eq_const(x0) & y.eq_const(y0) & h.eq_const(h0)

    def neighbourhood(self, layout: Layout, radius: int) -> Any:
        """Return the intersections at most ``radius`` blocks from the start in x and in y, every heading.

        Two range comparisons, a few dozen nodes in either coordinate order, against the states
        a start reaches in ``radius`` steps: a diamond whose rings cost one image each (256 of
        them, 0.6 s, on a 512×512 aperiodic grid — more than the rest of the search there).
        """
        x, y, _ = self._vecs(layout, "cur")
        spec = self.spec
        x0, y0, _ = spec.initial
        return (x.in_range(max(0, x0 - radius), min(spec.n - 1, x0 + radius))
                & y.in_range(max(0, y0 - radius), min(spec.m - 1, y0 + radius)))

    def label(self, layout: Layout, prop: str) -> Any:
        spec, bdd = self.spec, layout.bdd
        x, y, h = self._vecs(layout, "cur")
        if prop in (FORBIDDEN_FROM, FORBIDDEN_TO):
            cx, cy = spec.forbidden[0 if prop == FORBIDDEN_FROM else 1]
            return x.eq_const(cx) & y.eq_const(cy)
        low = spec.period.bit_length() - 1  # x mod P is the low log2(P) bits
        u = bdd.false
        for px, py, ph, p in spec.pattern:
            if p == prop:
                u |= _low_bits(x, low, px) & _low_bits(y, low, py) & h.eq_const(ph)
        return u & self.valid(layout)

    def relation(self, layout: Layout) -> dict[int, Any]:
        spec, bdd = self.spec, layout.bdd
        x, y, h = self._vecs(layout, "cur")
        x1, y1, h1 = self._vecs(layout, "nxt")
        same_x, same_y = x1.eq(x), y1.eq(y)
        moves = {  # direction -> (x', y') from (x, y), and whether the road is horizontal
            0: (x1.eq_plus(x, 1) & x1.lt_const(spec.n) & same_y, True),
            1: (y1.eq_plus(y, 1) & y1.lt_const(spec.m) & same_x, False),
            2: (x1.eq_plus(x, -1) & same_y, True),
            3: (y1.eq_plus(y, -1) & same_x, False),
        }
        relations: dict[int, Any] = {}
        for w in sorted(set(spec.row_lengths) | set(spec.col_lengths)):
            rows_w = from_sorted_keys(bdd, y.bits, [k for k, v in enumerate(spec.row_lengths) if v == w])
            cols_w = from_sorted_keys(bdd, x.bits, [k for k, v in enumerate(spec.col_lengths) if v == w])
            u = bdd.false
            for d, (move, horizontal) in moves.items():
                u |= h1.eq_const(d) & ~h.eq_const((d + 2) % 4) & move & (rows_w if horizontal else cols_w)
            relations[w] = u
        return relations

    def state_index(self, values: Mapping[str, int]) -> int:
        x, y, h = self.coordinates(values)
        return self.spec.index(x, y, h)

    def state_name(self, index: int) -> str:
        return self.spec.name(*self.spec.coords(index))

    # -- the bit layout -----------------------------------------------------------------------
    def coordinates(self, values: Mapping[str, int]) -> tuple[int, int, int]:
        """Return ``(x, y, h)`` from the fields' values."""
        return values["x"], values["y"], values["h"]

    def _vecs(self, layout: Layout, copy: str) -> tuple[Vec, Vec, Vec]:
        """Return the x, y and h bit vectors of ``copy`` (``cur`` or ``nxt``)."""
        return cast(tuple[Vec, Vec, Vec], tuple(Vec(layout.bdd, layout.field_bits(f, copy)) for f in ("x", "y", "h")))


def _low_bits(v: Vec, low: int, value: int) -> Any:
    """Return ``v mod 2**low == value``, also when ``v`` has fewer than ``low`` bits."""
    k = min(low, v.width)
    if value >> k:
        return v.bdd.false  # the grid is narrower than the period: this slot never occurs
    if k == 0:
        return v.bdd.true
    return Vec(v.bdd, v.bits[-k:]).eq_const(value)


def grid_encoding(spec: GridSpec, heading_on_top: bool = False) -> GridEncoding:
    """Return the structured symbolic encoding of the grid ``spec``."""
    return GridEncoding(spec, heading_on_top=heading_on_top)
