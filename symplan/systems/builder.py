"""Build a ``WeightedTS`` state by state and edge by edge; the one place systems are validated.

Every way into a system — the JSON reader, networkx graphs, road networks, Python scripts —
goes through ``SystemBuilder.build``, which orders the edges, merges parallel edges (keeping
the cheapest, with a ``DuplicateEdgeWarning``) and rejects what is not a valid model with a
message naming the offending state or edge.
"""

from __future__ import annotations

import operator
import warnings
from decimal import Decimal
from fractions import Fraction
from typing import Any
from collections.abc import Iterable

from ..errors import ModelError
from ..numbers import decimal_text, to_fraction
from .ts import WeightedTS

__all__ = ["SystemBuilder", "DuplicateEdgeWarning"]


class DuplicateEdgeWarning(UserWarning):
    """Two or more edges join the same pair of states; the smallest weight was kept."""


def _number_text(value: Fraction) -> str:
    return decimal_text(value) or f"{value.numerator}/{value.denominator}"


def edge_name(src: str, dst: str) -> str:
    """Return how messages name the edge ``src -> dst``."""
    return f"edge {src!r} -> {dst!r}"


class SystemBuilder:
    """Collect states and edges, then ``build()`` a validated ``WeightedTS``.

    States get indices in the order they are added. Edges may name states added later;
    they are checked when the system is built.

    >>> b = SystemBuilder()
    >>> b.add_state("q0"); b.add_state("q1", props=["upload"])
    >>> b.add_edge("q0", "q1", "2.54"); b.add_edge("q1", "q0", 1)
    >>> b.set_initial("q0")
    >>> b.build().edges[0][2]
    Fraction(127, 50)
    """

    def __init__(self) -> None:
        self._names: list[str] = []
        self._index: dict[str, int] = {}
        self._labels: list[frozenset[str]] = []
        self._pos: list[tuple[float, float] | None] = []
        self._edges: list[tuple[str, str, Fraction]] = []
        self._initial: str | None = None
        self._weights: dict[tuple[type, Any], Fraction] = {}

    # -- collecting ------------------------------------------------------------------------
    def add_state(self, name: str, props: Iterable[str] = (), pos: Any = None) -> None:
        """Add the state ``name`` labelled with ``props``, optionally at ``pos = (x, y)``."""
        if not isinstance(name, str) or not name:
            raise ModelError(f"state {name!r}: a state name must be a non-empty string")
        if name in self._index:
            raise ModelError(f"state {name!r}: duplicate state")
        if isinstance(props, str):
            raise ModelError(
                f"state {name!r}: props must be a collection of proposition names, not the string {props!r}"
            )
        labels = []
        for p in props:
            if not isinstance(p, str) or not p:
                raise ModelError(f"state {name!r}: proposition {p!r} is not a non-empty string")
            labels.append(p)
        self._index[name] = len(self._names)
        self._names.append(name)
        self._labels.append(frozenset(labels))
        self._pos.append(None if pos is None else _position(name, pos))

    def add_edge(self, src: str, dst: str, weight: Any) -> None:
        """Add the edge ``src -> dst``; ``weight`` is an int, Fraction, Decimal, float or text "2.54", "1/3".

        A float is read as the decimal it prints as (``0.1`` is 1/10).
        """
        # Systems reuse few distinct weights: read each once. (bool is excluded from the cache
        # because True == 1 would find 1's entry.)
        key = (type(weight), weight) if not isinstance(weight, bool) else None
        w = self._weights.get(key) if key is not None else None
        if w is None:
            try:
                w = to_fraction(weight)
            except TypeError:
                raise ModelError(f"{edge_name(src, dst)}: weight {weight!r} is not a number") from None
            except ValueError as err:  # the reason names the value: not a number, out of range, ...
                raise ModelError(f"{edge_name(src, dst)}: weight {err}") from None
            if w <= 0:
                raise ModelError(f"{edge_name(src, dst)}: weight {_number_text(w)} is not positive")
            if key is not None:
                self._weights[key] = w
        self._edges.append((src, dst, w))

    def add_edges(self, edges: Iterable[tuple[str, str, Any]]) -> None:
        """Add each ``(src, dst, weight)`` as ``add_edge`` does (one call for a file's worth of edges)."""
        cache, append = self._weights, self._edges.append
        for src, dst, weight in edges:
            # The weight seen before, of the same type (bool never: True == 1), is read once.
            w = cache.get((type(weight), weight)) if type(weight) is not bool else None
            if w is None:
                self.add_edge(src, dst, weight)
            else:
                append((src, dst, w))

    def set_initial(self, name: str) -> None:
        """Make ``name`` the initial state q0."""
        self._initial = name

    # -- building --------------------------------------------------------------------------
    def build(self) -> WeightedTS:
        """Return the validated system: edges sorted, parallel edges merged to the cheapest."""
        if not self._names:
            raise ModelError("the system has no states")
        if self._initial is None:
            raise ModelError("no initial state is given")
        if self._initial not in self._index:
            raise ModelError(f"initial state {self._initial!r} is not a state of the system")
        index = self._index
        try:
            edges = [(index[src], index[dst], w) for src, dst, w in self._edges]
        except KeyError:
            for src, dst, _w in self._edges:
                for end, role in ((src, "source"), (dst, "target")):
                    if end not in index:
                        raise ModelError(f"{edge_name(src, dst)}: unknown {role} state {end!r}") from None
            raise
        # Files list their edges sorted and once each (dumps_system does): then there is nothing
        # to merge or sort, and one pass over the pair codes shows it.
        n = len(self._names)
        codes = [i * n + j for i, j, _w in edges]
        given: dict[tuple[int, int], list[Fraction]] = {}  # only the pairs given more than once
        if not all(map(operator.lt, codes, codes[1:])):
            # (src, dst) -> the edge with the cheapest weight; sorting the edges themselves is the
            # system's order (the pairs are unique, so weights are never compared).
            cheapest: dict[tuple[int, int], tuple[int, int, Fraction]] = {}
            for edge in edges:
                key = edge[:2]
                old = cheapest.get(key)
                if old is None:
                    cheapest[key] = edge
                    continue
                given.setdefault(key, [old[2]]).append(edge[2])
                if edge[2] < old[2]:
                    cheapest[key] = edge
            edges = sorted(cheapest.values())
        out = self._names
        for (i, j), weights in given.items():
            warnings.warn(
                DuplicateEdgeWarning(
                    f"{edge_name(out[i], out[j])} is given {len(weights)} times "
                    f"(weights {', '.join(map(_number_text, weights))}); "
                    f"keeping the smallest, {_number_text(min(weights))}"
                ),
                stacklevel=2,
            )
        has_out = {i for i, _j, _w in edges}
        if len(has_out) < n:
            name = next(name for i, name in enumerate(out) if i not in has_out)
            raise ModelError(f"state {name!r} has no outgoing edge (the system must be non-blocking)")
        pos = tuple(self._pos) if any(p is not None for p in self._pos) else None
        return WeightedTS(
            names=tuple(self._names),
            initial=self._index[self._initial],
            labels=tuple(self._labels),
            edges=tuple(edges),
            pos=pos,
        )


def _position(name: str, pos: Any) -> tuple[float, float]:
    """Return ``pos`` as ``(x, y)`` floats (positions are for pictures; exactness is not needed)."""
    try:
        x, y = pos
        xy = (_coordinate(x), _coordinate(y))
    except (TypeError, ValueError, OverflowError):  # OverflowError: an integer beyond any float
        raise ModelError(f"state {name!r}: pos {pos!r} is not two numbers [x, y]") from None
    return xy


def _coordinate(value: Any) -> float:
    if isinstance(value, bool):
        raise TypeError("a boolean is not a coordinate")
    if isinstance(value, (int, float, Decimal, Fraction)):
        xy = float(value)
        if xy != xy or xy in (float("inf"), float("-inf")):
            raise ValueError("not a finite coordinate")
        return xy
    return float(to_fraction(value))
