"""Say what an encoded system gives the symbolic engine, and encode an explicit ``WeightedTS``.

``SystemEncoding`` is the interface between a transition system and the engine. An encoding
declares its state as named bit-vector *fields*; the engine builds a ``Layout`` holding them
(plus its own Büchi and bookkeeping bits) and then asks the encoding for BDDs over that layout.
An encoding never names BDD variables: it builds predicates from ``layout.cur(field)`` and
``layout.nxt(field)`` (``Vec`` bit vectors: ``eq_const``, ``le_const``/``lt_const``/``ge_const``/
``gt_const``/``in_range``, ``eq``, ``eq_plus(other, k, modulus=None)``), or from sorted index
lists (``layout.set_from_indices``, ``layout.relation_from_pairs``, or ``from_sorted_keys`` over
any bits). ``layout.field_bits(name, "cur" | "nxt")`` gives a field's bit names (most significant
first) for building ``Vec(layout.bdd, bits)`` over a slice of a field. A structured system — a
road grid with coordinates and a heading — thus encodes its moves as arithmetic predicates
without enumerating states, and its BDDs grow with the number of bits, not of states.

What an encoding provides (all BDDs over the ``layout`` it is given):

    fields            tuple of ``Field(name, width)``: the bit vectors of one system state
    num_states        the declared number of system states |Q| (``product_states`` = |Q|·|S|)
    weight_scale      ``Fraction``: system weight = integer weight × scale
    propositions      the propositions some state carries
    bit_order         optional: the system bits ``(field, level)`` top of the order first (default
                      ``None``: all fields interleaved by significance, least significant bits aligned)
    source_placement  optional: ``"interleaved"`` (default) or ``"bottom"``, where the pair search's
                      source bits go (``Layout``'s ``sources``)
    prune_unreachable optional: ``True`` when most declared codes are unreachable, so that the
                      fair-state fixpoints run on the states the system reaches (one forward
                      fixpoint over the system alone) instead of every valid code (default ``False``)
    valid(layout)     the codes that are states (default: all codes)
    silent(layout)    optional: the *silent* states, which are not letters of the run's word — the
                      automaton stays put there and they are never π-states nor accepting (default:
                      none). A system that steps by time units and names only some instants as
                      its states (a team between arrivals) marks the others silent.
    initial(layout)   the initial state(s), over ``cur`` bits
    label(layout, p)  the states where proposition ``p`` holds, over ``cur`` bits (false if none)
    relation(layout)  ``{w: R_w}``: for each distinct positive integer weight ``w`` the edges of
                      that weight, over ``cur`` (source) and ``nxt`` (target) bits
    state_index(values)  the system state index of a state given as ``{field: value}``
    state_name(index)    a name for people

Several relations may hold the same edge with different weights: the least one counts. Edges
into codes outside ``valid`` are dropped. Weights must be positive integers (scale decimals by
their common denominator into ``weight_scale``).

Example — a ring of ``n`` states, one step of weight 1 from ``k`` to ``k + 1 mod n``, ``home``
at 0, encoded arithmetically::

    class Ring(SystemEncoding):
        def __init__(self, n):
            self.n = n
        fields = property(lambda self: (Field("k", bits_for(self.n)),))
        num_states = property(lambda self: self.n)
        propositions = frozenset({"home"})
        def valid(self, layout):
            return layout.cur("k").lt_const(self.n)
        def initial(self, layout):
            return layout.cur("k").eq_const(0)
        def label(self, layout, prop):
            return layout.cur("k").eq_const(0) if prop == "home" else layout.bdd.false
        def relation(self, layout):
            k, k1 = layout.cur("k"), layout.nxt("k")
            return {1: k1.eq_plus(k, 1, modulus=self.n)}
        def state_index(self, values):
            return values["k"]

(``tests/symbolic/test_encoding.py`` holds it against its explicit form.)
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from fractions import Fraction
from typing import Any, Callable, Mapping

from ..errors import ModelError
from ..ltl.syntax import And, Const, Equiv, Formula, Implies, Not, Or, Prop, Xor
from ..systems.ts import WeightedTS
from .layout import Field, Layout, bits_for

__all__ = ["SystemEncoding", "ExplicitEncoding", "formula_bdd"]


class SystemEncoding(ABC):
    """A transition system as the symbolic engine reads it (see the module docstring)."""

    @property
    @abstractmethod
    def fields(self) -> tuple[Field, ...]:
        """Return the bit vectors of one state."""

    @property
    @abstractmethod
    def num_states(self) -> int:
        """Return |Q|, the declared number of states."""

    @property
    def weight_scale(self) -> Fraction:
        """Return the factor turning the integer weights of ``relation`` into system weights."""
        return Fraction(1)

    @property
    @abstractmethod
    def propositions(self) -> frozenset[str]:
        """Return the propositions some state carries."""

    @property
    def bit_order(self) -> tuple[tuple[str, int], ...] | None:
        """Return the system bits as ``(field, level)``, top of the variable order first.

        ``None``: interleave the fields by significance.
        """
        return None

    @property
    def source_placement(self) -> str:
        """Return where the segment-source bits go: ``"interleaved"`` (local segments) or ``"bottom"``.

        (See ``Layout``.)
        """
        return "interleaved"

    @property
    def prune_unreachable(self) -> bool:
        """Tell whether the fair states are searched among the reachable system states only.

        Default ``False``: a system whose codes are (nearly) all reachable pays the forward
        fixpoint for nothing — a road grid needs about 2N images for it.
        """
        return False

    @property
    def components(self) -> int:
        """Return how many independent systems the relation conjoins (a team: its robots; default 1).

        With more than one, the fair states' search toward F saturates the automaton's components
        one at a time (``Product.acceptance_stages``): the rings of one breadth-first search over
        independent systems relate every one's progress through the automaton, and get large. One
        system gains nothing from it and pays an image per component (testbed and road grids:
        0.65–1.1× of the plain search's solve time, measured).
        """
        return 1

    def neighbourhood(self, layout: Layout, radius: int) -> Any:
        """Return a cheap set of states around the initial ones, about ``radius`` steps across, or ``None``.

        The counter procedure looks for fair cycles near the initial states before it looks
        among all of them (``counter.CounterSearch``): any region will do for that — a cycle
        inside it is a cycle of the whole system, and the probe checks that the run reaches it
        — so an encoding that knows its geometry gives one that costs no image to build (a road
        grid: the box of intersections around the start). ``None`` (the default): the states the
        initial ones reach in ``radius`` steps, which cost ``radius`` images of the product. An
        encoding gives a neighbourhood for every radius or for none, and a larger radius's holds
        the smaller's: a probe warm-starts the smaller regions from a larger one's answer.
        """
        return None

    def valid(self, layout: Layout) -> Any:
        """Return the codes that are states (default: every code of the fields)."""
        return layout.bdd.true

    def silent(self, layout: Layout) -> Any:
        """Return the silent states over ``cur`` bits (default: none; see the module docstring)."""
        return layout.bdd.false

    @abstractmethod
    def initial(self, layout: Layout) -> Any:
        """Return the initial state(s) over ``cur`` bits."""

    @abstractmethod
    def label(self, layout: Layout, prop: str) -> Any:
        """Return the states labelled ``prop`` over ``cur`` bits (false when none is)."""

    @abstractmethod
    def relation(self, layout: Layout) -> Mapping[int, Any]:
        """Return ``{weight: edges of that weight}`` over ``cur`` and ``nxt`` bits; weights are positive ints."""

    @abstractmethod
    def state_index(self, values: Mapping[str, int]) -> int:
        """Return the system state index of the state with these field values."""

    def state_name(self, index: int) -> str:
        """Return a name of state ``index`` for people."""
        return str(index)


class ExplicitEncoding(SystemEncoding):
    """Encode a ``WeightedTS`` by binary state code: one field ``q``, sets built from sorted lists.

    ``numbering="bfs"`` (default) gives the states their codes in breadth-first order from the
    initial state over the undirected edges, so that neighbours get near codes, sharing their
    high bits: a road map listed in any order then has a relation BDD about half as large and
    images ~5× cheaper (3000-state geometric graph, benchmarks/symbolic.md); a graph without
    locality (uniform random) is neither helped nor hurt. ``"given"`` keeps the system's indices.

    ``source_placement`` is ``"bottom"`` when the codes show no locality — at least
    ``LOCAL_MIN_STATES`` states and a mean code distance across an edge of at least
    ``LOCAL_MAX_SPREAD`` × |Q| (measured: ≤ 0.02 for road maps numbered breadth-first, ≈ 0.25 for
    uniform random graphs, ≈ 0.33 for shuffled codes) — else ``"interleaved"``.
    """

    NUMBERINGS = ("bfs", "given")
    LOCAL_MIN_STATES, LOCAL_MAX_SPREAD = 2000, 0.1

    def __init__(self, ts: WeightedTS, numbering: str = "bfs"):
        if numbering not in self.NUMBERINGS:
            raise ValueError(f"unknown numbering {numbering!r}; choose one of {', '.join(self.NUMBERINGS)}")
        self.ts = ts
        self.numbering = numbering
        #: ``state[c]`` is the system state of code ``c``; ``code[i]`` the code of state ``i``.
        self.state = _bfs_order(ts) if numbering == "bfs" else list(range(ts.num_states))
        self.code = [0] * ts.num_states
        for c, i in enumerate(self.state):
            self.code[i] = c
        ints, self._scale = ts.integer_weights
        code = self.code
        self._by_weight: dict[int, list[tuple[int, int]]] = {}
        spread = 0
        for (src, dst, _), w in zip(ts.edges, ints):
            self._by_weight.setdefault(w, []).append((code[src], code[dst]))
            spread += abs(code[src] - code[dst])
        n = ts.num_states
        local = n < self.LOCAL_MIN_STATES or spread < self.LOCAL_MAX_SPREAD * n * max(1, len(ts.edges))
        self._sources = "interleaved" if local else "bottom"

    @property
    def source_placement(self) -> str:
        return self._sources

    @property
    def fields(self) -> tuple[Field, ...]:
        return (Field("q", bits_for(self.ts.num_states)),)

    @property
    def num_states(self) -> int:
        return self.ts.num_states

    @property
    def weight_scale(self) -> Fraction:
        return self._scale

    @property
    def propositions(self) -> frozenset[str]:
        return self.ts.propositions

    def valid(self, layout: Layout) -> Any:
        return layout.cur("q").lt_const(self.ts.num_states)

    def initial(self, layout: Layout) -> Any:
        return layout.cur("q").eq_const(self.code[self.ts.initial])

    def label(self, layout: Layout, prop: str) -> Any:
        return layout.set_from_indices("q", (self.code[i] for i, lab in enumerate(self.ts.labels) if prop in lab))

    def relation(self, layout: Layout) -> dict[int, Any]:
        return {w: layout.relation_from_pairs("q", pairs) for w, pairs in sorted(self._by_weight.items())}

    def state_index(self, values: Mapping[str, int]) -> int:
        return self.state[values["q"]]

    def state_name(self, index: int) -> str:
        return self.ts.names[index]


def _bfs_order(ts: WeightedTS) -> list[int]:
    """Return the states in breadth-first order over undirected edges.

    From the initial state, then from each state not yet seen.
    """
    n = ts.num_states
    neighbours: list[list[int]] = [[] for _ in range(n)]
    for a, b, _ in ts.edges:
        if a != b:
            neighbours[a].append(b)
            neighbours[b].append(a)
    seen = [False] * n
    order: list[int] = []
    for root in [ts.initial] + list(range(n)):
        if seen[root]:
            continue
        seen[root] = True
        order.append(root)
        k = len(order) - 1
        while k < len(order):
            for v in neighbours[order[k]]:
                if not seen[v]:
                    seen[v] = True
                    order.append(v)
            k += 1
    return order


def formula_bdd(bdd: Any, f: Formula, label: Callable[[str], Any]) -> Any:
    """Return the BDD of the propositional formula ``f``, each proposition replaced by ``label(name)``."""
    if isinstance(f, Const):
        return bdd.true if f.value else bdd.false
    if isinstance(f, Prop):
        return label(f.name)
    if isinstance(f, Not):
        return ~formula_bdd(bdd, f.arg, label)
    if isinstance(f, And):
        r = bdd.true
        for a in f.args:
            r &= formula_bdd(bdd, a, label)
        return r
    if isinstance(f, Or):
        r = bdd.false
        for a in f.args:
            r |= formula_bdd(bdd, a, label)
        return r
    if isinstance(f, (Xor, Implies, Equiv)):
        a, b = formula_bdd(bdd, f.left, label), formula_bdd(bdd, f.right, label)
        if isinstance(f, Xor):
            return ~a.equiv(b)
        if isinstance(f, Implies):
            return ~a | b
        return a.equiv(b)
    raise ModelError(f"a propositional formula is required here, not the temporal {type(f).__name__}")
