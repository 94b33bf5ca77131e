"""The JSON reader's fast path: a system in the usual spelling, read in one pass per list.

``read_system`` parses a file with every object as the tuple of its ``(key, value)`` pairs. When
every state is ``{"props": [...], "pos": [x, y]}`` (``pos`` optional) and every edge is
``{"from", "to", "weight"}``, keys in that order (as ``dumps_system`` writes them), ``build``
reads the states in one loop and the edges in another, calling no Python function per item:
each distinct label list, coordinate and weight is checked and converted once, then looked up. Anything else — a
fault, a comment, another key order, parallel edges — makes ``build`` return ``None``, and the
reader walks the file item by item, which finds the first fault and names its place; so this
path accepts only what that walk accepts, builds the same system, and decides nothing but the
time. (One loop beats several passes of ``zip``/``map`` here: at 10^5 items and more, every
pass over objects scattered through the parsed document pays its cache misses again.)
"""

from __future__ import annotations

import math
from decimal import Decimal
from fractions import Fraction
from typing import Any

from ..errors import ModelError
from ..numbers import to_fraction
from .ts import WeightedTS

__all__ = ["build"]

_NUMBER_TYPES = (int, Decimal)  # exact types: a JSON true/false (bool) is not a number here
_WEIGHT_TYPES = (int, Decimal, str)

Edge = tuple[int, int, Fraction]


class _Unusual(Exception):
    """The file is not in the usual spelling, or has a fault: the careful reader takes over."""


def build(initial: Any, states: tuple[tuple[str, Any], ...], edges: list[Any]) -> WeightedTS | None:
    """Return the system of a parsed file in the usual spelling, or ``None`` to have it read item by item.

    ``states`` is the pair tuple of the ``"states"`` object (its names already known to be
    distinct), ``edges`` the ``"edges"`` list; ``initial`` is the ``"initial"`` value.
    """
    names = tuple([name for name, _ in states])
    index = dict(zip(names, range(len(names))))
    if not edges or "" in index or type(initial) is not str or initial not in index:
        return None
    try:
        labels, pos = _states(states)
        triples = _edges(edges, index)
    except (_Unusual, ValueError, TypeError, KeyError, ArithmeticError):
        # ValueError: an object with other keys does not unpack; KeyError: an unknown state;
        # TypeError: a value of the wrong kind; ArithmeticError: a number beyond any float
        return None
    # WeightedTS checks what is left: edges sorted and unique, every state with an outgoing one.
    try:
        return WeightedTS(names=names, initial=index[initial], labels=labels, edges=tuple(triples), pos=pos)
    except ModelError:
        pass
    # Edges in another order. Sorted, parallel edges would be side by side, and WeightedTS
    # refuses them too: the careful reader keeps the cheapest and warns.
    triples.sort()
    try:
        return WeightedTS(names=names, initial=index[initial], labels=labels, edges=tuple(triples), pos=pos)
    except ModelError:
        return None  # parallel edges, or a state with no outgoing edge


def _states(states: tuple[tuple[str, Any], ...]) -> tuple[tuple[frozenset[str], ...], Any]:
    """Return ``(labels, pos)`` of the states in file order; ``pos`` None when no state has one."""
    label_of: dict[tuple[Any, ...], frozenset[str]] = {}
    as_float: dict[int, float] = {}  # by identity: the parser gives each spelling one object
    labels: list[frozenset[str]] = []
    points: list[tuple[float, float] | None] = []
    for _, spec in states:
        if type(spec) is not tuple or not 1 <= len(spec) <= 2:
            raise _Unusual
        key, props = spec[0]
        if key != "props" or type(props) is not list:
            raise _Unusual
        spelled = tuple(props)
        label = label_of.get(spelled)
        if label is None:
            if not all(type(p) is str and p for p in spelled):
                raise _Unusual
            label_of[spelled] = label = frozenset(spelled)
        labels.append(label)
        if len(spec) == 1:
            points.append(None)
            continue
        key, xy = spec[1]
        if key != "pos" or type(xy) is not list:
            raise _Unusual
        x, y = xy
        fx, fy = as_float.get(id(x)), as_float.get(id(y))
        if fx is None:
            as_float[id(x)] = fx = _coordinate(x)
        if fy is None:
            as_float[id(y)] = fy = _coordinate(y)
        points.append((fx, fy))
    return tuple(labels), tuple(points) if any(p is not None for p in points) else None


def _coordinate(value: Any) -> float:
    # Identity, not equality, keys the coordinates: 0 and -0.0 are equal values, different floats.
    if type(value) not in _NUMBER_TYPES:
        raise _Unusual
    xy = float(value)
    if not math.isfinite(xy):
        raise _Unusual
    return xy


def _edges(edges: list[Any], index: dict[str, int]) -> list[Edge]:
    """Return the edges as ``(src, dst, weight)`` in file order, weights exact and positive."""
    exact: dict[Any, Fraction] = {}  # equal values (1, 1.0) are equal Fractions: one conversion
    triples: list[Edge] = []
    append = triples.append
    for edge in edges:
        if type(edge) is not tuple:
            raise _Unusual
        (key_from, src), (key_to, dst), (key_weight, weight) = edge
        if key_from != "from" or key_to != "to" or key_weight != "weight" or type(weight) not in _WEIGHT_TYPES:
            raise _Unusual  # (the type test first keeps a JSON true from finding the entry of 1)
        w = exact.get(weight)
        if w is None:
            exact[weight] = w = to_fraction(weight)
            if w <= 0:
                raise _Unusual
        append((index[src], index[dst], w))
    return triples
