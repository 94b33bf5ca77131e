"""Read and write weighted transition systems as JSON (docs/formats.md, "Weighted transition system").

::

    {"initial": "q0",
     "states": {"q0": {"props": []}, "q1": {"props": ["upload"], "pos": [1.5, 0.0]}},
     "edges": [{"from": "q0", "to": "q1", "weight": 1}, {"from": "q1", "to": "q0", "weight": 2.54}]}

Numbers are read exactly: JSON numbers as decimals (``2.54`` is 127/50), and a weight may also
be a string, ``"2.54"`` or ``"1/3"``. Keys other than those above are rejected (a misspelt
``"prop"`` would otherwise silently drop a label), except ``"comment"``, which is allowed in
any object and ignored. Structure errors are ``FormatError``; a well-formed file that is not a
valid system (unknown state, blocking state, non-positive weight) is ``ModelError``; every
message starts with the file and names the state or edge.
"""

from __future__ import annotations

import functools
import gc
import json
import math
import os
import warnings
from decimal import Decimal
from typing import Any

from .. import numbers
from ..errors import FormatError, ModelError
from ..textfile import read_text
from . import json_fast
from .builder import DuplicateEdgeWarning, SystemBuilder, edge_name
from .ts import WeightedTS

__all__ = ["read_system", "load_system", "system_to_json", "dumps_system", "save_system"]

_TOP_KEYS = ("initial", "states", "edges")
_STATE_KEYS = ("props", "pos")
_EDGE_KEYS = ("from", "to", "weight")
_IGNORED_KEY = "comment"


class _Object(dict):
    """A JSON object given a key more than once: it remembers which (every other object is a plain dict)."""

    def __init__(self, pairs: list[tuple[str, Any]]):
        super().__init__(pairs)
        self.duplicates: list[str] = []
        seen: set[str] = set()
        for key, _ in pairs:
            if key in seen and key not in self.duplicates:
                self.duplicates.append(key)
            seen.add(key)


def _object(pairs: Any) -> dict | None:
    """Return the parsed JSON object ``pairs`` as a dict (an ``_Object`` when a key repeats); None if no object."""
    if type(pairs) is not tuple:
        return None
    obj = dict(pairs)
    return obj if len(obj) == len(pairs) else _Object(list(pairs))


def _duplicates(obj: dict) -> list[str]:
    return obj.duplicates if isinstance(obj, _Object) else []


def _plain(value: Any) -> Any:
    """Return a parsed value with its objects as dicts again (for messages that spell it)."""
    if type(value) is tuple:
        return {k: _plain(v) for k, v in value}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a JSON number")


def _parse(text: str, where: str) -> Any:
    """Parse ``text`` with every object as the tuple of its ``(key, value)`` pairs, in order.

    Objects stay pair tuples (``object_pairs_hook=tuple`` runs in C, no Python call per object),
    so the reader sees repeated keys and reads a state or an edge written in the usual key order
    without building a dict for it. Decimals are parsed once per distinct spelling: a system
    repeats a few weights (and coordinates) thousands of times.
    """
    decimal = functools.lru_cache(maxsize=1 << 16)(Decimal)
    try:
        return json.loads(text, parse_float=decimal, parse_constant=_reject_constant, object_pairs_hook=tuple)
    except json.JSONDecodeError as err:
        raise FormatError(
            f"not JSON: {err.msg} at line {err.lineno}, column {err.colno}", where
        ) from None
    except ValueError as err:  # NaN / Infinity, which Python's json would otherwise accept
        raise FormatError(f"not JSON: {err}", where) from None
    except RecursionError:
        raise FormatError("not JSON that symplan reads: nested too deeply", where) from None


def _check_keys(obj: dict, allowed: tuple[str, ...], what: str, where: str) -> None:
    duplicates = _duplicates(obj)
    if duplicates:
        raise FormatError(f"{what}: key {duplicates[0]!r} is given twice", where)
    unknown = [k for k in obj if k not in allowed and k != _IGNORED_KEY]
    if unknown:
        raise FormatError(
            f"{what}: unknown key {unknown[0]!r} (expected {', '.join(map(repr, allowed))})", where
        )


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, Decimal)) and not isinstance(value, bool)


_WEIGHT_TYPES = frozenset({int, Decimal, str})  # exact types: a bool (an int) takes the slow path and is refused


def read_system(text: str, where: str = "<json>") -> WeightedTS:
    """Return the system described by the JSON ``text``; ``where`` names it in messages (a path)."""
    from ..arguments import require

    require(text, str, "read_system", "text", "JSON text (a str)")
    # Reading makes a few objects per state and edge and no reference cycles; the cyclic
    # collector would traverse the growing heap again and again, half the time of a
    # 100,000-edge file (measured, benchmarks/startup.md). It runs again as soon as we are done.
    collecting = gc.isenabled()
    gc.disable()
    try:
        return _read_system(text, where)
    finally:
        if collecting:
            gc.enable()


def _read_system(text: str, where: str) -> WeightedTS:
    doc = _object(_parse(text, where))
    if doc is None:
        raise FormatError("the top level must be an object with 'initial', 'states' and 'edges'", where)
    _check_keys(doc, _TOP_KEYS, "top level", where)
    for key in _TOP_KEYS:
        if key not in doc:
            raise FormatError(f"missing {key!r}", where)
    initial, states, edges = doc["initial"], doc["states"], doc["edges"]
    if not isinstance(initial, str):
        raise FormatError(f"'initial' must be a state name, not {_show(initial)}", where)
    states_obj = _object(states)
    if states_obj is None:
        raise FormatError("'states' must be an object mapping each state name to its props", where)
    if _duplicates(states_obj):
        raise ModelError(f"{where}: state {_duplicates(states_obj)[0]!r}: duplicate state")
    if not isinstance(edges, list):
        raise FormatError("'edges' must be a list of {\"from\", \"to\", \"weight\"} objects", where)
    ts = json_fast.build(initial, states, edges)  # the usual spelling, fast; else None
    return ts if ts is not None else _read_items(initial, states, edges, where)


def _read_items(initial: str, states: tuple[tuple[str, Any], ...], edges: list[Any], where: str) -> WeightedTS:
    """Read the system item by item: any spelling the format allows, and the first fault named."""
    builder = SystemBuilder()
    try:
        for name, spec in states:
            props, pos = _state(name, spec, where)
            builder.add_state(name, props, pos)
        triples: list[tuple[str, str, Any]] = []
        append = triples.append
        for k, edge in enumerate(edges):
            # The common case in one test: an object written from, to, weight (in that order), the
            # ends strings and the weight a number or text; anything else is looked at closely.
            if (type(edge) is tuple and len(edge) == 3 and edge[0][0] == "from" and edge[1][0] == "to"
                    and edge[2][0] == "weight"):
                src, dst, weight = edge[0][1], edge[1][1], edge[2][1]
                if type(src) is str and type(dst) is str and type(weight) in _WEIGHT_TYPES:
                    append((src, dst, weight))
                    continue
            append(_edge(edge, k, where))
        builder.add_edges(triples)
        builder.set_initial(initial)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", DuplicateEdgeWarning)
            ts = builder.build()
    except ModelError as err:
        raise ModelError(f"{where}: {err}") from None
    for w in caught:  # re-issue with the file's name, so the user knows where to look
        if issubclass(w.category, DuplicateEdgeWarning):
            warnings.warn(DuplicateEdgeWarning(f"{where}: {w.message}"), stacklevel=2)
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return ts


def _state(name: str, spec: Any, where: str) -> tuple[Any, Any]:
    """Return ``(props, pos)`` of the state ``name`` (``pos`` None when absent), or raise ``FormatError``."""
    what = f"state {name!r}"
    if type(spec) is tuple and 1 <= len(spec) <= 2 and spec[0][0] == "props" and (
            len(spec) == 1 or spec[1][0] == "pos"):  # the usual spelling: no dict needed
        props, pos = spec[0][1], spec[1][1] if len(spec) == 2 else None
    else:
        obj = _object(spec)
        if obj is None:
            raise FormatError(f"{what}: expected an object like {{\"props\": [...]}}", where)
        _check_keys(obj, _STATE_KEYS, what, where)
        props, pos = obj.get("props", []), obj.get("pos")
    if not isinstance(props, list) or not all(isinstance(p, str) and p for p in props):
        raise FormatError(f"{what}: props must be a list of proposition names (strings)", where)
    if pos is not None and not (isinstance(pos, list) and len(pos) == 2 and all(map(_is_number, pos))):
        raise FormatError(f"{what}: pos must be two numbers [x, y], not {_show(pos)}", where)
    return props, pos


def _edge(edge: Any, k: int, where: str) -> tuple[str, str, Any]:
    """Return ``edges[k]`` as ``(from, to, weight)`` when it is an edge after all (e.g. with a comment)."""
    what = f"edges[{k}]"
    obj = _object(edge)
    if obj is None:
        raise FormatError(f"{what}: expected an object {{\"from\", \"to\", \"weight\"}}", where)
    _check_keys(obj, _EDGE_KEYS, what, where)
    for key in _EDGE_KEYS:
        if key not in obj:
            raise FormatError(f"{what}: missing {key!r}", where)
    src, dst, weight = obj["from"], obj["to"], obj["weight"]
    for end in (src, dst):
        if not isinstance(end, str):
            raise FormatError(f"{what}: 'from' and 'to' must be state names, not {_show(end)}", where)
    if not (_is_number(weight) or isinstance(weight, str)):
        raise FormatError(f"{edge_name(src, dst)} ({what}): weight {_show(weight)} is not a number", where)
    return src, dst, weight


def _show(value: Any) -> str:
    """Spell a JSON value the way the user wrote it (``true``, ``null``, ``"x"``)."""
    return numbers.dumps(_plain(value))


def load_system(path: str | os.PathLike) -> WeightedTS:
    """Read the system in the JSON file ``path`` (see the module docstring for the format)."""
    from ..arguments import path_like

    path_like(path, "load_system")
    return read_system(read_text(path), os.fspath(path))


def system_to_json(ts: WeightedTS) -> dict[str, Any]:
    """Return ``ts`` as the system JSON of docs/formats.md, weights as exact ``Fraction``s."""
    states: dict[str, Any] = {}
    for i, name in enumerate(ts.names):
        spec: dict[str, Any] = {"props": sorted(ts.labels[i])}
        xy = None if ts.pos is None else ts.pos[i]
        if xy is not None:
            spec["pos"] = list(xy)
        states[name] = spec
    edges = [{"from": ts.names[s], "to": ts.names[d], "weight": w} for s, d, w in ts.edges]
    return {"initial": ts.names[ts.initial], "states": states, "edges": edges}


def dumps_system(ts: WeightedTS) -> str:
    """Return ``ts`` as JSON text: exact numbers, one state or edge per line, same text for the same system."""

    def text(value: Any) -> str:
        return json.dumps(value, ensure_ascii=False)

    def point(xy: tuple[float, float]) -> str:
        x, y = xy  # finite floats are spelt by JSON as by repr, without a call into json
        finite = type(x) is float and type(y) is float and math.isfinite(x) and math.isfinite(y)
        return f"[{x!r}, {y!r}]" if finite else text(list(xy))

    names = [text(n) for n in ts.names]
    # Systems share a few weight objects and label sets: spell each once (weights by identity,
    # as hashing a Fraction per edge would cost more than the spelling).
    weights = {key: numbers.dumps(w) for key, w in {id(w): w for _, _, w in ts.edges}.items()}
    labels = {label: text(sorted(label)) for label in set(ts.labels)}
    states = []
    for i, name in enumerate(names):
        xy = None if ts.pos is None else ts.pos[i]
        where = "" if xy is None else f', "pos": {point(xy)}'
        states.append(f'    {name}: {{"props": {labels[ts.labels[i]]}{where}}}')
    edges = [
        f'    {{"from": {names[s]}, "to": {names[d]}, "weight": {weights[id(w)]}}}' for s, d, w in ts.edges
    ]
    return (
        f'{{\n  "initial": {names[ts.initial]},\n  "states": {{\n'
        + ",\n".join(states)
        + '\n  },\n  "edges": [\n'
        + ",\n".join(edges)
        + "\n  ]\n}\n"
    )


def save_system(ts: WeightedTS, path: str | os.PathLike) -> None:
    """Write ``ts`` to ``path`` as ``dumps_system`` spells it (UTF-8)."""
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(dumps_system(ts))
