"""Scaled road grids: N×M intersections on two-way roads, the testbed's rules at any size.

One frozen ``GridSpec`` fixes everything about a grid; the explicit ``WeightedTS`` here and the
structured BDD encoding (``symplan.symbolic.grid_encoding``) are both read off the same spec, so
they are the same system (a test decodes the BDD relation and compares it edge by edge).

The model, decided once for both forms:

- **States.** Intersection ``(x, y)``, ``0 <= x < n``, ``0 <= y < m``, has four states, one per
  *arrival heading* ``h`` — the direction the car was driving when it reached the intersection:
  ``E=0, N=1, W=2, S=3`` (counter-clockwise, so a left turn is ``h+1`` and a right turn ``h-1``
  mod 4). State index ``((y * n) + x) * 4 + h``; name ``i{x}_{y}{H}`` (``i3_5N``: at (3, 5),
  arrived heading north). All ``4·n·m`` states exist, also those whose arrival road would come
  from outside the grid (they are unreachable from the initial state unless chosen as it).
- **Moves.** From ``(x, y, h)`` the car leaves in direction ``d`` ∈ {straight ``h``, left ``h+1``,
  right ``h-1``} — never a U-turn ``h+2`` — along the road to the neighbour ``(x, y) + d``, if that
  neighbour is in the grid, arriving in state ``(x + dx, y + dy, d)``. With ``n, m >= 2`` every
  intersection has two perpendicular neighbours, and a U-turn forbids only one direction, so
  every state has a successor: no dead-end exception is needed, and sizes below 2 are rejected.
- **Lengths.** Every horizontal road in row ``y`` has length ``row_lengths[y]``, every vertical
  road in column ``x`` has ``col_lengths[x]``; integers drawn uniformly from ``lengths`` (inclusive)
  by a generator seeded with ``seed`` (prefix-stable: a larger grid keeps a smaller grid's rows).
  By default ``length_period`` rows (and columns) are drawn and then repeat, like the lots: a
  city of repeated blocks, whose BDDs stay small at any size. ``length_period=None`` draws every
  row and column independently — an irregular city, where the symbolic engine's sets grow with N
  (the benchmark measures both regimes).
- **Lots.** A lot sits at the end of a lane, on its right-hand side, just before the
  intersection; driving that lane ends in the arrival state, which carries the lot's proposition
  ``gather`` or ``upload``. Lots repeat with period ``period`` (a power of two) in x and y: a
  seeded ``pattern`` of ``(x mod period, y mod period, h)`` slots, ``round(density · 4 · period²)``
  of them (at least two), half upload and the rest gather. ``density`` is therefore the fraction
  of arrival states that are lots (exactly, on grids whose sides are multiples of the period).
  (The testbed's lot + branch-point pair is not used here: it would add state kinds without
  changing what the benchmark measures, and it keeps the system at exactly 4·n·m states.)
- **Forbidden road** (mission F). All four states of intersection ``forbidden[0]`` carry ``fa``
  and all four of its east neighbour ``forbidden[1]`` carry ``fb``; ``G !(fa & X fb)`` forbids
  driving that road eastwards, as the paper's case F forbids the road from i4 to i2.
- **Initial state**: ``(0, 0)`` arrived heading west (coming from ``(1, 0)``), unless the spec
  names another ``start`` (a team's robots start at distinct corners: ``corner_start``).
"""

from __future__ import annotations

import random
from dataclasses import dataclass, replace
from functools import cached_property
from fractions import Fraction
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from ..errors import ModelError
from .ts import WeightedTS

__all__ = [
    "GridSpec", "GridView", "grid_spec", "grid_system", "explicit_system",
    "HEADINGS", "DIRECTIONS", "GATHER", "UPLOAD", "FORBIDDEN_FROM", "FORBIDDEN_TO",
]

HEADINGS = "ENWS"
#: ``DIRECTIONS[h]`` is the unit step ``(dx, dy)`` of heading ``h``.
DIRECTIONS = ((1, 0), (0, 1), (-1, 0), (0, -1))
GATHER, UPLOAD = "gather", "upload"
FORBIDDEN_FROM, FORBIDDEN_TO = "fa", "fb"

_MAX_SIDE = 1 << 20  # beyond this the benchmark's BDDs, not the spec, would be the limit
#: The largest lot-pattern period: 4·256² = 262,144 slots. A density so small that two lots need a
#: larger period (below about 5.7e-6) would make the pattern, not the grid, the work.
MAX_PERIOD = 256


@dataclass(frozen=True)
class GridSpec:
    """Everything that defines one road grid; build it with ``grid_spec`` (which validates)."""

    n: int
    m: int
    seed: int
    density: Fraction
    lengths: tuple[int, int]
    period: int
    length_period: int | None
    row_lengths: tuple[int, ...]
    col_lengths: tuple[int, ...]
    #: ``(px, py, h, prop)``: arrival state ``(x, y, h)`` with ``x % period == px`` and
    #: ``y % period == py`` carries ``prop`` (``gather`` or ``upload``); sorted.
    pattern: tuple[tuple[int, int, int, str], ...]
    forbidden: tuple[tuple[int, int], tuple[int, int]]
    #: ``(x, y, h)`` of the initial state (``with_start`` checks a new one).
    start: tuple[int, int, int] = (0, 0, 2)

    @property
    def num_states(self) -> int:
        return 4 * self.n * self.m

    @property
    def initial(self) -> tuple[int, int, int]:
        """``(x, y, h)`` of the initial state."""
        return self.start

    @property
    def lengths_repeat(self) -> bool:
        """Whether the road lengths repeat within the grid's longer side (a period shorter than it)."""
        return self.length_period is not None and self.length_period < max(self.n, self.m)

    def with_start(self, x: int, y: int, h: int) -> GridSpec:
        """Return the same grid with its initial state at ``(x, y)``, arrived heading ``h``."""
        for v, top, what in ((x, self.n, "x"), (y, self.m, "y"), (h, 4, "heading")):
            if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v < top:
                raise ModelError(f"grid start {what} {v!r} is outside 0..{top - 1}")
        return replace(self, start=(x, y, h))

    def corner_start(self, k: int) -> GridSpec:
        """Return the grid started at corner ``k`` (0: (0, 0), 1: (n-1, m-1), 2: (n-1, 0), 3: (0, m-1)).

        Each corner's car arrived along the grid's edge, as at the default start (corner 0: it
        came from (1, 0) heading west), so the four starts are the grid's symmetric images.
        """
        n, m = self.n - 1, self.m - 1
        corners = ((0, 0, 2), (n, m, 0), (n, 0, 3), (0, m, 1))  # heading W, E, S, N
        if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k < len(corners):
            raise ModelError(f"grid corner {k!r} is not one of 0..{len(corners) - 1}")
        return self.with_start(*corners[k])

    def index(self, x: int, y: int, h: int) -> int:
        """Return the state index of ``(x, y, h)``."""
        return (y * self.n + x) * 4 + h

    def coords(self, i: int) -> tuple[int, int, int]:
        """Return ``(x, y, h)`` of state index ``i``."""
        cell, h = divmod(i, 4)
        y, x = divmod(cell, self.n)
        return x, y, h

    def name(self, x: int, y: int, h: int) -> str:
        return f"i{x}_{y}{HEADINGS[h]}"

    def road_length(self, x: int, y: int, d: int) -> int:
        """Length of the road leaving ``(x, y)`` in direction ``d`` (horizontal: its row's; vertical: its column's)."""
        return self.row_lengths[y] if d in (0, 2) else self.col_lengths[x]

    @cached_property
    def _lots(self) -> dict[tuple[int, int, int], str]:
        return {(px, py, h): p for px, py, h, p in self.pattern}

    def labels_of(self, x: int, y: int, h: int) -> frozenset[str]:
        """Return L(x, y, h): the lot at the end of the arriving lane, and fa/fb."""
        lot = self._lots.get((x % self.period, y % self.period, h))
        props = {lot} if lot else set()
        if (x, y) == self.forbidden[0]:
            props.add(FORBIDDEN_FROM)
        if (x, y) == self.forbidden[1]:
            props.add(FORBIDDEN_TO)
        return frozenset(props)

    def moves(self, x: int, y: int, h: int) -> Iterator[tuple[int, int, int, int]]:
        """Yield ``(x', y', d, length)`` for each road the car may take from state ``(x, y, h)``."""
        for d in (h, (h + 1) % 4, (h - 1) % 4):  # straight, left, right; never back
            dx, dy = DIRECTIONS[d]
            nx, ny = x + dx, y + dy
            if 0 <= nx < self.n and 0 <= ny < self.m:
                yield nx, ny, d, self.road_length(x, y, d)


def _check_side(value: Any, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ModelError(f"grid {what} {value!r} is not an integer")
    if not 2 <= value <= _MAX_SIDE:
        raise ModelError(f"grid {what} {value} is impossible: it must be between 2 and {_MAX_SIDE}")
    return value


def grid_spec(n: int, m: int | None = None, *, seed: int = 0, density: float | Fraction | str = 0.25,
              lengths: tuple[int, int] = (1, 4), period: int | None = None,
              length_period: int | None = 8) -> GridSpec:
    """Return the validated spec of the ``n × m`` grid (``m`` defaults to ``n``).

    ``density`` is the fraction of arrival states that are lots, in (0, 1]; ``lengths`` the
    inclusive range road lengths are drawn from; ``period`` the lot pattern's period (a power of
    two; by default the smallest one >= 4 that holds at least two lots at this density);
    ``length_period`` the period of the road lengths (a power of two), ``None`` for none.
    """
    n = _check_side(n, "width")
    m = _check_side(n if m is None else m, "height")
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise ModelError(f"grid seed {seed!r} is not an integer")
    try:
        dens = Fraction(str(density)) if isinstance(density, float) else Fraction(density)
    except (ValueError, TypeError, ZeroDivisionError):
        raise ModelError(f"grid density {density!r} is not a number") from None
    if not 0 < dens <= 1:
        raise ModelError(f"grid density {density} is outside (0, 1]")
    lo, hi = _check_lengths(lengths)
    if period is None:
        period = 4
        while round(dens * 4 * period * period) < 2:
            period *= 2
            if period > MAX_PERIOD:
                least = Fraction(3, 2 * 4 * MAX_PERIOD * MAX_PERIOD)  # rounds to 2 lots at the largest period
                raise ModelError(f"grid density {density} is too small: two lots would need a lot pattern of period "
                                 f"above {MAX_PERIOD}; the least density is {float(least):.2g}")
    elif isinstance(period, bool) or not isinstance(period, int) or period < 1 or period & (period - 1):
        raise ModelError(f"grid lot period {period!r} is not a power of two")
    elif period > MAX_PERIOD:
        raise ModelError(f"grid lot period {period} is too large (at most {MAX_PERIOD})")
    if length_period is not None and (isinstance(length_period, bool) or not isinstance(length_period, int)
                                      or length_period < 1 or length_period & (length_period - 1)):
        raise ModelError(f"grid length period {length_period!r} is not a power of two")
    # Slot j is (px, py, h) with j = (py·period + px)·4 + h. Sampling the indices from a range picks
    # the same slots as sampling a list of them, without building the list.
    slots = 4 * period * period
    count = min(slots, max(2, round(dens * slots)))
    chosen = [(j // 4 % period, j // 4 // period, j % 4)
              for j in random.Random(f"grid-lots/{seed}/{period}").sample(range(slots), count)]
    uploads = count // 2
    pattern = tuple(sorted((*s, UPLOAD if k < uploads else GATHER) for k, s in enumerate(chosen)))
    rows = random.Random(f"grid-rows/{seed}")
    cols = random.Random(f"grid-cols/{seed}")
    a = (n // 2 - 1, m // 2)
    return GridSpec(
        n=n, m=m, seed=seed, density=dens, lengths=(lo, hi), period=period, length_period=length_period,
        row_lengths=_draw(rows, lo, hi, m, length_period),
        col_lengths=_draw(cols, lo, hi, n, length_period),
        pattern=pattern, forbidden=(a, (a[0] + 1, a[1])),
    )


def _draw(rng: random.Random, lo: int, hi: int, count: int, period: int | None) -> tuple[int, ...]:
    """Return ``count`` lengths: ``period`` draws repeated, or ``count`` independent draws."""
    drawn = [rng.randint(lo, hi) for _ in range(count if period is None else min(period, count))]
    return tuple(drawn[i % len(drawn)] for i in range(count))


def _check_lengths(lengths: Any) -> tuple[int, int]:
    try:
        lo, hi = lengths
    except (TypeError, ValueError):
        raise ModelError(f"grid lengths {lengths!r} must be a pair (lowest, highest)") from None
    for v in (lo, hi):
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ModelError(f"grid road length {v!r} is not a positive integer")
    if lo > hi:
        raise ModelError(f"grid lengths {lengths!r}: the lowest exceeds the highest")
    return lo, hi


def explicit_system(spec: GridSpec) -> WeightedTS:
    """Return the grid of ``spec`` as an explicit ``WeightedTS`` (all 4·n·m states).

    The same system as ``spec.moves`` and ``spec.labels_of`` state by state, built per
    intersection: its four out-roads (target state and weight) are computed once and shared by
    the four headings, since ``engine="auto"`` builds small grids this way inside the solve.
    """
    weights = {k: Fraction(k) for k in range(spec.lengths[0], spec.lengths[1] + 1)}
    n, m, period, lots = spec.n, spec.m, spec.period, spec._lots
    label_cache: dict[frozenset, frozenset] = {}
    names: list[str] = []
    labels: list[frozenset[str]] = []
    edges: list[tuple[int, int, Fraction]] = []
    pos: list[tuple[float, float] | None] = []
    for y in range(m):
        row_w = weights[spec.row_lengths[y]]
        for x in range(n):
            col_w = weights[spec.col_lengths[x]]
            # road d leaves (x, y) towards (x+dx, y+dy), arriving with heading d (None: off the grid)
            roads: list[tuple[int, Fraction] | None] = []
            for d, (dx, dy) in enumerate(DIRECTIONS):
                nx, ny = x + dx, y + dy
                roads.append(((ny * n + nx) * 4 + d, row_w if d in (0, 2) else col_w)
                             if 0 <= nx < n and 0 <= ny < m else None)
            special = (x, y) in spec.forbidden
            for h in range(4):
                src = (y * n + x) * 4 + h
                names.append(f"i{x}_{y}{HEADINGS[h]}")
                if special:
                    lab = spec.labels_of(x, y, h)
                else:
                    lot = lots.get((x % period, y % period, h))
                    lab = frozenset((lot,)) if lot else frozenset()
                labels.append(label_cache.setdefault(lab, lab))
                dx, dy = DIRECTIONS[h]
                # Drawn on the right-hand lane, a little before the intersection.
                pos.append((x - 0.25 * dx + 0.08 * dy, y - 0.25 * dy - 0.08 * dx))
                out = sorted(r for r in (roads[h], roads[(h + 1) % 4], roads[(h - 1) % 4]) if r is not None)
                edges.extend((src, dst, w) for dst, w in out)
    return WeightedTS(
        names=tuple(names), initial=spec.index(*spec.initial), labels=tuple(labels),
        edges=tuple(edges), pos=tuple(pos),
    )


def grid_system(n: int, m: int | None = None, *, seed: int = 0, density: float | Fraction | str = 0.25,
                lengths: tuple[int, int] = (1, 4), length_period: int | None = 8) -> WeightedTS:
    """Return the ``n × m`` road grid as an explicit ``WeightedTS`` (see the module docstring)."""
    return explicit_system(grid_spec(n, m, seed=seed, density=density, lengths=lengths,
                                     length_period=length_period))


def _index_of(spec: GridSpec, name: str) -> int:
    """Return the index of the grid state called ``name``, read from the name (``KeyError`` if none is)."""
    try:
        xs, rest = name[1:].split("_")
        x, y, h = int(xs), int(rest[:-1]), HEADINGS.index(rest[-1])
    except (ValueError, IndexError):
        raise KeyError(name) from None
    if not (name[0] == "i" and 0 <= x < spec.n and 0 <= y < spec.m) or spec.name(x, y, h) != name:
        raise KeyError(name)
    return spec.index(x, y, h)


class _Lazy(Sequence[Any]):
    """A read-only sequence computed per index (names or labels of a grid too large to list)."""

    def __init__(self, count: int, item: Callable[[int], Any]) -> None:
        self._count, self._item = count, item

    def __len__(self) -> int:
        return self._count

    def __getitem__(self, i: Any) -> Any:
        if isinstance(i, slice):
            return tuple(self._item(k) for k in range(*i.indices(self._count)))
        if not -self._count <= i < self._count:
            raise IndexError(i)
        return self._item(i % self._count)


class GridView:
    """The lookups ``symplan.verify`` makes on a system, answered from a ``GridSpec`` by arithmetic.

    Checking a plan on a 4096×4096 grid must not build its 67 million states: this view has the
    ``WeightedTS`` attributes the checker reads (``names``, ``labels``, ``initial``,
    ``num_states``, ``index``, ``weight``) and computes each answer when asked; a team member
    (``symplan.team.model``) also reads ``successors``, ``propositions`` and ``weight_scale``
    (road lengths are integers: weight = length × 1).
    """

    weight_scale = Fraction(1)

    def __init__(self, spec: GridSpec):
        self.spec = spec
        self.num_states = spec.num_states
        self.initial = spec.index(*spec.initial)
        self.names = _Lazy(spec.num_states, lambda i: spec.name(*spec.coords(i)))
        self.labels = _Lazy(spec.num_states, lambda i: spec.labels_of(*spec.coords(i)))
        self.successors = _Lazy(spec.num_states, self._successors)

    @cached_property
    def propositions(self) -> frozenset[str]:
        """Return the propositions some state carries: the lots' and the forbidden road's."""
        return frozenset(p for *_, p in self.spec.pattern) | {FORBIDDEN_FROM, FORBIDDEN_TO}

    def _successors(self, src: int) -> tuple[tuple[int, Fraction], ...]:
        spec = self.spec
        return tuple(sorted((spec.index(nx, ny, d), Fraction(w)) for nx, ny, d, w in spec.moves(*spec.coords(src))))

    def index(self, name: str) -> int:
        """Return the index of the state called ``name`` (``KeyError`` if there is none)."""
        return _index_of(self.spec, name)

    def weight(self, src: int, dst: int) -> Fraction | None:
        """Return w(src, dst), or ``None`` when there is no such edge."""
        x, y, h = self.spec.coords(src)
        for nx, ny, d, w in self.spec.moves(x, y, h):
            if self.spec.index(nx, ny, d) == dst:
                return Fraction(w)
        return None
