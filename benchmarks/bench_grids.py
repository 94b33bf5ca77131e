"""Regenerate the road-grid benchmark: run both engines, write the rows, the table and the plot.

    .venv/bin/python benchmarks/bench_grids.py                 # run everything (tens of minutes)
    .venv/bin/python benchmarks/bench_grids.py --replot        # table and plot from the recorded rows
    .venv/bin/python benchmarks/bench_grids.py --symbolic 8,16 --explicit 8,16 --mission A

Each run is one child process under a time and memory limit (``symplan.bench``); rows are
appended to ``benchmarks/results/grids-<mission>.jsonl`` as they complete, so an interrupted
benchmark keeps what it measured. Outputs, beside this script:

    results/grids-<tag>.jsonl   the rows (``symplan bench --json`` fields)
    results/grids-<tag>.md      the table, the same-run ratios explicit/symbolic, growth per doubling
    grids-<tag>.png             log-log wall time and peak RSS against system states, per engine

``<tag>`` is the mission, plus ``-aperiodic`` (``--length-period 0``) and ``-d<density>`` when
those differ from the defaults, so each regime keeps its own record.
"""

from __future__ import annotations

import argparse
import sys
from fractions import Fraction
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from symplan import numbers  # noqa: E402
from symplan.workloads.bench import check_agreement, format_table, run_all  # noqa: E402

DEFAULT_SYMBOLIC = "8,16,32,64,128,256,512,1024"
DEFAULT_EXPLICIT = "8,16,32,64,128,256"


def _sizes(text: str) -> list[int]:
    return [int(t) for t in text.split(",") if t.strip()]


def _load(path: Path) -> list[dict]:
    rows = []
    if path.exists():
        for line in path.read_text().splitlines():
            if line.strip():
                r = numbers.loads(line)
                if r.get("cost") is not None:
                    r["cost"] = numbers.to_fraction(r["cost"])
                for k, v in r.items():
                    if hasattr(v, "as_integer_ratio") and not isinstance(v, (int, Fraction)):
                        r[k] = float(v)
                rows.append(r)
    return rows


def _latest(rows: list[dict]) -> list[dict]:
    """Keep the last row of each (grid, engine): a re-run replaces the earlier measurement."""
    last = {}
    for r in rows:
        last[(r["grid"], r["engine"])] = r
    return sorted(last.values(), key=lambda r: (r["grid"], r["engine"] != "symbolic"))


def growth_per_doubling(rows: list[dict], engine: str, key: str = "seconds") -> list[tuple[int, float]]:
    """Return ``(N, t(N) / t(N/2))`` for consecutive sizes where the engine finished both."""
    ok = {r["grid"]: r[key] for r in rows if r["engine"] == engine and r["status"] == "ok"}
    return [(n, ok[n] / ok[n // 2]) for n in sorted(ok) if n // 2 in ok and ok[n // 2] > 0]


def markdown(rows: list[dict], title: str) -> str:
    lines = [f"{title}. `wall s`: the worker's build + translate + solve + verify time; `cpu s`: the "
             "child process's user + system CPU; RSS: the child's peak.", "",
             "| N | states | engine | status | cost | wall s | cpu s | peak RSS MB | product states | "
             "BDD nodes (largest set) | τ probes | agree |",
             "|---:|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        def c(k, fmt="{}", r=r):
            v = r.get(k)
            return "–" if v is None else fmt.format(v)
        cost = "–" if r.get("cost") is None else numbers.decimal_text(r["cost"]) or str(r["cost"])
        agree = {True: "yes", False: "**NO**"}.get(r.get("agree"), "–")
        status = r["status"] if r["status"] == "ok" else f"{r['status']} ({r.get('message') or ''})"
        lines.append(f"| {r['grid']} | {4 * r['grid'] ** 2:,} | {r['engine']} | {status} | {cost} | "
                     f"{c('seconds', '{:.2f}')} | {c('cpu_seconds', '{:.2f}')} | {c('peak_rss_mb', '{:.0f}')} | "
                     f"{c('product_states', '{:,}')} | {c('bdd_nodes', '{:,}')} | {c('tau_probes')} | {agree} |")
    lines += ["", "Same-run ratio explicit / symbolic wall time (> 1: symbolic faster):", ""]
    sym = {r["grid"]: r for r in rows if r["engine"] == "symbolic" and r["status"] == "ok"}
    exp = {r["grid"]: r for r in rows if r["engine"] == "explicit" and r["status"] == "ok"}
    for n in sorted(set(sym) & set(exp)):
        lines.append(f"- N = {n}: {exp[n]['seconds'] / sym[n]['seconds']:.2f}×"
                     f" (memory {exp[n]['peak_rss_mb'] / sym[n]['peak_rss_mb']:.1f}×)")
    both = sorted(set(sym) & set(exp))
    crossover = next((n for n in both if all(exp[k]["seconds"] > sym[k]["seconds"] for k in both if k >= n)), None)
    lines += ["", f"Crossover (symbolic faster at this and every larger size both finished): "
                  f"{'N = ' + str(crossover) if crossover else 'none measured'}", ""]
    for engine in ("symbolic", "explicit"):
        for key, what in (("seconds", "wall"), ("cpu_seconds", "CPU")):
            g = growth_per_doubling(rows, engine, key)
            if g:
                lines.append(f"- {engine}: {what} time × per doubling of N: "
                             + ", ".join(f"{n // 2}→{n}: {f:.1f}×" for n, f in g))
    return "\n".join(lines) + "\n"


def plot(rows: list[dict], title: str, path: Path) -> bool:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(11, 4.4))
    for engine, marker, color in (("symbolic", "o", "tab:blue"), ("explicit", "s", "tab:orange")):
        pts = sorted((4 * r["grid"] ** 2, r["seconds"], r["cpu_seconds"], r["peak_rss_mb"]) for r in rows
                     if r["engine"] == engine and r["status"] == "ok")
        if pts:
            xs = [p[0] for p in pts]
            ax_t.loglog(xs, [p[1] for p in pts], marker=marker, color=color, label=f"{engine} (wall)")
            ax_t.loglog(xs, [p[2] for p in pts], marker=marker, color=color, ls=":", mfc="none",
                        label=f"{engine} (CPU)")
            ax_m.loglog(xs, [p[3] for p in pts], marker=marker, color=color, label=engine)
        for r in rows:
            stopped = r["status"] in ("timeout", "memory") and not (r.get("message") or "").startswith("not run")
            if r["engine"] == engine and stopped:
                ax_t.axvline(4 * r["grid"] ** 2, color=color, lw=0.8, ls="--")
                ax_t.text(4 * r["grid"] ** 2, 1, f" {engine}: {r['status']}", color=color, fontsize=7, rotation=90,
                          transform=ax_t.get_xaxis_transform(), va="top")
    ax_t.set(xlabel="system states (4·N²)", ylabel="seconds", title="time")
    ax_m.set(xlabel="system states (4·N²)", ylabel="peak RSS (MB)", title="memory")
    fig.suptitle(title)
    for ax in (ax_t, ax_m):
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    return True


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mission", default="A")
    ap.add_argument("--symbolic", default=DEFAULT_SYMBOLIC, help="grid sizes for the symbolic engine")
    ap.add_argument("--explicit", default=DEFAULT_EXPLICIT, help="grid sizes for the explicit engine")
    ap.add_argument("--timeout", type=float, default=600.0)
    ap.add_argument("--memory-mb", type=int, default=8192)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--density", default="0.25")
    ap.add_argument("--length-period", type=int, default=8, help="0: every road length drawn independently")
    ap.add_argument("--replot", action="store_true", help="only rebuild the table and plot from the recorded rows")
    args = ap.parse_args()
    out_dir = HERE / "results"
    out_dir.mkdir(exist_ok=True)
    tag = args.mission + ("-aperiodic" if args.length_period == 0 else
                          f"-lp{args.length_period}" if args.length_period != 8 else "")
    tag += f"-d{args.density}" if args.density != "0.25" else ""
    title = (f"mission {args.mission}, lot density {args.density}, "
             + ("every road length drawn" if args.length_period == 0
                else f"lengths repeating every {args.length_period}"))
    rows_path = out_dir / f"grids-{tag}.jsonl"
    if not args.replot:
        with rows_path.open("a") as fh:
            def on_row(row):
                fh.write(numbers.dumps(row) + "\n")
                fh.flush()
                print(f"grid {row['grid']} {row['engine']}: {row['status']} {row['seconds']} s", file=sys.stderr,
                      flush=True)

            for engine, sizes in (("symbolic", args.symbolic), ("explicit", args.explicit)):
                if sizes:
                    run_all(_sizes(sizes), args.mission, [engine], seed=args.seed, density=args.density,
                            length_period=args.length_period, timeout=args.timeout,
                            memory_mb=args.memory_mb, on_row=on_row)
    rows = _latest(_load(rows_path))
    for r in rows:
        r["agree"] = None
    check_agreement(rows)
    table = markdown(rows, title)
    (out_dir / f"grids-{tag}.md").write_text(table)
    plotted = plot(rows, title, HERE / f"grids-{tag}.png")
    print(format_table(rows))
    print(table)
    if not plotted:
        print("(matplotlib is not installed: no plot)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
