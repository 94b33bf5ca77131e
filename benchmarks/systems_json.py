"""Time reading and writing road-grid systems as JSON: ``python benchmarks/systems_json.py``.

Usage: python benchmarks/systems_json.py [--sizes N ...] [--repeats K] [--before DIR]

For each N (default 64 and 256) the text of ``dumps_system(grid_system(N))`` (4·N² states, the
system ``symplan road grid N -o FILE.json`` writes) is written to a temporary file; a fresh
process then reads it with ``read_system`` K times (default 3) and writes it back with
``dumps_system``, and the least CPU seconds of each (``time.process_time``) are reported, with
the edges read per CPU second. With --before DIR the same runs also use the ``symplan`` package
of the checkout DIR (``PYTHONPATH=DIR``), alternating with this one's, so both columns come from
the same minutes of a shared machine.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# Run in a fresh process per checkout: read the file K times, keep the least CPU time, check the round trip.
_PROBE = """
import json, sys, time
from symplan.systems.json_io import dumps_system, read_system
text = open(sys.argv[1], encoding="utf-8").read()
read = dump = float("inf")
for _ in range(int(sys.argv[2])):
    t = time.process_time(); ts = read_system(text); read = min(read, time.process_time() - t)
    t = time.process_time(); back = dumps_system(ts); dump = min(dump, time.process_time() - t)
    del ts
if back != text:
    raise SystemExit("the round trip changed the text")
print(json.dumps({"read": read, "dump": dump}))
"""


def _run(path: str, repeats: int, checkout: Path) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=str(checkout))
    done = subprocess.run([sys.executable, "-c", _PROBE, path, str(repeats)], capture_output=True, text=True,
                          env=env, check=True, cwd=tempfile.gettempdir())
    result: dict[str, float] = json.loads(done.stdout)
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[64, 256])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--before", metavar="DIR", type=Path, help="a checkout whose symplan runs beside this one's")
    args = parser.parse_args()

    from symplan.systems.grid import grid_system
    from symplan.systems.json_io import dumps_system

    print(f"machine: {platform.machine()}, {multiprocessing.cpu_count()} cores, Python {platform.python_version()}, "
          f"load average {' '.join(f'{x:.1f}' for x in os.getloadavg())}, least CPU of {args.repeats} reads")
    print()
    columns = ["before: `read_system` CPU s", "before: edges/s"] if args.before else []
    columns += ["`read_system` CPU s", "edges/s", "`dumps_system` CPU s"]
    if args.before:
        columns.append("read after / before")
    print("| system | states | edges | JSON | " + " | ".join(columns) + " |")
    print("|---|---|---|---|" + "---|" * len(columns))
    for n in args.sizes:
        ts = grid_system(n)
        states, edges = ts.num_states, ts.num_edges
        text = dumps_system(ts)
        del ts
        with tempfile.NamedTemporaryFile("w", suffix=".json", encoding="utf-8", delete=False) as fh:
            fh.write(text)
        try:
            before = _run(fh.name, args.repeats, args.before) if args.before else None
            after = _run(fh.name, args.repeats, ROOT)
        finally:
            os.unlink(fh.name)
        cells = [] if before is None else [f"{before['read']:.3f}", f"{edges / before['read']:,.0f}"]
        cells += [f"{after['read']:.3f}", f"{edges / after['read']:,.0f}", f"{after['dump']:.3f}"]
        if before is not None:
            cells.append(f"{after['read'] / before['read']:.2f}")
        print(f"| {n}×{n} road grid | {states:,} | {edges:,} | {len(text) / 1e6:.1f} MB | " + " | ".join(cells) + " |",
              flush=True)


if __name__ == "__main__":
    main()
