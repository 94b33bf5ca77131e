"""A road grid as the explicit engine's input, computed from its ``GridSpec`` by numpy.

``symplan.systems.grid.explicit_system`` builds the grid state by state (a name, a label set, a
position and three ``Fraction``-weighted edge tuples each, then ``WeightedTS``'s validation of
every edge): 0.17 s at 64² and 3.2 s at 256², plus 2.6 s there for the first ``integer_weights``.
``engine="auto"`` and the benchmarks build a grid this way inside the solve, so here the same
system is built from whole-grid arrays instead — coordinates, headings, the three roads a state
may take (straight, left, right), the row and column lengths, the lot pattern — and the arrays the
explicit engine reads (``arrays``, ``integer_weights``, the label of each state) are filled in at
construction. Names, edges, positions and successor lists are computed per item when asked
(``symplan.verify`` and the outputs read a few), never for the whole grid.

The result is a ``WeightedTS`` (``GridTS``) equal to ``explicit_system(spec)`` field by field
(``tests/systems/test_grid_ts.py`` compares them on seeded specs): its ``names``, ``edges``,
``pos`` and ``successors`` are read-only sequences rather than tuples, and it is not validated
again (the grid is non-blocking and its edges sorted by construction).
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import numpy as np

from .grid import DIRECTIONS, GridSpec, _index_of, _Lazy
from .ts import WeightedTS

__all__ = ["GridTS", "grid_ts"]

#: Weights from this bound on do not fit the engine's int64 arrays (``WeightedTS.arrays``).
_WIDE = 2**62
#: Headings S, W, E, N: the directions in the order of the targets they lead to.
_BY_TARGET = (3, 2, 0, 1)


class GridTS(WeightedTS):
    """The road grid of ``spec`` as an explicit system (see the module docstring); build with ``grid_ts``."""

    spec: GridSpec

    def __init__(self, spec: GridSpec) -> None:  # the dataclass fields are set here, without validation
        n, m = spec.n, spec.m
        count = spec.num_states
        q = np.arange(count, dtype=np.int64)
        h, cell = q & 3, q >> 2
        x, y = cell % n, cell // n
        # the roads of each state, as (count, 4) arrays over the directions S, W, E, N: in that
        # order their targets (cell - n, cell - 1, cell + 1, cell + n) increase, so each state's
        # edges come out sorted; the road back (a U-turn) and the roads off the grid are dropped
        d = np.asarray(_BY_TARGET, dtype=np.int64)  # one column per direction, broadcast over the states
        step = np.asarray(DIRECTIONS, dtype=np.int64)[d]
        nx, ny = x[:, None] + step[:, 0], y[:, None] + step[:, 1]
        keep = (nx >= 0) & (nx < n) & (ny >= 0) & (ny < m) & (d != ((h + 2) & 3)[:, None])
        dst = (ny * n + nx) * 4 + d
        wide = spec.lengths[1] >= _WIDE
        rows = np.asarray(spec.row_lengths, dtype=object if wide else np.int64)
        cols = np.asarray(spec.col_lengths, dtype=object if wide else np.int64)
        length = np.where(d % 2 == 0, rows[y][:, None], cols[x][:, None])  # E/W: the row's, N/S: the column's
        src = np.broadcast_to(q[:, None], keep.shape)[keep]
        dst, length = dst[keep], length[keep]
        # every row and every column has roads (sides >= 2), so every drawn length is some edge's weight
        g = math.gcd(*spec.row_lengths, *spec.col_lengths)
        ints = length // g
        # int64 unless some weight needs more (then Python ints, as WeightedTS.arrays decides)
        weights = ints if wide and int(ints.max()) >= _WIDE else ints.astype(np.int64)
        indptr = np.zeros(count + 1, dtype=np.int64)
        np.cumsum(keep.sum(axis=1), out=indptr[1:])
        labels = _labels(spec, x, y, h)

        fraction = {v: Fraction(v) for v in {*spec.row_lengths, *spec.col_lengths}}  # shared, as explicit_system's

        def edge(k: int) -> tuple[int, int, Fraction]:
            return int(src[k]), int(dst[k]), fraction[int(length[k])]

        def successors(i: int) -> tuple[tuple[int, Fraction], ...]:
            return tuple((int(dst[k]), fraction[int(length[k])]) for k in range(indptr[i], indptr[i + 1]))

        set_ = object.__setattr__  # a frozen dataclass: its fields are set once, here
        set_(self, "spec", spec)
        set_(self, "names", _Lazy(count, lambda i: spec.name(*spec.coords(i))))
        set_(self, "initial", spec.index(*spec.initial))
        set_(self, "labels", labels)
        set_(self, "edges", _Lazy(len(src), edge))
        set_(self, "pos", _Lazy(count, lambda i: _position(*spec.coords(i))))
        set_(self, "_index", {})
        # WeightedTS's cached views, filled in now: ``cached_property`` reads the instance's dict first
        self.__dict__["arrays"] = (src, dst, weights)
        self.__dict__["integer_weights"] = (tuple(ints.tolist()), Fraction(g))
        self.__dict__["successors"] = _Lazy(count, successors)
        self.__dict__["propositions"] = frozenset().union(*set(labels))

    def index(self, name: str) -> int:
        """Return the index of the state called ``name``, read from the name (``KeyError`` if none is)."""
        return _index_of(self.spec, name)

    def _fields(self) -> tuple[Any, ...]:
        return (tuple(self.names), self.initial, self.labels, tuple(self.edges), tuple(self.pos or ()))

    def __eq__(self, other: object) -> bool:
        """Equal to any ``WeightedTS`` with the same fields (``explicit_system(spec)`` among them)."""
        if isinstance(other, GridTS) and other.spec == self.spec:
            return True
        if not isinstance(other, WeightedTS):
            return NotImplemented
        theirs = (other.names, other.initial, other.labels, tuple(other.edges), other.pos)
        return self._fields() == tuple(tuple(f) if isinstance(f, _Lazy) else f for f in theirs)

    def __hash__(self) -> int:  # as the dataclass hashes an equal WeightedTS
        return hash(self._fields())

    def __repr__(self) -> str:
        return f"GridTS({self.spec.n}×{self.spec.m}, {self.num_states:,} states, {self.num_edges:,} edges)"

    def __reduce__(self) -> tuple[Any, ...]:  # its per-item views are closures: rebuild it from the spec
        return (GridTS, (self.spec,))


def grid_ts(spec: GridSpec) -> GridTS:
    """Return the grid of ``spec`` as a ``WeightedTS`` built by numpy (the module docstring)."""
    return GridTS(spec)


def _labels(spec: GridSpec, x: np.ndarray, y: np.ndarray, h: np.ndarray) -> tuple[frozenset[str], ...]:
    """Return L(q) of every state: the lot pattern looked up by slot, then the forbidden road's eight states."""
    period = spec.period
    slot = ((y % period) * period + x % period) * 4 + h
    distinct: dict[frozenset[str], int] = {frozenset(): 0}
    lots = sorted(((py * period + px) * 4 + ph, distinct.setdefault(frozenset((p,)), len(distinct)))
                  for (px, py, ph), p in spec._lots.items() if px < period and py < period)
    label = np.zeros(len(slot), dtype=np.int64)
    if lots:
        keys = np.asarray([k for k, _ in lots], dtype=np.int64)
        at = np.minimum(np.searchsorted(keys, slot), len(keys) - 1)
        hit = keys[at] == slot
        label[hit] = np.asarray([c for _, c in lots], dtype=np.int64)[at[hit]]
    for fx, fy in spec.forbidden:  # fa / fb, with whatever lot the state also has
        if 0 <= fx < spec.n and 0 <= fy < spec.m:
            for ph in range(4):
                lab = spec.labels_of(fx, fy, ph)
                label[spec.index(fx, fy, ph)] = distinct.setdefault(lab, len(distinct))
    table = np.empty(len(distinct), dtype=object)
    for lab, c in distinct.items():
        table[c] = lab
    return tuple(table[label].tolist())


def _position(x: int, y: int, h: int) -> tuple[float, float]:
    """Where state ``(x, y, h)`` is drawn: on the right-hand lane, a little before the intersection."""
    dx, dy = DIRECTIONS[h]
    return (x - 0.25 * dx + 0.08 * dy, y - 0.25 * dy - 0.08 * dx)
