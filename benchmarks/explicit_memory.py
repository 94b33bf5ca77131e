"""Peak memory and time of the explicit engine on a road grid, per reachable product state.

    .venv/bin/python benchmarks/explicit_memory.py --size 256 --mission A
    .venv/bin/python benchmarks/explicit_memory.py --size 512 --mission A --density 0.015625   # sparse lots
    PYTHONPATH=OTHER_CHECKOUT .venv/bin/python benchmarks/explicit_memory.py ...   # the same on other code
    .venv/bin/python benchmarks/explicit_memory.py --size 1024 --product-only   # the product construction alone
    .venv/bin/python benchmarks/explicit_memory.py --size 1024 --numpy-grid     # the grid built by numpy

Builds the grid system and translates the mission first, then records the process's peak RSS
before and after ``symplan.explicit.solve``. The engine's share is the growth of the peak
during the solve (the system itself — Python tuples of states and edges — is the caller's);
printed per reachable product state, with the phase times and the optimum. One run per process,
so the peaks of earlier runs do not hide this one's; where the grid's build peaked higher than
the solve (the numpy grid at 1024²), the last column measures from the resident memory at the
solve's start instead. ``--product-only`` runs only
``build_product``: the peak growth of the construction and the bytes the finished product's
arrays hold, per reachable state (what the engine keeps whatever search runs on it).
"""

from __future__ import annotations

import argparse
import platform
import resource
import sys
import time
from pathlib import Path

if "symplan" not in sys.modules and not any(Path(p, "symplan").is_dir() for p in sys.path[1:] if p):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout without install

from symplan.explicit import solve
from symplan.ltl.translate import translate
from symplan.systems.grid import explicit_system, grid_spec
from symplan.workloads.grid_missions import mission


def numpy_grid(spec: object) -> object:
    from symplan.systems.grid_ts import grid_ts  # (not in every checkout this script may run on)

    return grid_ts(spec)  # type: ignore[arg-type]


def peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # kilobytes on Linux


def rss_mb() -> float:
    """The process's resident memory now (Linux), to measure from where a build's larger peak hides the solve's."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize() / 2**20


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--mission", default="A")
    ap.add_argument("--density", default="0.25")
    ap.add_argument("--cost", default="suffix")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--max-pairs", type=int, default=None, help="the engine's max_pairs option (default: its own)")
    ap.add_argument("--procedure", default=None, help="the engine's procedure (pairs, fixpoint; default: its rule)")
    ap.add_argument("--product-only", action="store_true", help="build the product only, no search")
    ap.add_argument("--numpy-grid", action="store_true", help="build the grid by numpy (grid_ts), not state by state")
    args = ap.parse_args()
    options: dict[str, object] = {} if args.max_pairs is None else {"max_pairs": args.max_pairs}
    if args.procedure is not None:
        options["procedure"] = args.procedure
    m = mission(args.mission)
    t = time.perf_counter()
    spec = grid_spec(args.size, seed=args.seed, density=args.density)
    system = numpy_grid(spec) if args.numpy_grid else explicit_system(spec)
    _ = system.arrays  # type: ignore[attr-defined]  # the system's own cached views belong to the caller's share
    automaton = translate(m.formula)
    build = time.perf_counter() - t
    before, start = peak_mb(), rss_mb()
    if args.product_only:
        product_only(args, system, automaton, m.pi, before)
        return
    t, cpu = time.perf_counter(), time.process_time()
    lasso = solve(system, automaton, m.pi, args.cost, **options)
    wall, cpu = time.perf_counter() - t, time.process_time() - cpu
    after = peak_mb()
    n = lasso.reachable_states
    seconds = lasso.stats["seconds"]
    import symplan

    print(f"code: {Path(symplan.__file__).parent}")
    print(f"machine: {platform.machine()} python {platform.python_version()}; grid {args.size}² mission {args.mission} "
          f"density {args.density} cost {args.cost} options {options}; "
          f"{'numpy' if args.numpy_grid else 'state-by-state'} grid; build+translate {build:.1f} s")
    print("| N | reachable product states | cost | backend | product s | search s | witness s | solve s | solve CPU s "
          "| peak RSS before MB | peak RSS after MB | engine bytes / product state | RSS at start MB "
          "| peak above the start, bytes / state |")
    print("|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    print(f"| {args.size} | {n:,} | {lasso.cost} | {lasso.stats['backend']} | {seconds['product']:.2f} "
          f"| {seconds['search']:.2f} | {seconds['witness']:.2f} | {wall:.2f} | {cpu:.2f} | {before:.0f} | {after:.0f} "
          f"| {(after - before) * 2**20 / max(n, 1):.0f} | {start:.0f} | {(after - start) * 2**20 / max(n, 1):.0f} |")


def product_only(args: argparse.Namespace, system: object, automaton: object, pi: object, before: float) -> None:
    import numpy as np

    import symplan
    from symplan.explicit.product import build_product

    t, cpu = time.perf_counter(), time.process_time()
    prod = build_product(system, automaton, pi)  # type: ignore[arg-type]
    wall, cpu = time.perf_counter() - t, time.process_time() - cpu
    after = peak_mb()
    n = prod.num_vertices
    held = sum(int(a.nbytes) for a in vars_of(prod) if isinstance(a, np.ndarray))
    print(f"code: {Path(symplan.__file__).parent}")
    print(f"machine: {platform.machine()} python {platform.python_version()}; grid {args.size}² mission {args.mission} "
          f"density {args.density}; product only")
    print("| N | reachable product states | product edges | product s | product CPU s | peak RSS before MB "
          "| peak RSS after MB | peak growth bytes / state | arrays held bytes / state |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    print(f"| {args.size} | {n:,} | {prod.num_edges:,} | {wall:.2f} | {cpu:.2f} | {before:.0f} | {after:.0f} "
          f"| {(after - before) * 2**20 / max(n, 1):.0f} | {held / max(n, 1):.1f} |")


def vars_of(prod: object) -> list[object]:
    """The product's attributes (a dataclass or a slotted class, whichever the code under test has)."""
    names = getattr(prod, "__slots__", None) or list(vars(prod))
    return [getattr(prod, name) for name in names]


if __name__ == "__main__":
    main()
