"""``engine="auto"``: which engine plans an instance, by a rule measured on the benchmark families.

The rule reads only what is known before any planning (the system's kind and state count, a
road grid's periods, the Büchi automaton's state count, the cost mode):

1. cost ``average``                       → explicit (the only engine that plans it);
2. a road grid encoding (``GridEncoding``) that does not repeat within its sides → explicit,
   on the explicit system built from the grid by numpy, when its road lengths are drawn
   independently (``length_period`` None or at least the side) and it has at most
   ``GRID_EXPLICIT_STATES`` (32²) states and ``GRID_PRODUCT_LIMIT`` product states, or when its
   lengths repeat but its lot pattern is as large as the grid (one far gather lot and one far
   upload lot) and its product is at most ``FAR_LOTS_PRODUCT_LIMIT``. The build
   (``symplan.systems.grid_ts``) is inside the solve: 0.01 s at 64², 0.2 s at 256². Without
   repetition the grid's BDDs grow with its size (a relation term per row and column, or per
   lot) and the symbolic engine's cost layers with the distance between lots. Measured as first
   solves, the explicit build included (benchmarks/README.md): irregular lengths, the explicit
   engine 1.4–3× faster at 16² and 32² (cells of 0.01–0.09 s), the symbolic one faster from
   64² (1.5–1.7× at 64², 1.8–3.8× at 128², 4.6–6.1× at 256²) and 13–18× faster at 512²
   (missions A, B, D, F; the counter procedure's probes near the start in boxes of
   intersections, the coordinates in blocks from 128²); far lots, the crossover
   between 32² and 64² (28,672 and 49,152 product states: the constant's comment);
3. any other structured encoding (a ``SystemEncoding``: a repeating road grid, a larger grid)
   → symbolic: the symbolic engine was 5.9–12× faster on periodic grids of 64² and 43–120× at 256²;
4. an explicit system (a ``WeightedTS``: JSON, roads TOML, networkx) → explicit whenever its
   product is predicted to fit in the memory available, else symbolic. On explicit systems the
   explicit engine was the faster one on every family measured — uniform random graphs
   (13–60×), geometric road maps (5–12×), road grids written as JSON (falling with size: 8.8× at
   32², 5.9× at 64², 4.7× at 128², 2.6× at 256², mission D; 7.9× at 512², mission A) — and
   beyond any fixed product it stays so: 2·10⁶ uniform states × 12 Büchi states (24 M product
   states) in 59 s CPU and 4·10⁶ (48 M) in 125 s, where the symbolic engine was stopped at
   300 s (at 10⁶ states, mission A, at 900 s); the 1024² grid as an explicit system × 7 (29 M)
   in 31 s against the symbolic engine's 164 s (benchmarks/README.md, "Explicit systems beyond
   a fixed product"). So memory alone decides: ``explicit_estimate`` is the engine's
   peak growth predicted from sizes known before planning — ``EXPLICIT_BYTES_PER_PRODUCT_STATE``
   × |Q|·|B| plus ``EXPLICIT_BYTES_PER_SLOT`` × |E|·|B| (the product's edges grow with the
   system's out-degree) plus the system's arrays if not yet built — and it is weighed against
   ``symplan.memory.available_memory()`` (the machine's available memory, capped by an
   address-space limit; ``ASSUMED_AVAILABLE`` where neither can be read). The symbolic engine
   is chosen only when the estimate exceeds what is available; the reason names both figures.
   An estimate up to ``SURELY_FITS`` goes to the explicit engine without reading the machine's
   memory, so a small plan's reason is the same on every run — unless the process has an
   address-space limit (``ulimit -v``), which may be far smaller and is always weighed;
5. except that a small system (explicit, or a grid of rule 2; product ≤ ``STARTUP_PRODUCT``)
   goes to the symbolic engine while the explicit one is not yet imported: importing it costs ~0.4 s CPU more
   (scipy.sparse; 0.52 s against 0.13 s for the symbolic engine, whole ``python -c "import …"``),
   more than the symbolic engine's slower solve costs below ~10,000 product states (it was
   0.37 s slower at 12,000 on a uniform graph, 0.03 s on the testbed's 300). So ``symplan plan``
   on the testbed takes one process of ~0.3 s, not ~0.8 s; a program that has already planned
   with the explicit engine (or imported it) keeps getting it.

Teams have their own rule (``symplan.team.plan.choose_engine``: symbolic). The rule says why it
chose (``Choice.reason``); every output names the engine that ran and that ``auto`` chose it.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Collection

from .errors import ModelError

if TYPE_CHECKING:
    from .automata.buchi import Buchi
    from .ltl.syntax import Formula
    from .result import Lasso
    from .systems.grid import GridSpec
    from .systems.ts import WeightedTS

__all__ = ["Choice", "choose", "solve", "explicit_estimate", "explicit_form", "grid_repeats", "AUTO", "ENGINE_CHOICES",
           "STARTUP_PRODUCT", "GRID_EXPLICIT_STATES", "FAR_LOTS_PRODUCT_LIMIT", "GRID_PRODUCT_LIMIT",
           "EXPLICIT_BYTES_PER_PRODUCT_STATE", "EXPLICIT_BYTES_PER_SLOT", "SYSTEM_ARRAY_BYTES_PER_EDGE",
           "SURELY_FITS", "ASSUMED_AVAILABLE"]

AUTO = "auto"
#: What ``--engine`` and ``engine=`` accept.
ENGINE_CHOICES = (AUTO, "symbolic", "explicit")
#: The explicit engine's peak growth during a solve, in bytes, is predicted as this much per
#: product state (|Q| × |B|) plus ``EXPLICIT_BYTES_PER_SLOT`` per product *slot* (a system edge ×
#: a Büchi state, |E| × |B|: what the product's edges grow with). Fitted above the peaks measured
#: (``benchmarks/explicit_product_bytes.py``; benchmarks/README.md, "Explicit systems beyond a
#: fixed product"): per product state, uniform graphs with 3 successors 46–64 (10⁵, 2·10⁶ and
#: 4·10⁶ states, mission D), 6 successors 88, 12 successors 158 (D) and 261 (A), 24 successors
#: 372 (3·10⁴ states); road grids as explicit systems (out-degree just under 3) 54 at 1024²
#: (mission D, 29 M product states), 62–67 at 256² and 82 at 512² (mission A), measured before.
#: 30 + 20 × the mean out-degree covers each of them: 90 at 3 successors, 270 at 12, 510 at 24.
#: Not counted: the pair table's searches (procedure ``pairs``, which the engine picks only once
#: the product is built) keep their own budgets beside it (``chunk_bytes``, ``max_pairs``: 88 MB on
#: the 32² grid's 28,672 product states); every row above 10⁶ product states ran ``fixpoint``.
EXPLICIT_BYTES_PER_PRODUCT_STATE = 30
EXPLICIT_BYTES_PER_SLOT = 20
#: Bytes per edge of the arrays a ``WeightedTS`` builds for the explicit engine on first use
#: (``arrays``: int64 sources, targets and weights; ``integer_weights``): 32, measured by tracemalloc.
SYSTEM_ARRAY_BYTES_PER_EDGE = 32
#: Estimates up to this go to the explicit engine without reading the machine's memory: the
#: symbolic engine's own working memory is of this order on such products (380 MB on the 512² grid,
#: 3.1 M product states), so a machine short of it is short for either engine; and the reason of a
#: small plan then stays the same from run to run.
SURELY_FITS = 512 * 2**20
#: The memory assumed available where it cannot be read (no ``/proc/meminfo``, no ``os.sysconf``).
ASSUMED_AVAILABLE = 2 * 2**30
#: Product states up to which the explicit engine's import (~0.4 s CPU more than the symbolic
#: engine's) outweighs its faster solve (rule 5).
STARTUP_PRODUCT = 10_000
#: States up to which a road grid whose road lengths do not repeat goes to the explicit engine
#: (rule 2): 32² (4,096 states), where the explicit engine (the grid's build included) was 1.4–1.8×
#: faster (missions A, B, D, F; 0.01–0.06 s against 0.02–0.09 s). At 64² (16,384 states) the
#: symbolic engine was faster (1.5–1.7×), at 128² 1.8–3.8×, at 256² 4.6–6.1× and at 512² 13–18×
#: (the counter's probes in boxes of intersections, ``GridEncoding.neighbourhood``; its
#: coordinates in blocks from 128², ``GridEncoding.blocked``).
GRID_EXPLICIT_STATES = 4_096
#: Product states (states × Büchi states) up to which a grid whose lengths repeat but whose lot
#: pattern is as large as the grid (far lots, rule 2) goes to the explicit engine. First solves,
#: explicit build included, same runs (benchmarks/README.md, "Far lots"): at 32² the explicit
#: engine was 1.7–2.4× faster (12,288 and 28,672 product states, missions A and D); at 64² the
#: symbolic engine was 1.25–1.6× faster on D (114,688) and within ±15 % on A (49,152; explicit
#: / symbolic 0.85–0.97 in eight rounds), and 2–9.5× faster from 128² on. The symbolic engine's
#: time grows with the optimal cost (~N cost layers), the explicit one's with the product (~N²),
#: so the crossover lies between 32² and 64².
FAR_LOTS_PRODUCT_LIMIT = 32_768
#: The product (states × Büchi states) up to which an irregular grid goes to the explicit engine: the
#: explicit engine's work follows the product, the symbolic engine's on these grids hardly the
#: automaton (mission F's 14 Büchi states cost it about what D's 7 do). This bound admits 32² with up
#: to 16 Büchi states (mission F: 57,344), the largest products measured where explicit won.
GRID_PRODUCT_LIMIT = 65_536


@dataclass(frozen=True)
class Choice:
    """The engine ``auto`` chose and why (one phrase, for the outputs)."""

    engine: str
    reason: str


def choose(system: Any, buchi_states: int, cost: str, loaded: Collection[str] | None = None, *,
           available: int | None = None) -> Choice:
    """Return the engine the rule (module docstring) picks for ``system`` × an automaton of ``buchi_states``.

    ``loaded`` names the engines already imported (default: as this process has them);
    ``available`` is the memory in bytes an explicit product may take (default: read by
    ``symplan.memory.available_memory`` when the estimate exceeds ``SURELY_FITS`` or the process
    has an address-space limit).
    """
    if cost == "average":
        return Choice("explicit", "cost average: explicit engine only")
    from .systems.ts import WeightedTS

    if loaded is None:
        loaded = [e for e in ("explicit", "symbolic") if f"symplan.{e}" in sys.modules]
    if not isinstance(system, WeightedTS):  # a structured encoding: the symbolic engine's own regime ...
        spec = _grid_spec(system)
        if spec is None or grid_repeats(spec):
            return Choice("symbolic", f"structured encoding {type(system).__name__}")
        grid = f"road grid {spec.n}×{spec.m} that does not repeat ({_why_not_repeating(spec)})"
        states, product = system.num_states, system.num_states * buchi_states
        irregular = _lengths_irregular(spec)
        if irregular and states > GRID_EXPLICIT_STATES:
            return Choice("symbolic", f"{grid}, {states:,} states > {GRID_EXPLICIT_STATES:,}")
        most = GRID_PRODUCT_LIMIT if irregular else FAR_LOTS_PRODUCT_LIMIT
        if product > most:
            return Choice("symbolic", f"{grid}, {product:,} product states > {most:,}")
        if product <= STARTUP_PRODUCT and "explicit" not in loaded:  # ... unless it is small and aperiodic
            return Choice("symbolic", f"{grid}, {product:,} product states <= {STARTUP_PRODUCT:,}: "
                                      "the symbolic engine starts faster")
        return Choice("explicit", f"{grid}, {product:,} product states <= {most:,}: "
                                  "explicit system built from the grid")
    product = system.num_states * buchi_states
    if product <= STARTUP_PRODUCT and "explicit" not in loaded:
        return Choice("symbolic", f"small explicit system, {product:,} product states <= {STARTUP_PRODUCT:,}: "
                                  "the symbolic engine starts faster")
    need = explicit_estimate(system, buchi_states)
    what = f"explicit system, {product:,} product states, est. {_size(need)}"
    from .memory import address_space_limit, available_memory

    if available is None and need <= SURELY_FITS and address_space_limit() is None:
        return Choice("explicit", what)
    if available is None:
        read = available_memory()
        available, where = (ASSUMED_AVAILABLE, " assumed") if read is None else (read, "")
    else:
        where = ""
    if need <= available:
        return Choice("explicit", f"{what} of {_size(available)}{where} available")
    return Choice("symbolic", f"{what} > {_size(available)}{where} available: the explicit product would not fit")


def explicit_estimate(system: WeightedTS, buchi_states: int) -> int:
    """Predict the explicit engine's peak memory growth (bytes) planning ``system`` × ``buchi_states`` states.

    From sizes alone (rule 4): the product's states and slots (system edges × Büchi states) by
    their measured bytes, plus the system's arrays unless it holds them already.
    """
    edges = system.num_edges
    need = buchi_states * (EXPLICIT_BYTES_PER_PRODUCT_STATE * system.num_states + EXPLICIT_BYTES_PER_SLOT * edges)
    if "arrays" not in vars(system):  # WeightedTS.arrays is a cached_property: built on the engine's first use
        need += SYSTEM_ARRAY_BYTES_PER_EDGE * edges
    return need


def _size(n: int) -> str:
    """Bytes as the reasons print them: "2.4 GB", "310 MB" (powers of ten)."""
    return f"{n / 1e9:.1f} GB" if n >= 1e9 else f"{max(1, round(n / 1e6))} MB"


def _grid_spec(system: Any) -> GridSpec | None:
    """The road grid ``system`` encodes (a ``GridEncoding`` keeps its spec), or None."""
    from .systems.grid import GridSpec

    spec = getattr(system, "spec", None)
    return spec if isinstance(spec, GridSpec) else None


def grid_repeats(spec: GridSpec) -> bool:
    """Whether both the road lengths and the lots of ``spec`` repeat within the grid's longer side.

    Read from the spec alone (no BDD built): a repeating grid's relation and labels stay a few
    hundred BDD nodes at any size, and its lots are never far apart.
    """
    side = max(spec.n, spec.m)
    return spec.length_period is not None and spec.length_period < side and spec.period < side


def _lengths_irregular(spec: GridSpec) -> bool:
    """Whether the road lengths of ``spec`` do not repeat within its longer side."""
    return not spec.lengths_repeat


def _why_not_repeating(spec: GridSpec) -> str:
    if _lengths_irregular(spec):
        return "road lengths drawn independently"
    return f"lot pattern of period {spec.period} >= side {max(spec.n, spec.m)}"


def explicit_form(system: Any) -> WeightedTS:
    """``system`` as the explicit engine takes it: a ``WeightedTS`` as it is, a road grid built explicitly."""
    from .systems.ts import WeightedTS

    if isinstance(system, WeightedTS):
        return system
    spec = _grid_spec(system)
    if spec is None:
        raise ModelError(f"the explicit engine cannot plan a {type(system).__name__}")
    from .systems.grid_ts import grid_ts  # numpy arrays from the spec: no Python object per state

    return grid_ts(spec)


def solve(system: Any, automaton: Buchi, pi: Formula, cost: str = "suffix", **options: Any) -> Lasso:
    """Plan with the engine ``choose`` picks (the engines' ``solve`` interface); ``stats`` say which and why.

    For callers below ``symplan.plan`` (benchmarks, engine tests); ``options`` go to the chosen
    engine unchanged.
    """
    import importlib
    from dataclasses import replace

    choice = choose(system, automaton.num_states, cost)
    engine = importlib.import_module(f"symplan.{choice.engine}")
    if choice.engine == "explicit":  # a road grid chosen for the explicit engine is built here, inside the solve
        system = explicit_form(system)
    lasso = engine.solve(system, automaton, pi, cost, **options)
    return replace(lasso, stats={**lasso.stats, "engine": choice.engine, "engine_choice": choice.reason})
