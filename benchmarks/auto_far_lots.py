"""The far-lots regime: one gather lot and one upload lot at opposite corners of an N×N road grid.

    .venv/bin/python benchmarks/auto_far_lots.py [--missions A,D] [--sizes 16,32,64,128,256,512]
        [--explicit 16,32,64,128,256] [--timeout 120]

The optimal cost grows with N (every cycle crosses the grid twice), so the segment searches run
through ~N cost layers instead of a few. Road lengths repeat every 8 blocks. The symbolic,
explicit and auto engines in the same run; the table and a log-log plot replace the section
``far-lots`` of benchmarks/README.md.
"""

from __future__ import annotations

import argparse

from auto_runner import HERE, machine, plot, run_rows, table, write_section


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--missions", default="A,D")
    ap.add_argument("--sizes", default="16,32,64,128,256,512", help="sizes N for symbolic and auto")
    ap.add_argument("--explicit", default="16,32,64,128,256", help="sizes N for explicit")
    ap.add_argument("--timeout", type=float, default=120)
    args = ap.parse_args()
    sym = [int(x) for x in args.sizes.split(",")]
    exp = [int(x) for x in args.explicit.split(",")]
    requests = []
    for m in args.missions.split(","):
        for n in sorted(set(sym) | set(exp)):
            for engine in ("symbolic", "explicit", "auto"):
                if (n in exp) if engine == "explicit" else (n in sym):
                    requests.append({"family": "far-lots", "n": n, "mission": m, "engine": engine})
    rows = run_rows(requests, args.timeout)
    plot(rows, HERE / "auto-far-lots.png", "far lots: one gather, one upload lot at opposite corners")
    text = ("### Far lots: one gather and one upload lot at opposite corners (`benchmarks/auto_far_lots.py`)\n\n"
            f"{machine()}. Road lengths repeat every 8 blocks, cost C, timeout {args.timeout:g} s per run; CPU "
            "seconds of the engine's first solve, the explicit build included, as above.\n\n"
            f"{table(rows, 'N')}\n\n![far-lots](auto-far-lots.png)\n")
    write_section("far-lots", text)
    print(text)


if __name__ == "__main__":
    main()
