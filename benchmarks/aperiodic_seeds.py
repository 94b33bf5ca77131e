"""Aperiodic road grids over several seeds: the explicit and the symbolic engine, same run, one size.

    .venv/bin/python benchmarks/aperiodic_seeds.py [--n 512] [--missions A,B,D,F] [--seeds 0,1,2,3,4,5,6,7]
        [--timeout 300]

Every other aperiodic table uses seed 0, one grid; each seed draws another (its road lengths and
lots), and the two engines' times vary with it by an order of magnitude, the explicit engine's
more. Each cell is one ``auto_runner`` request (a fresh child, the first solve of an instance
built afresh, the explicit build inside the clock; best of up to 3 while they sum to under a
second), the two engines back to back. Prints one Markdown table with explicit / symbolic per
cell, then its least and largest ratio.
"""

from __future__ import annotations

import argparse

from auto_runner import run_one


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=512)
    ap.add_argument("--missions", default="A,B,D,F")
    ap.add_argument("--seeds", default="0,1,2,3,4,5,6,7")
    ap.add_argument("--timeout", type=float, default=300)
    args = ap.parse_args()
    head = ["seed", "mission", "C", "explicit s", "symbolic s", "explicit / symbolic"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    ratios = []
    for seed in (int(s) for s in args.seeds.split(",")):
        for mission in args.missions.split(","):
            rows = {e: run_one({"family": "grid", "n": args.n, "mission": mission, "engine": e, "length_period": 0,
                                "seed": seed}, args.timeout) for e in ("explicit", "symbolic")}
            ex, sy = rows["explicit"], rows["symbolic"]
            ok = ex["status"] == sy["status"] == "ok"
            if ok and ex["cost"] != sy["cost"]:
                raise SystemExit(f"the optima differ at seed {seed} mission {mission}: {rows}")
            ratio = ex["cpu_s"] / sy["cpu_s"] if ok else None
            if ratio is not None:
                ratios.append(ratio)
            cells = [f"{r['cpu_s']:.2f}" if r["status"] == "ok" else r["status"] for r in (ex, sy)]
            lines.append("| " + " | ".join([str(seed), mission, str(sy.get("cost", ex.get("cost", "—"))), cells[0],
                                            cells[1], f"{ratio:.1f}" if ratio is not None else "—"]) + " |")
            print(lines[-1], flush=True)
    print("\n".join(lines))
    if ratios:
        print(f"\nexplicit / symbolic: {min(ratios):.1f}–{max(ratios):.1f} over {len(ratios)} cells")


if __name__ == "__main__":
    main()
