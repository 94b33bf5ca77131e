"""Create the BDD manager and wrap the few operations whose cost the engine counts.

``dd.cudd`` when it imports (the pip wheel ships it), else ``dd.autoref`` (pure Python, about
10–20× slower). Dynamic reordering is decided here, explicitly: ``dd.cudd`` turns it on at
creation and ``dd.autoref`` does not, so leaving it to the backend would make timings
incomparable. Off by default: the layout's interleaved order is already the good one and a fixed
order keeps runs reproducible.

The relational product ∃x. u ∧ v is CUDD's AndAbstract (``dd.cudd.and_exists``); autoref has
none, so it is ``bdd.exist(x, u & v)`` there. Every image in the engine goes through
``Manager.and_exists``, which also counts it.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, field
from typing import Any, Iterable, Iterator

from ..errors import ResourceLimit

__all__ = ["Manager", "BACKENDS", "resource_guard"]

# Imported with the engine, not inside the first plan: ``dd.cudd`` takes ~0.3 s to load, which
# is not planning time.
from ..ddimport import load as _load_dd

_cudd: Any  # dd.cudd, or None when dd was built without it
try:
    _cudd = _load_dd("cudd")
except ImportError:  # a dd built without CUDD: the pure-Python backend remains
    _cudd = None

BACKENDS = ("cudd", "autoref")
#: CUDD's memory ceiling unless the caller gives one: large problems fail cleanly instead of
#: taking the whole (shared) machine.
DEFAULT_MAX_MEMORY = 2 * 1024**3
SMALL_MEMORY, LARGE_MEMORY, SMALL_PROBLEM = 64 * 1024**2, 1024**3, 10**5
#: measured: a dd.autoref node costs ~400 bytes of Python memory.
AUTOREF_BYTES_PER_NODE = 400


@dataclass
class Counters:
    """What the engine did, for ``Lasso.stats``."""

    image_ops: int = 0
    fixpoint_iterations: int = 0
    probes: int = 0
    largest_set_nodes: int = 0
    #: where the counter procedure's probes looked first (``counter.CounterSearch``), else None
    regions: str | None = None
    seconds: dict[str, float] = field(default_factory=dict)
    phase_images: dict[str, int] = field(default_factory=dict)


class Manager:
    """One BDD manager with its backend, reordering setting and counters."""

    def __init__(self, backend: str | None = None, reordering: bool | None = None,
                 max_memory: int | None = None, size_hint: int = 0):
        if backend is None:
            backend = "cudd" if _cudd is not None else "autoref"
        if backend not in BACKENDS:
            raise ValueError(f"unknown BDD backend {backend!r}; choose one of {', '.join(BACKENDS)}")
        if backend == "cudd" and _cudd is None:
            raise ResourceLimit("BDD backend 'cudd' is not available (dd was built without dd.cudd); "
                                "use backend='autoref'")
        module = _cudd if backend == "cudd" else _load_dd("autoref")
        self.backend = backend
        self.reordering = bool(reordering)
        if backend == "cudd":
            limit = max_memory or DEFAULT_MAX_MEMORY
            # CUDD sizes its tables from the estimate at creation: dd's default (1 GiB) costs
            # ~25 ms per manager, a quarter of a testbed plan. Small problems (``size_hint``:
            # product states) start small; the tables grow on demand either way.
            estimate = SMALL_MEMORY if size_hint <= SMALL_PROBLEM else LARGE_MEMORY
            self.bdd = module.BDD(memory_estimate=min(limit, estimate), initial_cache_size=2**12)
            self.bdd.configure(reordering=self.reordering, max_memory=limit)
            self._and_exists = module.and_exists
        else:
            self.bdd = module.BDD()
            self.bdd.configure(reordering=self.reordering)
            self._and_exists = None
            # autoref has no memory ceiling of its own: count its nodes against the same limit.
            self._max_nodes = (max_memory or DEFAULT_MAX_MEMORY) // AUTOREF_BYTES_PER_NODE
        self.counters = Counters()
        #: renaming -> its equality chain and the renamed variables, or None (``let``)
        self._equalities: dict[tuple[tuple[str, str], ...], tuple[Any, list[str]] | None] = {}

    @property
    def true(self) -> Any:
        return self.bdd.true

    @property
    def false(self) -> Any:
        return self.bdd.false

    def and_exists(self, u: Any, v: Any, qvars: Iterable[str]) -> Any:
        """Return ∃ qvars. u ∧ v (one image operation)."""
        self.counters.image_ops += 1
        if self._and_exists is not None:
            return self._and_exists(u, v, qvars)
        if len(self.bdd) > self._max_nodes:
            self.bdd.collect_garbage()
            if len(self.bdd) > self._max_nodes:
                raise MemoryError("dd.autoref node limit")
        return self.bdd.exist(qvars, u & v)

    def exist(self, qvars: Iterable[str], u: Any) -> Any:
        """Return ∃ qvars. u."""
        return self.bdd.exist(qvars, u)

    def let(self, renaming: dict[str, str], u: Any) -> Any:
        """Return ``u`` with variables renamed (both sides of the map must be declared).

        A renaming a → b onto variables it does not rename (cur → nxt, nxt → cur, cur → src) is
        ∃a. u ∧ ⋀ (a_i ↔ b_i), the same function for every ``u``: with CUDD that is one
        AndAbstract against a small equality chain where a_i sits beside b_i, 3–5× less CPU than
        dd's renaming by vector composition (47 against 7–16 µs on a far-lots cost layer, which
        renames once per layer). Elsewhere (the source bits at the bottom: the chain would be
        exponential; swaps) dd's renaming stays.
        """
        if self._and_exists is not None:
            key = tuple(renaming.items())
            if key not in self._equalities:
                self._equalities[key] = self._equality(renaming)
            eq = self._equalities[key]
            if isinstance(eq, tuple):
                return self._and_exists(u, eq[0], eq[1])
        return self.bdd.let(renaming, u)

    def _equality(self, renaming: dict[str, str]) -> tuple[Any, list[str]] | None:
        """Return (⋀ a ↔ b, the a's) when that chain is small, else None (rename by composition)."""
        if set(renaming) & set(renaming.values()) or len(set(renaming.values())) != len(renaming):
            return None
        level = self.bdd.level_of_var
        if any(abs(level(a) - level(b)) > 2 for a, b in renaming.items()):
            return None  # not beside each other: the chain may grow exponentially
        eq = self.bdd.true
        for a, b in renaming.items():
            eq &= self.bdd.var(a).equiv(self.bdd.var(b))
        return eq, list(renaming)

    def count(self, u: Any, nvars: int) -> int:
        """Return the number of assignments of ``nvars`` variables satisfying ``u``."""
        if u == self.bdd.false:
            return 0
        return int(self.bdd.count(u, nvars=nvars))

    def pick(self, u: Any, care_vars: Iterable[str]) -> dict[str, bool]:
        """Return one satisfying assignment of ``u`` fixing every variable of ``care_vars`` (and some of its support).

        With CUDD: one walk from the root to the constant true, the else branch first wherever it
        is not empty; the assignment fixes the walk's variables and ``care_vars`` (those off the
        path false), and any values of the variables it leaves out satisfy ``u``. dd's
        ``pick_iter`` enumerates minterms in Python after computing the support: 5–10× the CPU
        per pick (160–360 µs against ~30 µs, profiled on far lots 64²–128²),
        and the witness picks once per state of the run (most of its time on far lots).
        """
        if self._and_exists is not None:
            return self._walk(u, care_vars)
        care = set(care_vars) | self.bdd.support(u)
        for a in self.bdd.pick_iter(u, care_vars=care):
            return a
        raise ValueError("pick from an empty set")

    def _walk(self, u: Any, care_vars: Iterable[str]) -> dict[str, bool]:
        false, true = self.bdd.false, self.bdd.true
        if u == false:
            raise ValueError("pick from an empty set")
        values = dict.fromkeys(care_vars, False)
        # ``low``/``high`` are the regular node's children: a complemented node flips them.
        node, flip = u, False
        while node != true and node != false:
            flip ^= node.negated
            low = node.low
            if low == (true if flip else false):  # the else branch is empty: take then
                values[node.var], node = True, node.high
            else:
                values[node.var], node = False, low
        return values

    def shared_nodes(self, roots: Iterable[Any]) -> int:
        """Return the number of BDD nodes of ``roots`` together, each shared node counted once."""
        roots = list(roots)
        if not roots:
            return 0
        if self.backend == "cudd":
            return int(_cudd.count_nodes(roots))
        return len(self.bdd._bdd.descendants([u.node for u in roots]))  # autoref's own DAG walk

    def peak_live_nodes(self) -> int | None:
        """Return the most live nodes the manager held at once (CUDD's own statistic; ``None`` for autoref)."""
        if self.backend != "cudd":
            return None
        import warnings

        with warnings.catch_warnings():  # dd warns that the unrelated key 'mem' changed units
            warnings.simplefilter("ignore", UserWarning)
            return int(self.bdd.statistics()["peak_live_nodes"])

    @staticmethod
    def nodes(u: Any) -> int:
        """Return the number of BDD nodes of ``u``."""
        return len(u)

    def observe(self, u: Any) -> None:
        """Record ``u``'s node count if it is the largest set seen so far."""
        n = len(u)
        if n > self.counters.largest_set_nodes:
            self.counters.largest_set_nodes = n


def _is_memory_error(e: BaseException) -> bool:
    # dd.cudd reports a NULL result of CUDD (its memory ceiling hit) as ValueError/RuntimeError.
    return isinstance(e, MemoryError) or "NULL" in str(e)


@contextlib.contextmanager
def resource_guard(what: str, max_memory: int | None = None) -> Iterator[None]:
    """Turn the BDD manager's out-of-memory failures inside the block into ``ResourceLimit``."""
    try:
        yield
        return
    except (MemoryError, ValueError, RuntimeError) as e:
        if not _is_memory_error(e):
            raise
        message = (f"{what}: the BDD manager ran out of memory (limit {_bytes(max_memory or DEFAULT_MAX_MEMORY)}); "
                   "pass a larger max_memory= or use the explicit engine")
        # Drop the failure's traceback: its frames hold BDD nodes, which must not outlive their
        # manager (dd asserts on it when the manager is collected, e.g. on Python 3.13).
        e.__traceback__ = None
    raise ResourceLimit(message) from None


def _bytes(n: int) -> str:
    """Return ``n`` bytes in the largest binary unit that keeps it at least 1 (``16 MiB``)."""
    for unit, size in (("GiB", 1024**3), ("MiB", 1024**2), ("KiB", 1024)):
        if n >= size:
            return f"{n / size:g} {unit}"
    return f"{n} bytes"
