"""Whole-process start-up: CPU and wall seconds of short symplan commands, and JSON load rates.

Usage: python benchmarks/startup.py [--runs K] [--hide-networkx] [--before DIR] [--only NAME]

Each command runs K times (default 7) as a fresh process; the table gives the least and the
median wall-clock seconds and the least CPU seconds (user + system, from the kernel's child
accounting, which other jobs on a shared machine disturb far less than wall clock). With
--hide-networkx every command runs as if networkx were not installed (dd imports networkx when
it is, ~0.1-0.3 s, which a plain `pip install symplan` does not pay). Then read_system is timed
on a 40x40 grid system (6,400 states) and a 92x92 one (100,464 edges), best CPU time of 5.
With --before DIR each command also runs against the ``symplan`` package of the checkout DIR
(``PYTHONPATH=DIR``), the two alternating run by run, so both columns come from the same minutes
of the shared machine; --only NAME (a substring of a command's name) runs just those commands.
Commands run with Python's bytecode cache on, as an installed package has it (an environment's
PYTHONDONTWRITEBYTECODE is dropped for them).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TESTBED = str(ROOT / "encodings" / "testbed" / "ts.json")
CASE_E = ("((!g1 & !g2) U g3) & G (g3 -> X ((!g2 & !g3) U (g1 & X ((!g1 & !g3) U (g2 & X ((!g1 & !g2) U g3)))))) "
          "& G ((u1 | u2) -> X ((!u1 & !u2) U (g1 | g2 | g3))) & G ((g1 | g2 | g3) -> X (!(g1 | g2 | g3) U (u1 | u2))) "
          "& GF (u1 | u2)")
COMMANDS = {
    "python -c pass": ["-c", "pass"],
    "import symplan": ["-c", "import symplan"],
    "import symplan.cli": ["-c", "import symplan.cli"],
    "symplan --help": ["-m", "symplan", "--help"],
    "symplan translate -f <case E>": ["-m", "symplan", "translate", "-f", CASE_E],
    "symplan plan testbed case A (default: --engine auto)": ["-m", "symplan", "plan", TESTBED,
                                                             "-f", "GF (g1 | g2 | g3)", "--pi", "u1 | u2"],
    "symplan plan testbed case A (symbolic)": ["-m", "symplan", "plan", TESTBED, "-f", "GF (g1 | g2 | g3)",
                                               "--pi", "u1 | u2", "--engine", "symbolic"],
    "symplan plan testbed case A (explicit)": ["-m", "symplan", "plan", TESTBED, "-f", "GF (g1 | g2 | g3)",
                                               "--pi", "u1 | u2", "--engine", "explicit"],
}
_HIDE = "import sys, runpy; sys.modules['networkx'] = None; sys.argv = sys.argv[1:]; "


def _argv(args: list[str], hide: bool) -> list[str]:
    if not hide:
        return [sys.executable, *args]
    if args[0] == "-c":
        return [sys.executable, "-c", _HIDE + args[1], "x"]
    return [sys.executable, "-c", _HIDE + "runpy.run_module('symplan', run_name='__main__')", "symplan", *args[2:]]


def _time(argv: list[str], path: str | None = None) -> tuple[float, float]:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    if path is not None:
        env["PYTHONPATH"] = path
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(argv, stdout=subprocess.DEVNULL, check=True, cwd=tempfile.gettempdir(), env=env)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _load_rates() -> list[str]:
    """read_system on the grids of `symplan road grid 40` and `92` (the same text: dumps_system of bench's grid)."""
    from symplan.systems.grid import explicit_system, grid_spec
    from symplan.systems.json_io import dumps_system, read_system

    rows = []
    for n in (40, 92):
        text = dumps_system(explicit_system(grid_spec(n)))
        best = raw = float("inf")
        for _ in range(5):
            t = time.process_time()
            json.loads(text)
            raw = min(raw, time.process_time() - t)
            t = time.process_time()
            ts = read_system(text)
            best = min(best, time.process_time() - t)
        rows.append(f"| {n}x{n} grid | {ts.num_states:,} | {ts.num_edges:,} | {len(text) / 1e6:.1f} MB | "
                    f"{best:.3f} | {ts.num_edges / best:,.0f} | {raw:.3f} |")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--hide-networkx", action="store_true")
    parser.add_argument("--before", metavar="DIR", help="a checkout whose symplan runs beside this one's")
    parser.add_argument("--only", metavar="NAME", help="only the commands whose name contains NAME")
    args = parser.parse_args()
    print(f"machine: {platform.machine()}, {multiprocessing.cpu_count()} cores, Python {platform.python_version()}, "
          f"networkx {'hidden' if args.hide_networkx else 'as installed'}, {args.runs} runs each")
    print()
    if args.before is None:
        print("| command | wall s (least) | wall s (median) | CPU s (least) |")
        print("|---|---|---|---|")
    else:
        print("| command | before: wall s (least / median) | before: CPU s (least) "
              "| after: wall s (least / median) | after: CPU s (least) | CPU after / before |")
        print("|---|---|---|---|---|---|")
    for name, cmd in COMMANDS.items():
        if args.only is not None and args.only not in name:
            continue
        argv = _argv(cmd, args.hide_networkx)
        if args.before is None:
            runs = [_time(argv) for _ in range(args.runs)]
            walls = [w for w, _ in runs]
            print(f"| `{name}` | {min(walls):.3f} | {statistics.median(walls):.3f} | {min(c for _, c in runs):.3f} |",
                  flush=True)
            continue
        old, new = [], []
        for _ in range(args.runs):
            old.append(_time(argv, args.before))
            new.append(_time(argv))
        cells = []
        for runs in (old, new):
            walls = [w for w, _ in runs]
            cells.append(f"{min(walls):.3f} / {statistics.median(walls):.3f} | {min(c for _, c in runs):.3f}")
        ratio = min(c for _, c in new) / min(c for _, c in old)
        print(f"| `{name}` | {cells[0]} | {cells[1]} | {ratio:.2f} |", flush=True)
    if args.only is not None:
        return
    print()
    print("| system | states | edges | JSON | read_system CPU s | edges/s | json.loads alone CPU s |")
    print("|---|---|---|---|---|---|---|")
    for row in _load_rates():
        print(row, flush=True)


if __name__ == "__main__":
    main()
