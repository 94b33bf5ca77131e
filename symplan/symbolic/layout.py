"""Own the BDD variable layout: which bits exist, their names and their order.

Every other module of the symbolic engine asks this one for variables; none of them spells a
bit name. A state of the product is a tuple of unsigned integers, one per *field*: the
system's fields (declared by its ``SystemEncoding``, e.g. ``q`` for an explicit system or
``x, y, h`` for a road grid) followed by the Büchi field. Each field bit exists in three
copies that sit next to each other in the variable order:

    cur   the state now                       ``x3``
    nxt   the state after one step (primed)   ``x3'``
    src   the start of a segment (pair search) ``x3^``

Order, top to bottom: the system fields interleaved by bit significance (aligned at the least
significant bit, most significant first), then the Büchi bits, then the one "F seen" flag bit
(the ``src`` copies may instead all go below the flag: ``Layout``'s ``sources``).
Interleaving each bit with its primed copy keeps relations small (a 2^20-state grid relation
grew from ~160 nodes to ~3 million without it); interleaving x with y helps grids 13–24×
(both measured).

The ``counter`` decision procedure adds, on demand, a *cost counter* (``Layout.counter``): bits
``_k0, _k0', _k1, …`` declared below everything else, each beside its primed copy, as many as the
largest threshold probed needs (declared bits are never removed, so later probes reuse them).

A field's bits as a bit vector (``Layout.cur(name)``) is a ``Vec``; its arithmetic lives in
``bitvec``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, Mapping, Sequence

from .bitvec import Vec, bits_for, from_sorted_keys, interleave

__all__ = ["Field", "Layout", "Vec", "BUCHI", "SOURCE_PLACEMENTS", "bits_for", "from_sorted_keys"]

#: name of the automaton's field; system field names must not start with an underscore.
BUCHI = "_buchi"
_FLAG = "_flag"
_COPIES = ("cur", "nxt", "src")
_SUFFIX = {"cur": "", "nxt": "'", "src": "^"}
#: where the ``src`` copies sit in the order (``Layout``'s ``sources``).
SOURCE_PLACEMENTS = ("interleaved", "bottom")


@dataclass(frozen=True)
class Field:
    """A named unsigned bit vector of a state: ``width`` bits, values ``0 .. 2**width - 1``."""

    name: str
    width: int


class Layout:
    """Declare and name every variable of one symbolic problem, in the order described above.

    Parameters
    ----------
    bdd : the manager (``dd.cudd.BDD`` or ``dd.autoref.BDD``); variables are declared here.
    fields : the system's fields, in the order the encoding lists them.
    buchi_states : number of automaton states (0: no Büchi field).
    bit_order : optionally, every system bit as ``(field, level)`` (level 0 = least significant),
        top of the order first, instead of the interleaving by significance; e.g. a grid's
        heading above its coordinates. Each bit keeps its primed (and source) copy beside it.
    sources : ``"interleaved"`` (default) puts each source bit beside its state bit: segments
        that end near their start (grids, road maps numbered breadth-first) keep the pair table
        small. ``"bottom"`` puts all source bits below everything else, so the pair table is, for
        each state, the set of sources that reached it: measured 2–3.6× faster pair searches on
        random graphs, whose segments end anywhere, and 1.3–10× slower ones on local systems.
    """

    def __init__(self, bdd: Any, fields: Sequence[Field], buchi_states: int,
                 bit_order: Sequence[tuple[str, int]] | None = None, sources: str = "interleaved"):
        self.bdd = bdd
        for f in fields:
            if not f.name or f.name.startswith("_") or not f.name.isidentifier():
                raise ValueError(f"field name {f.name!r}: use an identifier that does not start with '_'")
            if f.width < 1:
                raise ValueError(f"field {f.name!r}: width must be at least 1")
        if len({f.name for f in fields}) != len(fields):
            raise ValueError("two fields share a name")
        self.system_fields = tuple(fields)
        buchi = (Field(BUCHI, bits_for(buchi_states)),) if buchi_states else ()
        self.fields = self.system_fields + buchi
        self._width = {f.name: f.width for f in self.fields}
        order: list[str] = []
        if bit_order is None:
            top = max(f.width for f in self.system_fields)
            bit_order = [(f.name, level) for level in reversed(range(top)) for f in self.system_fields
                         if level < f.width]
        wanted = {(f.name, level) for f in self.system_fields for level in range(f.width)}
        if len(bit_order) != len(wanted) or set(bit_order) != wanted:
            raise ValueError("bit_order must list every (field, level) of the system's fields exactly once")
        if sources not in SOURCE_PLACEMENTS:
            raise ValueError(f"unknown source placement {sources!r}; choose one of {', '.join(SOURCE_PLACEMENTS)}")
        self.sources = sources
        beside = _COPIES if sources == "interleaved" else ("cur", "nxt")
        bits = list(bit_order) + [(f.name, level) for f in buchi for level in reversed(range(f.width))]
        for name, level in bits:
            order += [self.bit(name, level, c) for c in beside]
        order.append(_FLAG)
        if sources == "bottom":
            order += [self.bit(name, level, "src") for name, level in bits]
        bdd.declare(*order)
        self.order = tuple(order)
        self._counter: list[tuple[str, str]] = []  # (cur, nxt) names of the cost counter's bits, low first
        # every field's bit names per copy, computed once: the witness builds a cube per state
        self._bits = {(f.name, c): tuple(self.bit(f.name, level, c) for level in reversed(range(f.width)))
                      for f in self.fields for c in _COPIES}
        self._flat = {c: [(b, i, f.width - 1 - j) for i, f in enumerate(self.fields)
                          for j, b in enumerate(self.field_bits(f.name, c))] for c in _COPIES}
        self.flag = _FLAG
        self.vars = {c: tuple(self.field_bits(f.name, c) for f in self.fields) for c in _COPIES}
        self.cur_vars = self._all("cur")
        self.nxt_vars = self._all("nxt")
        self.src_vars = self._all("src")
        self.system_cur_vars = tuple(b for f in self.system_fields for b in self.field_bits(f.name, "cur"))
        self.cur_to_nxt = dict(zip(self.cur_vars, self.nxt_vars))
        self.nxt_to_cur = dict(zip(self.nxt_vars, self.cur_vars))
        self.cur_to_src = dict(zip(self.cur_vars, self.src_vars))
        self.src_to_cur = dict(zip(self.src_vars, self.cur_vars))

    def counter(self, width: int) -> tuple[Vec, Vec]:
        """Return the cost counter (current, next) as bit vectors of at least ``width`` bits, declaring new ones.

        The counter is as wide as the widest one asked for so far: a set built over a narrower one
        leaves the new (more significant) bits free, so callers bound the counter from above.
        """
        have = len(self._counter)
        if width > have:
            new = [(f"_k{level}", f"_k{level}'") for level in range(have, width)]
            self.bdd.declare(*[b for pair in new for b in pair])
            self._counter += new
        bits = self._counter[::-1]  # most significant first
        return Vec(self.bdd, [c for c, _ in bits]), Vec(self.bdd, [n for _, n in bits])

    def _all(self, copy: str) -> tuple[str, ...]:
        return tuple(b for f in self.fields for b in self.field_bits(f.name, copy))

    @staticmethod
    def bit(field: str, level: int, copy: str = "cur") -> str:
        """Return the variable name of bit ``level`` (0 = least significant) of ``field``'s ``copy``."""
        return f"{field}{level}{_SUFFIX[copy]}"

    def field_bits(self, name: str, copy: str = "cur") -> tuple[str, ...]:
        """Return the variable names of a field, most significant bit first."""
        return self._bits[name, copy]

    def width(self, name: str) -> int:
        """Return the number of bits of field ``name``."""
        return self._width[name]

    @property
    def state_bits(self) -> int:
        """Return the number of ``cur`` bits of a product state (the ``nvars`` for counting)."""
        return len(self.cur_vars)

    def cur(self, name: str) -> Vec:
        """Return field ``name`` of the current state as a bit vector."""
        return Vec(self.bdd, self.field_bits(name, "cur"))

    def nxt(self, name: str) -> Vec:
        """Return field ``name`` of the next (primed) state as a bit vector."""
        return Vec(self.bdd, self.field_bits(name, "nxt"))

    def src(self, name: str) -> Vec:
        """Return field ``name`` of a segment's start state as a bit vector."""
        return Vec(self.bdd, self.field_bits(name, "src"))

    # -- concrete states ------------------------------------------------------------------
    def cube(self, values: Sequence[int], copy: str = "cur") -> Any:
        """Return the BDD of the one state whose field values are ``values`` (in ``fields`` order)."""
        if len(values) != len(self.fields):
            raise ValueError(f"a state has {len(self.fields)} fields, not {len(values)}")
        # one flat list of (bit, field, shift) per copy: the witness builds a cube per state
        return self.bdd.cube({b: bool((values[i] >> k) & 1) for b, i, k in self._flat[copy]})

    def decode(self, assignment: Mapping[str, bool], copy: str = "cur") -> tuple[int, ...]:
        """Return the field values of a state from a (full) assignment of its ``copy`` bits."""
        out = [0] * len(self.fields)
        for b, i, k in self._flat[copy]:
            if assignment[b]:
                out[i] |= 1 << k
        return tuple(out)

    def system_values(self, state: tuple[int, ...]) -> dict[str, int]:
        """Return the system fields of a product state as ``{field name: value}``."""
        return {f.name: v for f, v in zip(self.system_fields, state)}

    def buchi_value(self, state: tuple[int, ...]) -> int:
        """Return the automaton state of a product state."""
        return state[len(self.system_fields)]

    def set_from_indices(self, name: str, indices: Iterable[int], copy: str = "cur") -> Any:
        """Return the set ``{name == i : i in indices}`` over one field, by recursion on bits."""
        keys = sorted(set(indices))
        return from_sorted_keys(self.bdd, self.field_bits(name, copy), keys)

    def relation_from_pairs(self, name: str, pairs: Iterable[tuple[int, int]]) -> Any:
        """Return the relation ``{(name == a, name' == b)}`` over one field, by recursion on interleaved bits."""
        w = self._width[name]
        bits: list[str] = []
        for cb, nb in zip(self.field_bits(name, "cur"), self.field_bits(name, "nxt")):
            bits += [cb, nb]
        keys = sorted({interleave(a, b, w) for a, b in pairs})
        return from_sorted_keys(self.bdd, bits, keys)
