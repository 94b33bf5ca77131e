"""The explicit engine's peak memory per *product state* (system states × Büchi states) on system files.

    .venv/bin/python benchmarks/explicit_product_bytes.py [--rows uniform:100000:A,grid:256:D,...]
    .venv/bin/python benchmarks/explicit_product_bytes.py --rows uniform:2000000:D,grid-ts:1024:D \
        [--engine symbolic] [--timeout 300] [--memory-mb 7168]
    PYTHONPATH=OTHER_CHECKOUT .venv/bin/python benchmarks/explicit_product_bytes.py ...   # other code

``engine="auto"`` sends a system file (JSON, roads TOML, networkx) to the explicit engine while
its estimated peak — bytes per product state × |Q| × |B| (known before any planning, an upper
bound on the reachable part) plus the system's arrays — fits the memory available
(``symplan.engine_choice.explicit_estimate``). This script measures the bytes per product state
that estimate uses: each row (family:size:mission[:successors]) runs in its own process, builds
the system (``uniform``/``geometric``: the random systems of ``auto_unstructured.py``, 3
successors per state unless the row says more, testbed missions;
``grid``: a road grid built state by state as a ``WeightedTS``, as a system file of it would
load, lots density 1/4, the grid missions; ``grid-ts``: the same grid built by numpy,
``symplan.systems.grid_ts``, for sizes whose state-by-state build would not fit), converts it
to arrays outside the clock, then runs the engine's ``solve`` (``--engine``: explicit, or
symbolic on the same system, for the comparison) and records the growth of the process's peak
RSS during it, per product state and per reachable product state, and the whole process's peak,
beside the estimate of that growth ``auto`` makes from the sizes alone, and what ``auto`` would
choose for the row on this machine.
A row runs under ``--timeout`` seconds (build included) and an address-space limit of
``--memory-mb`` (a row over either is printed as such, not run on).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
DEFAULT_ROWS = "uniform:100000:A,uniform:100000:D,geometric:100000:D,grid:256:A,grid:256:D"


def peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # kilobytes on Linux


def instance(family: str, n: int, mission: str, out: int = 3) -> tuple[object, object, object]:
    """Return (system, automaton, π) of a row."""
    from symplan.ltl.translate import translate

    if family in ("grid", "grid-ts"):
        from symplan.systems.grid import explicit_system, grid_spec
        from symplan.systems.grid_ts import grid_ts
        from symplan.workloads.grid_missions import mission as grid_mission

        m = grid_mission(mission)
        build = grid_ts if family == "grid-ts" else explicit_system
        return build(grid_spec(n, seed=0, density="0.25")), translate(m.formula), m.pi
    import tomllib

    sys.path.insert(0, str(HERE))
    from symbolic_unstructured import random_system
    from symplan.ltl.parse import parse

    cases = tomllib.loads((ROOT / "encodings" / "missions.toml").read_text())["cases"]
    case = next(c for c in cases if c["case"] == mission)
    return random_system(n, 1 + n, out, 5, 0.1, family), translate(parse(case["formula"])), parse("u1 | u2")


def _estimate(system: object, buchi_states: int) -> float:
    """``auto``'s prediction of the engine's share (the arrays are built already), or NaN in code without it."""
    try:
        from symplan.engine_choice import explicit_estimate
    except ImportError:
        return float("nan")
    return explicit_estimate(system, buchi_states)  # type: ignore[arg-type]


def _choice(system: object, buchi_states: int) -> str:
    """What ``engine="auto"`` picks for the row on this machine now, and why."""
    from symplan.engine_choice import choose

    made = choose(system, buchi_states, "suffix", loaded=("explicit", "symbolic"))
    return f"{made.engine} ({made.reason})"


def child(row: str, engine: str) -> dict[str, object]:
    import importlib

    solve = importlib.import_module(f"symplan.{engine}").solve
    family, size, mission, *out = row.split(":")
    system, automaton, pi = instance(family, int(size), mission, *map(int, out))
    choice = _choice(system, automaton.num_states)  # type: ignore[attr-defined]  # as a plan would, arrays unbuilt
    _ = system.arrays, system.integer_weights  # type: ignore[attr-defined]  # the caller's share
    estimate = _estimate(system, automaton.num_states)  # type: ignore[attr-defined]
    before = peak_mb()
    cpu = time.process_time()
    lasso = solve(system, automaton, pi, "suffix")
    cpu = time.process_time() - cpu
    peak = peak_mb()
    grown = (peak - before) * 2**20
    full = system.num_states * automaton.num_states  # type: ignore[attr-defined]
    states, reachable = system.num_states, lasso.reachable_states  # type: ignore[attr-defined]
    return {"row": row, "states": states, "buchi": automaton.num_states,  # type: ignore[attr-defined]
            "product": full, "reachable": reachable, "cost": str(lasso.cost), "cpu_s": cpu,
            "procedure": lasso.stats.get("procedure") or lasso.stats.get("method"), "grown_mb": grown / 2**20,
            "before_mb": before, "peak_mb": peak, "estimate_mb": estimate / 2**20,
            "auto": choice,
            "bytes_per_product_state": grown / full,
            "bytes_per_reachable_state": None if reachable is None else grown / max(1, reachable)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", default=DEFAULT_ROWS, help="family:size:mission[:successors], comma-separated")
    ap.add_argument("--engine", default="explicit", choices=("explicit", "symbolic"))
    ap.add_argument("--timeout", type=float, default=None, help="seconds per row, the system's build included")
    ap.add_argument("--memory-mb", type=int, default=7168, help="address-space limit per row (MB)")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(args.child, args.engine)))
        return
    ceiling = args.memory_mb * 2**20

    def limit() -> None:  # a row that needs more fails as memory instead of swapping the shared machine
        resource.setrlimit(resource.RLIMIT_AS, (ceiling, ceiling))

    import symplan

    print(f"code: {Path(symplan.__file__).parent}; {platform.machine()} python {platform.python_version()}, "
          f"load average {', '.join(f'{x:.1f}' for x in os.getloadavg())}; engine {args.engine}, "
          f"timeout {args.timeout} s, address space {args.memory_mb} MB")
    print("| system | states | Büchi | product states | reachable | procedure | C | solve CPU s | peak growth MB "
          "| bytes / product state | bytes / reachable state | RSS peak before / after MB | auto's estimate MB |")
    print("|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|")
    choices = []
    for row in args.rows.split(","):
        cmd = [sys.executable, str(Path(__file__)), "--child", row, "--engine", args.engine]
        start = time.perf_counter()
        try:
            out = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ), timeout=args.timeout,
                                 preexec_fn=limit)
        except subprocess.TimeoutExpired:
            print(f"| {row} | timeout: over {args.timeout:g} s (build included) |", flush=True)
            continue
        if out.returncode:
            print(f"| {row} | failed after {time.perf_counter() - start:.0f} s: "
                  f"{(out.stderr.strip().splitlines() or ['?'])[-1][:120]} |", flush=True)
            continue
        r = json.loads(out.stdout.strip().splitlines()[-1])
        reach, per_reach = ("–", "–") if r["reachable"] is None else (f"{r['reachable']:,}",
                                                                        f"{r['bytes_per_reachable_state']:.0f}")
        print(f"| {r['row']} | {r['states']:,} | {r['buchi']} | {r['product']:,} | {reach} "
              f"| {r['procedure']} | {r['cost']} | {r['cpu_s']:.2f} | {r['grown_mb']:.0f} "
              f"| {r['bytes_per_product_state']:.0f} | {per_reach} "
              f"| {r['before_mb']:.0f} / {r['peak_mb']:.0f} | {r['estimate_mb']:.0f} |", flush=True)
        choices.append(f"- {r['row']}: auto → {r['auto']}")
    print("\n".join(["", "`auto` on these systems (read before the solve, the system's arrays not yet built):",
                     *choices]))


if __name__ == "__main__":
    main()
