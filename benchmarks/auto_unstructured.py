"""Unstructured systems (uniform random graphs, geometric road maps): symbolic, explicit and auto, same run.

    .venv/bin/python benchmarks/auto_unstructured.py [--families uniform,geometric] [--missions A,D]
        [--sizes 1000,10000,100000] [--symbolic 1000,10000] [--timeout 120]

The systems of ``symbolic_unstructured.py`` (seed 1 + n; 3 successors per state, weights 1–5, each
of g1 g2 g3 u1 u2 on 10 % of the states, π = u1 | u2), the testbed's missions A and D. Explicit and
auto run every size, symbolic the ``--symbolic`` ones (it is 10–60× slower here). The table replaces
the section ``unstructured`` of benchmarks/README.md.
"""

from __future__ import annotations

import argparse

from auto_runner import machine, run_rows, table, write_section


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--families", default="uniform,geometric")
    ap.add_argument("--missions", default="A,D")
    ap.add_argument("--sizes", default="1000,10000,100000", help="sizes for explicit and auto")
    ap.add_argument("--symbolic", default="1000,10000", help="sizes for symbolic")
    ap.add_argument("--timeout", type=float, default=120)
    args = ap.parse_args()
    sizes = [int(x) for x in args.sizes.split(",")]
    sym = [int(x) for x in args.symbolic.split(",")]
    sections = []
    for family in args.families.split(","):
        requests = []
        for m in args.missions.split(","):
            for n in sorted(set(sizes) | set(sym)):
                for engine in ("symbolic", "explicit", "auto"):
                    if (n in sym) if engine == "symbolic" else (n in sizes):
                        requests.append({"family": family, "n": n, "mission": m, "engine": engine})
        rows = run_rows(requests, args.timeout)
        sections.append(f"`{family}`:\n\n{table(rows, 'n')}\n")
    text = ("### Unstructured systems (`benchmarks/auto_unstructured.py`)\n\n"
            f"{machine()}. Cost C, timeout {args.timeout:g} s per run; CPU seconds of the engine's "
            "first solve (best of up to 3 systems built afresh outside the clock; the conversion to arrays "
            "inside).\n\n" + "\n".join(sections))
    write_section("unstructured", text)
    print(text)


if __name__ == "__main__":
    main()
