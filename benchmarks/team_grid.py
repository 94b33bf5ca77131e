"""Benchmark teams on road grids: 1, 2, 3 robots at distinct corners, both team engines.

    .venv/bin/python benchmarks/team_grid.py                       # robots 1,2,3 on grids 4,8,16,32
    .venv/bin/python benchmarks/team_grid.py --robots 2 --grid 4,8 --timeout 120
    .venv/bin/python benchmarks/team_grid.py --table     # the table from the recorded rows, no run

The rows are ``symplan bench --robots`` rows (``symplan.workloads.bench``): mission T — every
robot gathers infinitely often, π = upload by any robot — each run a child process under the
time and memory limits. They are appended to ``benchmarks/results/team-grid.jsonl`` as they
complete; the table and the same-run ratios explicit/symbolic (CPU seconds, where both finished)
are printed for ``benchmarks/team.md``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from symplan import numbers  # noqa: E402
from symplan.workloads.bench import TEAM_MISSION, TIMING_FIELDS, check_agreement, format_table, run_all  # noqa: E402


def _sizes(text: str) -> list[int]:
    return [int(t) for t in text.split(",") if t.strip()]


def ratios(rows: list[dict]) -> list[str]:
    """Return one line per (grid, robots) where both engines finished: explicit / symbolic CPU seconds."""
    out = []
    by_key: dict[tuple, dict[str, dict]] = {}
    for r in rows:
        by_key.setdefault((r["grid"], r["robots"]), {})[r["engine"]] = r
    for (grid, robots), pair in sorted(by_key.items()):
        s, e = pair.get("symbolic"), pair.get("explicit")
        if s and e and s["status"] == e["status"] == "ok":
            out.append(f"grid {grid}, {robots} robots: explicit/symbolic CPU = "
                       f"{e['cpu_seconds'] / s['cpu_seconds']:.2f} "
                       f"({e['cpu_seconds']:.2f} s / {s['cpu_seconds']:.2f} s)")
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", type=_sizes, default=[4, 8, 16, 32])
    ap.add_argument("--robots", type=_sizes, default=[1, 2, 3])
    ap.add_argument("--engines", default="symbolic,explicit")
    ap.add_argument("--timeout", type=float, default=600.0)
    ap.add_argument("--memory-mb", type=int, default=8000)
    ap.add_argument("--rows", type=Path, default=HERE / "results" / "team-grid.jsonl")
    ap.add_argument("--table", action="store_true", help="print the table of the rows recorded in --rows; run nothing")
    args = ap.parse_args()
    if args.table:
        rows = [numbers.loads(line) for line in args.rows.read_text(encoding="utf-8").splitlines() if line.strip()]
        for r in rows:  # JSON numbers come back as Decimal; measurements are floats, costs exact
            r.update({k: float(r[k]) for k in TIMING_FIELDS if r.get(k) is not None})
            r["cost"] = None if r.get("cost") is None else numbers.to_fraction(r["cost"])
        check_agreement(rows)
        print(format_table(rows))
        for line in ratios(rows):
            print(line)
        return 0
    args.rows.parent.mkdir(exist_ok=True)
    with open(args.rows, "a", encoding="utf-8") as f:
        def on_row(row: dict) -> None:
            f.write(numbers.dumps(row) + "\n")
            f.flush()
            print(f"grid {row['grid']} robots {row['robots']} {row['engine']}: {row['status']} "
                  f"cpu {row['cpu_seconds']} s, RSS {row['peak_rss_mb']} MB, team states {row['team_states']}",
                  file=sys.stderr, flush=True)

        rows = run_all(args.grid, TEAM_MISSION, args.engines.split(","), robots=args.robots, timeout=args.timeout,
                       memory_mb=args.memory_mb, on_row=on_row)
    print(format_table(rows))
    for line in ratios(rows):
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
