"""The weighted transition system T = (Q, q0, R, Π, L, w) (paper, Def. 2.1), as an immutable value.

States are indices ``0..n-1`` with names; edges are kept sorted by (source, target), one per
pair, with exact positive weights (``Fraction``). Engines read the compact numpy views
(``arrays``) and the scaled integer weights (``integer_weights``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cached_property
from typing import TYPE_CHECKING

from ..errors import ModelError

if TYPE_CHECKING:  # numpy is imported by the engines that use the arrays, not by every reader of a system
    import numpy as np

__all__ = ["WeightedTS"]


@dataclass(frozen=True)
class WeightedTS:
    """A weighted, non-blocking transition system.

    Parameters
    ----------
    names : one name per state.
    initial : index of the initial state q0.
    labels : ``labels[i]`` is L(q_i), the propositions true in state ``i``.
    edges : ``(src, dst, weight)``; sorted by (src, dst), at most one edge per pair, weight > 0.
    pos : optional ``(x, y)`` per state (``None`` where unknown), for pictures.

    Build one with ``symplan.systems.builder`` or ``symplan.systems.json_io``; both validate.
    The constructor checks the invariants the engines rely on, with messages naming the item.
    """

    names: tuple[str, ...]
    initial: int
    labels: tuple[frozenset[str], ...]
    edges: tuple[tuple[int, int, Fraction], ...]
    pos: tuple[tuple[float, float] | None, ...] | None = None
    _index: dict = field(default_factory=dict, init=False, repr=False, compare=False, hash=False)

    def __post_init__(self) -> None:
        n = len(self.names)
        if n == 0:
            raise ModelError("the system has no states")
        if len(self.labels) != n:
            raise ModelError("labels: one label set per state is required")
        if self.pos is not None and len(self.pos) != n:
            raise ModelError("pos: one position (or None) per state is required")
        if not isinstance(self.initial, int) or not 0 <= self.initial < n:
            raise ModelError(f"initial state index {self.initial!r} is out of range")
        index = self._index
        index.update(zip(self.names, range(n)))
        if len(index) != n:  # a name given twice: name the first one seen again
            seen: set[str] = set()
            for name in self.names:
                if name in seen:
                    raise ModelError(f"state {name!r}: duplicate state")
                seen.add(name)
        prev = (-1, -1)
        has_out = [False] * n
        checked: set[int] = set()  # ids of the weights seen: systems share a few weight objects
        for src, dst, w in self.edges:
            if not (0 <= src < n and 0 <= dst < n):
                raise ModelError(f"edge {src}->{dst}: state index out of range")
            if (src, dst) <= prev:
                raise ModelError(
                    f"edge {self.names[src]!r} -> {self.names[dst]!r}: edges must be sorted and unique"
                )
            if id(w) not in checked:
                if not isinstance(w, Fraction) or w <= 0:
                    raise ModelError(
                        f"edge {self.names[src]!r} -> {self.names[dst]!r}: weight {w!r} is not a positive exact number"
                    )
                checked.add(id(w))
            prev = (src, dst)
            has_out[src] = True
        if not all(has_out):
            name = self.names[has_out.index(False)]
            raise ModelError(f"state {name!r} has no outgoing edge (the system must be non-blocking)")

    # -- lookups ---------------------------------------------------------------------------
    @property
    def num_states(self) -> int:
        return len(self.names)

    @property
    def num_edges(self) -> int:
        return len(self.edges)

    def index(self, name: str) -> int:
        """Return the index of the state called ``name`` (``KeyError`` if there is none)."""
        return self._index[name]

    @cached_property
    def propositions(self) -> frozenset[str]:
        """Π as the system uses it: every proposition some state carries."""
        return frozenset().union(*self.labels)

    @cached_property
    def successors(self) -> tuple[tuple[tuple[int, Fraction], ...], ...]:
        """``successors[i]`` = ``(dst, weight)`` pairs of the edges leaving ``i``, by ``dst``."""
        out: list[list[tuple[int, Fraction]]] = [[] for _ in self.names]
        for src, dst, w in self.edges:
            out[src].append((dst, w))
        return tuple(tuple(o) for o in out)

    def weight(self, src: int, dst: int) -> Fraction | None:
        """Return w(src, dst), or ``None`` when there is no such edge."""
        for d, w in self.successors[src]:
            if d == dst:
                return w
        return None

    # -- views for the engines -------------------------------------------------------------
    @cached_property
    def integer_weights(self) -> tuple[tuple[int, ...], Fraction]:
        """Return ``(ints, scale)`` with ``weight_k == ints[k] * scale`` exactly, ``gcd(ints) == 1``.

        Decimals and rationals are scaled by their common denominator, then divided by the gcd,
        so the engines work on small exact integers.
        """
        if not self.edges:
            return (), Fraction(1)
        # Fraction arithmetic per edge cost ~2 µs (22 s on a 12.6M-edge grid); systems share a
        # few weight objects, so the scaling runs once per distinct object, the edges map by id
        weights = [e[2] for e in self.edges]
        distinct = {id(w): w for w in weights}
        den = math.lcm(*(w.denominator for w in distinct.values()))
        g = math.gcd(*(int(w * den) for w in distinct.values()))
        scaled = {key: int(w * den) // g for key, w in distinct.items()}
        return tuple([scaled[id(w)] for w in weights]), Fraction(g, den)

    @cached_property
    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return ``(src, dst, w)`` as arrays, ``w`` the scaled integer weights.

        ``src`` and ``dst`` are int64; ``w`` is int64 when every weight fits in 62 bits, else an
        object array of Python ints (weights of wide range scale to integers of any size).
        """
        import numpy as np

        src = np.fromiter((e[0] for e in self.edges), dtype=np.int64, count=len(self.edges))
        dst = np.fromiter((e[1] for e in self.edges), dtype=np.int64, count=len(self.edges))
        ints, _ = self.integer_weights
        if ints and max(ints) >= 2**62:
            w = np.empty(len(ints), dtype=object)
            w[:] = ints
            return src, dst, w
        return src, dst, np.asarray(ints, dtype=np.int64)
