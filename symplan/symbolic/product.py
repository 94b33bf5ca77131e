"""Build the symbolic product P = T × B (paper, Def. 4.1) as one relation per integer weight.

(q, s) → (q', s') iff q → q' in T and s –L(q)→ s' in B (the automaton reads the *source*
label); initial states {q0} × S0; accepting Q × F; S_π = {(q, s) : π(L(q))}. At a state the
encoding calls *silent* (a team between arrivals) the automaton reads nothing and stays,
s' = s, and such a state is neither accepting nor in S_π: it is not a letter of the word, only
time passing between two letters. Keeping one
relation per distinct weight (a partitioned relation) lets cost-layered searches step by an
exact weight; ``step`` is their union, for the unit-step fixpoints.
"""

from __future__ import annotations

from typing import Any

from ..automata.buchi import Buchi
from ..ltl.syntax import Formula, is_propositional
from ..errors import ModelError
from ..automata.components import sccs
from .automaton import BuchiEncoding
from .encoding import SystemEncoding, formula_bdd
from .fixpoints import reachable
from .layout import BUCHI, Layout
from .manager import Manager

__all__ = ["Product", "acceptance_stages", "ARRIVAL_SPLIT_NODES"]

#: the arrival sets' nodes, at most this many times the union's, for the one-image split (``Product.arrival_weights``)
ARRIVAL_SPLIT_NODES = 2


class Product:
    """The product's sets (over ``cur`` bits) and relations (over ``cur`` and ``nxt`` bits)."""

    def __init__(self, mgr: Manager, layout: Layout, system: SystemEncoding, automaton: Buchi, pi: Formula):
        if not is_propositional(pi):
            raise ModelError(f"the optimizing proposition must be propositional, not {pi}")
        self.mgr = mgr
        self.layout = layout
        self.system = system
        bdd = mgr.bdd
        labels: dict[str, Any] = {}

        def label(prop: str) -> Any:
            u = labels.get(prop)
            if u is None:
                u = labels[prop] = system.label(layout, prop) if prop in system.propositions else bdd.false
            return u

        buchi = BuchiEncoding(automaton, layout, label)
        valid = system.valid(layout) & buchi.valid
        valid_nxt = mgr.let(layout.cur_to_nxt, valid)
        silent = system.silent(layout)
        delta = buchi.delta
        if silent != bdd.false:
            delta = (delta & ~silent) | (silent & layout.nxt(BUCHI).eq(layout.cur(BUCHI)))
        #: the silent states (over the system's ``cur`` bits; false for most systems)
        self.silent = silent
        frame = delta & valid & valid_nxt
        parts = {}
        for w, edges in sorted(system.relation(layout).items()):
            if not isinstance(w, int) or w <= 0:
                raise ModelError(f"the encoding's relation has weight {w!r}: weights must be positive integers")
            r = edges & frame
            if r != bdd.false:
                parts[w] = r
        #: ``{w: R_w}`` in increasing weight.
        self.parts: dict[int, Any] = parts
        self.weights = tuple(parts)
        step = bdd.false
        for r in parts.values():
            step |= r
        self.step = step
        #: the valid product states (the codes that name a state); the fixpoints run inside them.
        self.valid = valid
        self.initial = system.initial(layout) & buchi.initial & valid
        self.accepting = buchi.accepting & valid & ~silent
        #: the automaton's states grouped for the fair states' search toward F (``acceptance_stages``),
        #: for a system of independent components (``SystemEncoding.components``); else none
        self.acceptance_stages = acceptance_stages(automaton, layout) if system.components > 1 else ()
        self.pi = formula_bdd(bdd, pi, label) & valid & ~silent
        #: nodes of the per-weight partitions, shared nodes once: what the cost-layered searches image
        #: (but the forward ones where the arrival state decides the weight: ``arrival_weights``)
        self.relation_nodes = mgr.shared_nodes(parts.values())
        #: nodes of their union ``step``: what the unit-step fixpoints (fair states, reachability)
        #: image, and the forward cost-layered searches where ``arrival_weights`` splits their images
        self.step_nodes = len(step)
        #: the partitions' nodes one by one (a node shared by two weights counts twice)
        self.partition_nodes = sum(len(r) for r in parts.values())
        self._cubes: dict[tuple[tuple[int, ...], str], Any] = {}
        self._arrival_weights: dict[int, Any] | None = None
        self._arrivals_asked = False

    @property
    def arrival_weights(self) -> dict[int, Any] | None:
        """Return ``{w: the states (over nxt bits) the edges of weight w lead into}``, or ``None``.

        Not ``None`` when every edge's weight is decided by the state it leads into: the sets are
        then pairwise disjoint (and conversely: an edge of weight u into a state of T_w, w ≠ u,
        would put that state in both), so R_w = step ∧ T_w, and a forward cost-layered search
        images a set once through ``step`` and splits the image by T_w instead of imaging it
        once per weight (``dial.CostLayers.expand``). So on road grids, where a weight is the
        length of the road just driven: the union ``step`` has 261 nodes against 209–344 for
        each of the four partitions (far lots 64²). With one weight, edges of several weights
        into one state (unstructured systems, the testbed), or arrival sets larger than
        ``ARRIVAL_SPLIT_NODES`` times the union (aperiodic grids), ``None``. Computed on first use.
        """
        if not self._arrivals_asked:
            self._arrivals_asked = True
            if len(self.parts) > 1:
                into: dict[int, Any] = {}
                seen = self.mgr.false
                for w, r in self.parts.items():
                    t = self.mgr.exist(self.layout.cur_vars, r)
                    if t & seen != self.mgr.false:
                        break
                    seen |= t
                    into[w] = t
                else:
                    # the split pays where the T_w are small beside the union (periodic grids and far
                    # lots: 1.2–1.4× its nodes); where they are irregular tables (aperiodic grids:
                    # 2.9–7×) the ite's cost more than the images they save (256², pair table,
                    # mission D: 1.50 s against 0.95 s)
                    if self.mgr.shared_nodes(into.values()) <= ARRIVAL_SPLIT_NODES * len(self.step):
                        self._arrival_weights = into
        return self._arrival_weights

    # -- images ---------------------------------------------------------------------------
    def post(self, x: Any, r: Any = None) -> Any:
        """Return the successors of ``x`` through ``r`` (default: any weight); other bits ride along."""
        lay = self.layout
        y = self.mgr.and_exists(x, self.step if r is None else r, lay.cur_vars)
        return self.mgr.let(lay.nxt_to_cur, y)

    def pre(self, x: Any, r: Any = None) -> Any:
        """Return the predecessors of ``x`` through ``r`` (default: any weight); other bits ride along."""
        lay = self.layout
        return self.mgr.and_exists(self.mgr.let(lay.cur_to_nxt, x), self.step if r is None else r, lay.nxt_vars)

    def pre_state(self, q: tuple[int, ...], r: Any = None) -> Any:
        """Return the predecessors of the one state ``q`` through ``r`` (default: any weight)."""
        lay = self.layout
        return self.mgr.and_exists(self.cube(q, "nxt"), self.step if r is None else r, lay.nxt_vars)

    def cube(self, q: tuple[int, ...], copy: str = "cur") -> Any:
        """Return the BDD of the one state ``q`` over the ``copy`` bits (``Layout.cube``, kept per state).

        The witness builds a state's cube several times (its segment's backtracking, the prefix,
        the cost check's edges and labels): building one costs about an image of a small set.
        """
        key = (q, copy)
        u = self._cubes.get(key)
        if u is None:
            u = self._cubes[key] = self.layout.cube(q, copy)
        return u

    def system_reachable(self) -> Any:
        """Return the system states reachable from the initial ones, over the system relation alone.

        A forward fixpoint without the automaton's bits (a product state's system part is
        reachable when the product state is, not conversely): fewer and smaller images.
        """
        return reachable(_SystemGraph(self), self.system.initial(self.layout) & self.system.valid(self.layout))

    def edge_weight(self, p: tuple[int, ...], q: tuple[int, ...]) -> int | None:
        """Return the least integer weight of the product edge p → q (``None`` if there is none)."""
        edge = self.cube(p) & self.cube(q, "nxt")
        for w, r in self.parts.items():
            if edge & r != self.mgr.false:
                return w
        return None

    def contains(self, u: Any, p: tuple[int, ...]) -> bool:
        """Tell whether the concrete state ``p`` is in the set ``u``."""
        return self.cube(p) & u != self.mgr.false


def acceptance_stages(automaton: Buchi, layout: Layout) -> tuple[Any, ...]:
    """Return the automaton's states in groups, the order in which ``fixpoints.until`` saturates toward F.

    First F, then the strongly connected components of the automaton with F's states taken out,
    those nearer F first (Tarjan's reverse topological order). A path toward F moves, until it
    reaches F, only among non-F states along the automaton's edges: from a component into itself
    or into one listed before it. Each group is a set over the Büchi field's ``cur`` bits.
    """
    n = automaton.num_states
    accepting = automaton.accepting
    succ = [[] if b in accepting else sorted({d for _, d in automaton.out_edges[b] if d not in accepting})
            for b in range(n)]
    comp = sccs(n, succ)
    groups: dict[int, list[int]] = {}
    for b in range(n):
        if b not in accepting:
            groups.setdefault(comp[b], []).append(b)
    cur = layout.cur(BUCHI)
    out = []
    for members in [sorted(accepting), *(groups[c] for c in sorted(groups))]:
        u = layout.bdd.false
        for b in members:
            u |= cur.eq_const(b)
        if u != layout.bdd.false:
            out.append(u)
    return tuple(out)


class _SystemGraph:
    """The system's relation alone (every weight, no automaton), with the ``post`` a forward fixpoint asks for."""

    def __init__(self, product: Product):
        mgr, lay, system = product.mgr, product.layout, product.system
        self.mgr, self.layout = mgr, lay
        valid = system.valid(lay)
        step = mgr.false
        for r in system.relation(lay).values():
            step |= r
        self.step = step & valid & mgr.let(lay.cur_to_nxt, valid)

    def post(self, x: Any) -> Any:
        lay = self.layout
        return self.mgr.let(lay.nxt_to_cur, self.mgr.and_exists(x, self.step, lay.cur_vars))
