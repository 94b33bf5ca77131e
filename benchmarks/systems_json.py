"""Time reading and writing road-grid systems as JSON: ``python benchmarks/systems_json.py``.

Usage: python benchmarks/systems_json.py [--sizes N ...] [--random N] [--repeats K] [--before DIR]

For each N (default 16, 64 and 256) the text of ``dumps_system(grid_system(N))`` (4·N² states,
the system ``symplan road grid N -o FILE.json`` writes) is written to a temporary file, and a
seeded random system of --random states (default 100,000; 0 for none) as a file written without
care would be: three successors per state, decimal weights (``2.54``), no positions, the edges
shuffled. A fresh process reads each file with ``read_system`` K times (default 3) and writes the
system back with ``dumps_system``; the least CPU seconds of each (``time.process_time``) are
reported, with the edges read per CPU second. With --before DIR the same runs also use the ``symplan`` package
of the checkout DIR (``PYTHONPATH=DIR``), alternating with this one's, so both columns come from
the same minutes of a shared machine.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import platform
import random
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
if read_system(back) != read_system(text):
    raise SystemExit("the round trip changed the system")
print(json.dumps({"read": read, "dump": dump}))
"""


def _run(path: str, repeats: int, checkout: Path) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=str(checkout))
    done = subprocess.run([sys.executable, "-c", _PROBE, path, str(repeats)], capture_output=True, text=True,
                          env=env, check=True, cwd=tempfile.gettempdir())
    result: dict[str, float] = json.loads(done.stdout)
    return result


def _random(n: int, seed: int = 1) -> str:
    """A system as a file written without care: decimal weights, edges in no order, no positions."""
    rng = random.Random(seed)
    names = [f"s{i}" for i in range(n)]
    states = {name: {"props": rng.sample(["a", "b", "c"], rng.randint(0, 1))} for name in names}
    weights = [f"{rng.randint(100, 999) / 100}" for _ in range(200)]
    edges = [{"from": names[u], "to": names[v], "weight": float(rng.choice(weights))}
             for u in range(n) for v in sorted(set(rng.sample(range(n), 3)))]
    rng.shuffle(edges)
    return json.dumps({"initial": names[0], "states": states, "edges": edges}, indent=1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[16, 64, 256])
    parser.add_argument("--random", type=int, default=100_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--before", metavar="DIR", type=Path, help="a checkout whose symplan runs beside this one's")
    args = parser.parse_args()

    from symplan.systems.grid import grid_system
    from symplan.systems.json_io import dumps_system

    print(f"machine: {platform.machine()}, {multiprocessing.cpu_count()} cores, Python {platform.python_version()}, "
          f"load average {' '.join(f'{x:.1f}' for x in os.getloadavg())}, least CPU of {args.repeats} reads")
    print()
    if args.before:
        columns = ["`read_system` before: CPU s (edges/s)", "after: CPU s (edges/s)", "after / before",
                   "`dumps_system` before: CPU s", "after: CPU s"]
    else:
        columns = ["`read_system` CPU s", "edges/s", "`dumps_system` CPU s"]
    print("| system | states | edges | JSON | " + " | ".join(columns) + " |")
    print("|---|---|---|---|" + "---|" * len(columns))
    texts = [(f"{n}×{n} road grid", lambda n=n: dumps_system(grid_system(n))) for n in args.sizes]
    if args.random:
        texts.append((f"random, {args.random:,} states, decimal weights, shuffled", lambda: _random(args.random)))
    for label, make in texts:
        text = make()
        doc = json.loads(text)
        states, edges = len(doc["states"]), len(doc["edges"])
        del doc
        with tempfile.NamedTemporaryFile("w", suffix=".json", encoding="utf-8", delete=False) as fh:
            fh.write(text)
        try:
            before = _run(fh.name, args.repeats, args.before) if args.before else None
            after = _run(fh.name, args.repeats, ROOT)
        finally:
            os.unlink(fh.name)
        if before is None:
            cells = [f"{after['read']:.3f}", f"{edges / after['read']:,.0f}", f"{after['dump']:.3f}"]
        else:
            cells = [f"{before['read']:.3f} ({edges / before['read']:,.0f})",
                     f"{after['read']:.3f} ({edges / after['read']:,.0f})", f"{after['read'] / before['read']:.2f}",
                     f"{before['dump']:.3f}", f"{after['dump']:.3f}"]
        print(f"| {label} | {states:,} | {edges:,} | {len(text) / 1e6:.1f} MB | " + " | ".join(cells) + " |",
              flush=True)


if __name__ == "__main__":
    main()
