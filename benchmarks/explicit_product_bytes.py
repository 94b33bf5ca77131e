"""The explicit engine's peak memory per *product state* (system states × Büchi states) on system files.

    .venv/bin/python benchmarks/explicit_product_bytes.py [--rows uniform:100000:A,grid:256:D,...]
    PYTHONPATH=OTHER_CHECKOUT .venv/bin/python benchmarks/explicit_product_bytes.py ...   # other code

``engine="auto"`` sends a system file (JSON, roads TOML, networkx) to the explicit engine while
its product, |Q| × |B| — known before any planning, an upper bound on the reachable part — is at
most ``symplan.engine_choice.EXPLICIT_PRODUCT_LIMIT``, because beyond it the explicit product
would not fit the memory a plan should take. This script measures that premise: each row
(family:size:mission) runs in its own process, builds the system (``uniform``/``geometric``:
the random systems of ``auto_unstructured.py``, testbed missions; ``grid``: a road grid built
state by state as a ``WeightedTS``, as a system file of it would load, lots density 1/4, the
grid missions), converts it to arrays outside the clock, then runs ``symplan.explicit.solve``
and records the growth of the process's peak RSS during it, per product state and per
reachable product state.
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


def instance(family: str, n: int, mission: str) -> tuple[object, object, object]:
    """Return (system, automaton, π) of a row."""
    from symplan.ltl.translate import translate

    if family == "grid":
        from symplan.systems.grid import explicit_system, grid_spec
        from symplan.workloads.grid_missions import mission as grid_mission

        m = grid_mission(mission)
        return explicit_system(grid_spec(n, seed=0, density="0.25")), translate(m.formula), m.pi
    import tomllib

    sys.path.insert(0, str(HERE))
    from symbolic_unstructured import random_system
    from symplan.ltl.parse import parse

    cases = tomllib.loads((ROOT / "encodings" / "missions.toml").read_text())["cases"]
    case = next(c for c in cases if c["case"] == mission)
    return random_system(n, 1 + n, 3, 5, 0.1, family), translate(parse(case["formula"])), parse("u1 | u2")


def child(row: str) -> dict[str, object]:
    from symplan.explicit import solve

    family, size, mission = row.split(":")
    system, automaton, pi = instance(family, int(size), mission)
    _ = system.arrays, system.integer_weights  # type: ignore[attr-defined]  # the caller's share
    before = peak_mb()
    cpu = time.process_time()
    lasso = solve(system, automaton, pi, "suffix")  # type: ignore[arg-type]
    cpu = time.process_time() - cpu
    grown = (peak_mb() - before) * 2**20
    full = system.num_states * automaton.num_states  # type: ignore[attr-defined]
    states, reachable = system.num_states, lasso.reachable_states  # type: ignore[attr-defined]
    return {"row": row, "states": states, "buchi": automaton.num_states,  # type: ignore[attr-defined]
            "product": full, "reachable": reachable, "cost": str(lasso.cost), "cpu_s": cpu,
            "procedure": lasso.stats.get("procedure"), "grown_mb": grown / 2**20,
            "bytes_per_product_state": grown / full, "bytes_per_reachable_state": grown / max(1, reachable)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", default=DEFAULT_ROWS, help="family:size:mission, comma-separated")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(args.child)))
        return
    import symplan

    print(f"code: {Path(symplan.__file__).parent}; {platform.machine()} python {platform.python_version()}, "
          f"load average {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    print("| system | states | Büchi | product states | reachable | procedure | C | solve CPU s | peak growth MB "
          "| bytes / product state | bytes / reachable state |")
    print("|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|")
    for row in args.rows.split(","):
        out = subprocess.run([sys.executable, str(Path(__file__)), "--child", row], capture_output=True, text=True,
                             env=dict(os.environ))
        if out.returncode:
            print(f"| {row} | failed: {(out.stderr.strip().splitlines() or ['?'])[-1][:120]} |")
            continue
        r = json.loads(out.stdout.strip().splitlines()[-1])
        print(f"| {r['row']} | {r['states']:,} | {r['buchi']} | {r['product']:,} | {r['reachable']:,} "
              f"| {r['procedure']} | {r['cost']} | {r['cpu_s']:.2f} | {r['grown_mb']:.0f} "
              f"| {r['bytes_per_product_state']:.0f} | {r['bytes_per_reachable_state']:.0f} |", flush=True)


if __name__ == "__main__":
    main()
