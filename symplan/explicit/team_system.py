"""The reachable part of the team transition system (``symplan.team.model``) as one ``WeightedTS``.

Breadth first from ``Team.initial``, a whole frontier at a time in numpy: the frontier is a key
array, decoded into per-robot arrays of ``q`` and ``r``; every robot that is *at* a state
(``r == 0``) contributes one choice per out-edge, a travelling robot one (keep going), and the
team successors of a state are the product of those choices — enumerated by a mixed-radix
counter over the choice counts, so no Python loop runs over states or edges. The team then
advances by the least remaining time, as ``Team.moves`` says (tests hold the two against each
other).

A team state is one integer key: per robot ``q · W + r`` (``W`` its largest weight in team
units; a state kept after a step has ``r < W``), the robots' codes in mixed radix. The key space
can pass 2**63 for large teams although the reachable part is small; the keys are then Python
integers in object arrays (same code, slower).

The search stops with ``ResourceLimit`` — before anything large is allocated — when the
reachable team states pass ``max_team_states`` or their transitions ``max_team_edges``: the team
system grows as n^k with k robots and must never exhaust memory.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..errors import ResourceLimit
from ..systems.ts import WeightedTS
from ..team.arrays import RobotArrays, robot_arrays
from ..team.model import Team, TeamState
from .arrays import SortedSet

__all__ = ["TeamSystem", "build_team_system", "MAX_TEAM_STATES", "MAX_TEAM_EDGES"]

#: Default work limits, set by what the explicit optimal run can finish: the exact testbed's two
#: robots make 614,900 team states and 1,492,281 transitions (built in 15 s, ~0.7 GB), which the
#: fixpoint search plans in about 25 s of CPU (case A); three robots on a 4×4 grid make
#: 1,043,712, which ran the engine past 8 GB — beyond the limits it stops in one line instead.
MAX_TEAM_STATES = 1_000_000
MAX_TEAM_EDGES = 2_000_000

#: Successor rows materialized at once (per-robot int64 arrays): bounds the working memory.
_CHUNK = 1 << 20


@dataclass(frozen=True, eq=False)
class TeamSystem:
    """The reachable team TS: ``system`` (state ``v`` = team state ``(q[v, i], r[v, i])`` per robot)."""

    system: WeightedTS
    q: np.ndarray  # int64 [n, k]
    r: np.ndarray  # int64 [n, k]

    def state(self, v: int) -> TeamState:
        """Return the team state of vertex ``v``."""
        return tuple(zip(self.q[v].tolist(), self.r[v].tolist()))


class _Keys:
    """Encode and decode team states as mixed-radix integer keys (module docstring)."""

    def __init__(self, arrays: tuple[RobotArrays, ...]):
        self.span = [max(a.max_weight, 1) for a in arrays]  # r ranges over 0 .. span - 1
        self.radix = [a.num_states * s for a, s in zip(arrays, self.span)]
        self.stride = [math.prod(self.radix[i + 1:]) for i in range(len(arrays))]
        self.dtype = np.int64 if math.prod(self.radix) < 2**62 else object

    def encode(self, q: list[np.ndarray], r: list[np.ndarray]) -> np.ndarray:
        key = np.zeros(len(q[0]), dtype=self.dtype)
        for qi, ri, span, stride in zip(q, r, self.span, self.stride):
            key += (qi.astype(self.dtype) * span + ri) * stride
        return key

    def decode(self, keys: np.ndarray) -> tuple[list[np.ndarray], list[np.ndarray]]:
        q, r = [], []
        for span, radix, stride in zip(self.span, self.radix, self.stride):
            code = (keys // stride) % radix
            q.append((code // span).astype(np.int64))
            r.append((code % span).astype(np.int64))
        return q, r


def _successors(
    arrays: tuple[RobotArrays, ...], q: list[np.ndarray], r: list[np.ndarray], counts: list[np.ndarray],
    total: np.ndarray,
) -> tuple[np.ndarray, list[np.ndarray], list[np.ndarray], np.ndarray]:
    """Return every team successor of the given states: (row of its source, q, r after the step, weight)."""
    rows = np.repeat(np.arange(len(total), dtype=np.int64), total)
    digit = np.arange(len(rows), dtype=np.int64) - np.repeat(np.cumsum(total) - total, total)
    nq: list[np.ndarray] = [np.empty(0)] * len(arrays)
    nr: list[np.ndarray] = [np.empty(0)] * len(arrays)
    for i in reversed(range(len(arrays))):  # the last robot's choice is the fastest digit
        c = counts[i][rows]
        choice = digit % c
        digit //= c
        qi, ri = q[i][rows], r[i][rows]
        at = ri == 0
        edge = arrays[i].indptr[qi[at]] + choice[at]
        qi[at] = arrays[i].dst[edge]
        ri[at] = arrays[i].weight[edge]
        nq[i], nr[i] = qi, ri
    step = np.minimum.reduce(nr)
    return rows, nq, [ri - step for ri in nr], step


def build_team_system(team: Team, *, max_team_states: int = MAX_TEAM_STATES,
                      max_team_edges: int = MAX_TEAM_EDGES) -> TeamSystem:
    """Return the team states reachable from ``team.initial`` and their transitions as a ``TeamSystem``.

    Names are ``Team.state_name``, labels ``Team.label``, weights the team weights times
    ``Team.unit`` (exact). State 0 is the initial team state; the others follow in breadth-first
    order. Raises ``ResourceLimit`` naming the limit that was passed.
    """
    arrays = robot_arrays(team)
    keys = _Keys(arrays)
    seen = SortedSet()
    zero = np.zeros(1, dtype=np.int64)
    frontier = seen.fresh(keys.encode([zero + q for q, _ in team.initial], [zero] * team.size))
    levels = [frontier]
    e_src: list[np.ndarray] = []
    e_dst: list[np.ndarray] = []
    e_w: list[np.ndarray] = []
    n_states, n_edges = 1, 0
    while len(frontier):
        q, r = keys.decode(frontier)
        counts = [np.where(ri == 0, a.degree[qi], 1) for a, qi, ri in zip(arrays, q, r)]
        total = np.multiply.reduce(counts)
        n_edges += int(total.sum())
        if n_edges > max_team_edges:
            raise ResourceLimit(
                f"the team system has more than max_team_edges = {max_team_edges} transitions "
                f"(after {n_states} team states); the team is too large for the explicit engine")
        ends = np.cumsum(total)
        level_dst = []
        start = 0
        while start < len(frontier):  # chunks of at most _CHUNK successors (one state at least)
            stop = max(start + 1, int(np.searchsorted(ends, (ends[start - 1] if start else 0) + _CHUNK, "right")))
            part = slice(start, stop)
            rows, nq, nr, step = _successors(arrays, [x[part] for x in q], [x[part] for x in r],
                                             [c[part] for c in counts], total[part])
            dst = keys.encode(nq, nr)
            e_src.append(frontier[part][rows])
            e_dst.append(dst)
            e_w.append(step)
            level_dst.append(dst)
            start = stop
        frontier = seen.fresh(np.concatenate(level_dst))
        n_states += len(frontier)
        if n_states > max_team_states:
            raise ResourceLimit(
                f"the team system has more than max_team_states = {max_team_states} reachable team states; "
                "the team is too large for the explicit engine")
        levels.append(frontier)
    return _assemble(team, keys, np.concatenate(levels), np.concatenate(e_src), np.concatenate(e_dst),
                     np.concatenate(e_w))


def _assemble(team: Team, keys: _Keys, found: np.ndarray, src_key: np.ndarray, dst_key: np.ndarray,
              weight: np.ndarray) -> TeamSystem:
    """Number the states in the order found and build the ``WeightedTS``."""
    order = np.argsort(found, kind="stable")
    by_key = found[order]
    src = order[np.searchsorted(by_key, src_key)]
    dst = order[np.searchsorted(by_key, dst_key)]
    sort = np.lexsort((dst, src))  # WeightedTS wants edges by (src, dst); the pairs are distinct
    src, dst, weight = src[sort], dst[sort], weight[sort]
    q_list, r_list = keys.decode(found)
    q, r = np.stack(q_list, axis=1), np.stack(r_list, axis=1)
    states = [tuple(zip(qs, rs)) for qs, rs in zip(q.tolist(), r.tolist())]
    names = tuple(team.state_name(s) for s in states)
    # A label depends only on which robots are at which states: compute it once per such pattern.
    _, first, which = np.unique(np.where(r == 0, q, -1), axis=0, return_index=True, return_inverse=True)
    label_of = [team.label(states[int(v)]) for v in first]
    labels = tuple(label_of[int(c)] for c in np.asarray(which).reshape(-1))
    unit = team.unit
    exact = {int(w): Fraction(int(w)) * unit for w in np.unique(weight)}
    edges = tuple(zip(src.tolist(), dst.tolist(), (exact[w] for w in weight.tolist())))
    return TeamSystem(WeightedTS(names, 0, labels, edges), q, r)
