"""Road grids, periodic or aperiodic, missions A/B/D/F: the symbolic, explicit and auto engines, same run.

    .venv/bin/python benchmarks/auto_grids.py                       # periodic (road lengths repeat every 8)
    .venv/bin/python benchmarks/auto_grids.py --length-period 0     # aperiodic (every length drawn)
        [--missions A,B,D,F] [--symbolic 64,256,1024,4096] [--explicit 64,128,256] [--timeout 120]

Each run is a child process (``auto_runner``) under a time limit and 4 GiB; the table (CPU seconds
of the engine's solve, the same-run ratios explicit/symbolic and auto/faster) and a log-log plot
replace the section ``grids-periodic`` / ``grids-aperiodic`` of benchmarks/README.md.
"""

from __future__ import annotations

import argparse

from auto_runner import HERE, machine, plot, run_rows, table, write_section


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--length-period", type=int, default=8)
    ap.add_argument("--missions", default="A,B,D,F")
    ap.add_argument("--symbolic", default=None, help="sizes N for symbolic and auto")
    ap.add_argument("--explicit", default="64,128,256", help="sizes N for explicit")
    ap.add_argument("--timeout", type=float, default=120)
    args = ap.parse_args()
    periodic = args.length_period != 0
    sym = [int(x) for x in (args.symbolic or ("64,256,1024,4096" if periodic else "64,128,256,512")).split(",")]
    exp = [int(x) for x in args.explicit.split(",")]
    requests = []
    for m in args.missions.split(","):
        for n in sorted(set(sym) | set(exp)):
            for engine in ("symbolic", "explicit", "auto"):
                if (n in exp) if engine == "explicit" else (n in sym):
                    requests.append({"family": "grid", "n": n, "mission": m, "engine": engine,
                                     "length_period": args.length_period})
    rows = run_rows(requests, args.timeout)
    name = "grids-periodic" if periodic else "grids-aperiodic"
    plot(rows, HERE / f"auto-{name}.png", f"road grids, {'periodic' if periodic else 'aperiodic'} lengths")
    what = ("road lengths repeat every 8 blocks" if periodic else "every road length drawn independently")
    cmd = "benchmarks/auto_grids.py" + ("" if periodic else " --length-period 0")
    text = (f"### Road grids N×N, {what} (`{cmd}`)\n\n"
            f"{machine()}. Lot density 0.25, cost C, timeout {args.timeout:g} s per run. Seconds are CPU "
            "seconds of the engine's first solve (best of up to 3 fresh instances; the grid's explicit "
            "build is inside the clock, the encoding's construction and the plan's verification outside). "
            "`auto` runs the rule's choice; `auto / best` is its time over the faster "
            "engine's in the same run. A `timeout` or `memory` cell stops that engine at the larger sizes.\n\n"
            f"{table(rows, 'N')}\n\n![{name}](auto-{name}.png)\n")
    write_section(name, text)
    print(text)


if __name__ == "__main__":
    main()
