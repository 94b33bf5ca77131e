"""One benchmark run (a family, a size, a mission, an engine) in a child process, and the tables of many.

The family scripts (``auto_grids.py``, ``auto_far_lots.py``, ``auto_unstructured.py``) call
``run_rows``: each run is ``python benchmarks/auto_runner.py '<json request>'`` under a time limit,
so a run that is too slow or too large is a row of status ``timeout``/``memory`` and the table goes
on. The child builds the instance (not timed), plans it with the engine (timed: CPU and wall
seconds of ``solve``) and the process's peak RSS, verifies the plan with ``symplan.verify`` (not
timed) and prints one JSON row. Each timed solve is the *first* solve of an instance built afresh
— what a user pays who builds a system once and plans it once: the explicit engine's conversion
of a ``WeightedTS`` to arrays is inside it, and a road grid reaches the explicit engine as the
explicit system built from the grid inside the clock (``symplan.engine_choice.explicit_form``),
in the ``explicit`` rows and where ``auto`` chose that engine alike. The row keeps the best of
up to 3 such first solves while they sum to under a second. Both engines are imported before
the clock, so ``auto`` is the rule with both loaded (its start-up rule, which weighs the
explicit engine's import, does not apply). ``auto`` is ``symplan.engine_choice``'s rule; its
row names the engine it ran.

``write_section`` puts a table between ``<!-- NAME:start -->`` and ``<!-- NAME:end -->`` in
``benchmarks/README.md`` (appending the section when it is new), so each script regenerates its
own part and leaves the others alone.
"""

from __future__ import annotations

import json
import os
import re
import resource
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Any, Iterable

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
README = HERE / "README.md"
ENGINES = ("symbolic", "explicit", "auto")
#: A run's address-space ceiling: a run that needs more fails as ``memory`` instead of swapping
#: the shared machine.
MEMORY_MB = 4096


# -- the child ------------------------------------------------------------------------------------
def _grid_spec(req: dict[str, Any]):
    from symplan.systems.grid import grid_spec

    period = req.get("length_period", 8)
    spec = grid_spec(req["n"], seed=req.get("seed", 0), density=req.get("density", "0.25"),
                     length_period=period or None)
    if req["family"] == "far-lots":
        # one gather lot and one upload lot, at opposite corners: the lot pattern's period is the
        # whole grid (a power of two), so each occurs once and the optimal cost grows with N
        n = req["n"]
        spec = replace(spec, period=n, pattern=((0, 0, 3, "gather"), (n - 1, n - 1, 0, "upload")))
    return spec


def _instance(req: dict[str, Any]):
    """Return (system for the engine, system for verification, automaton, formula, pi)."""
    from symplan.ltl.translate import translate
    from symplan.verify import specification

    family = req["family"]
    if family in ("grid", "far-lots"):
        from symplan.symbolic.grid_encoding import grid_encoding
        from symplan.systems.grid import GridView
        from symplan.workloads.grid_missions import mission

        spec = _grid_spec(req)
        m = mission(req["mission"])
        # every engine gets the grid; the explicit one's build from it is timed (``child``)
        return grid_encoding(spec), GridView(spec), translate(specification(m.formula, m.pi)), m.formula, m.pi
    sys.path.insert(0, str(HERE))
    import tomllib

    from symbolic_unstructured import random_system
    from symplan.ltl.parse import parse

    cases = tomllib.loads((ROOT / "encodings" / "missions.toml").read_text())["cases"]
    case = next(c for c in cases if c["case"] == req["mission"])
    formula, pi = parse(case["formula"]), parse("u1 | u2")
    ts = random_system(req["n"], req.get("seed", 1) + req["n"], 3, 5, 0.1, family)
    return ts, ts, translate(specification(formula, pi)), formula, pi


def child(req: dict[str, Any]) -> dict[str, Any]:
    import symplan.explicit  # imports first: the rows time the planning, not Python's start-up
    import symplan.symbolic
    from symplan.engine_choice import choose, explicit_form
    from symplan.verify import check

    row: dict[str, Any] = {k: req[k] for k in ("family", "n", "mission", "engine")}
    row["length_period"] = req.get("length_period", 8)
    cost = req.get("cost", "suffix")
    # best of up to 3 while the runs are short (a tenth of a second is mostly noise on a shared
    # machine), each the first solve of an instance built afresh (outside the clock): nothing an
    # earlier solve converted or cached (WeightedTS.arrays, integer_weights) is reused
    best_cpu = best_wall = float("inf")
    spent = 0.0
    for _ in range(3):
        system, view, automaton, formula, pi = _instance(req)
        engine = req["engine"]
        if engine == "auto":
            choice = choose(system, automaton.num_states, cost)
            engine, row["ran"], row["reason"] = choice.engine, choice.engine, choice.reason
        solve = symplan.symbolic.solve if engine == "symbolic" else symplan.explicit.solve
        cpu, wall = time.process_time(), time.perf_counter()
        # a grid reaches the explicit engine as the explicit system built from it, inside the clock,
        # whether the rule chose that engine or the row names it: both pay the build alike
        lasso = solve(explicit_form(system) if engine == "explicit" else system, automaton, pi, cost)
        took = time.process_time() - cpu
        best_cpu, best_wall = min(best_cpu, took), min(best_wall, time.perf_counter() - wall)
        spent += took
        if spent > 1.0:
            break
    row["states"], row["buchi"] = system.num_states, automaton.num_states
    row["cpu_s"], row["wall_s"] = best_cpu, best_wall
    row["rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    faults = check(view, formula, pi, lasso)
    if faults:
        raise SystemExit(f"the plan fails verification: {'; '.join(faults)}")
    row["cost"], row["cost_run"] = str(lasso.cost), str(lasso.cost_run)
    row["status"] = "ok"
    return row


# -- the parent -----------------------------------------------------------------------------------
def run_one(req: dict[str, Any], timeout: float) -> dict[str, Any]:
    """Run ``req`` in a child under ``timeout`` seconds and ``MEMORY_MB``; return its row."""
    base = ({k: req.get(k) for k in ("family", "n", "mission", "engine")}
            | {"length_period": req.get("length_period", 8)})

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_MB * 2**20, MEMORY_MB * 2**20))

    env = dict(os.environ, PYTHONPATH=str(ROOT), OMP_NUM_THREADS="1")
    try:
        proc = subprocess.run([sys.executable, str(Path(__file__)), json.dumps(req)], capture_output=True,
                              text=True, timeout=timeout, env=env, preexec_fn=limit, cwd=ROOT)
    except subprocess.TimeoutExpired:
        return base | {"status": "timeout", "message": f"over {timeout:g} s"}
    if proc.returncode != 0:
        tail = (proc.stderr.strip().splitlines() or ["?"])[-1]
        status = "memory" if "MemoryError" in tail or "ResourceLimit" in tail or "memory" in tail else "error"
        return base | {"status": status, "message": tail[:160]}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def run_rows(requests: Iterable[dict[str, Any]], timeout: float, skip_after_failure: bool = True) -> list[dict]:
    """Run the requests in order; an engine that failed at a size is not run at larger sizes of its group."""
    rows, failed = [], set()
    for req in requests:
        group = (req["family"], req.get("length_period", 8), req["mission"], req["engine"])
        if skip_after_failure and group in failed:
            continue
        row = run_one(req, timeout)
        print(f"  {row['family']} n={row['n']} {row['mission']} {row['engine']}: {row['status']} "
              f"{row.get('cpu_s', 0):.2f} s", file=sys.stderr, flush=True)
        rows.append(row)
        if row["status"] != "ok":
            failed.add(group)
    return rows


def run_in_tree(code: str, arg: str, tree: Path, timeout: float) -> dict[str, Any]:
    """Run ``python -c code arg`` importing ``symplan`` from ``tree``; return its last JSON line plus ``status``.

    ``code`` must import ``symplan.symbolic as S``: the child asserts it came from ``tree``, so a
    before/after comparison cannot silently time the same code twice. ``status`` is ``ok``,
    ``timeout`` or ``error: <the child's last stderr line>``.
    """
    env = dict(os.environ, PYTHONPATH=f"{tree}{os.pathsep}{os.environ.get('PYTHONPATH', '')}")
    code += f"\nassert S.__file__.startswith({str(tree)!r}), S.__file__\n"
    try:
        # run from benchmarks/: ``python -c`` puts the working directory first on sys.path, and the
        # checkout's root there would shadow the tree asked for
        out = subprocess.run([sys.executable, "-c", code, arg], env=env, cwd=HERE, timeout=timeout,
                             capture_output=True, text=True, check=True)
    except subprocess.TimeoutExpired:
        return {"status": "timeout"}
    except subprocess.CalledProcessError as e:
        return {"status": "error: " + (e.stderr.strip().splitlines() or ["?"])[-1][:160]}
    return json.loads(out.stdout.strip().splitlines()[-1]) | {"status": "ok"}


def _cell(row: dict | None) -> str:
    if row is None:
        return "—"
    if row["status"] != "ok":
        return row["status"]
    return f"{row['cpu_s']:.2f}"


def table(rows: list[dict], size_label: str) -> str:
    """Return a Markdown table: one line per (mission, size), CPU s per engine, and the same-run ratios."""
    by = {(r["mission"], r["n"], r["engine"]): r for r in rows}
    keys = sorted({(r["mission"], r["n"]) for r in rows})
    out = [f"| mission | {size_label} | states | Büchi | C | symbolic s | explicit s | auto s (ran) | "
           "explicit / symbolic | auto / best |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for mission, n in keys:
        s, e, a = (by.get((mission, n, eng)) for eng in ENGINES)
        any_ok = next((r for r in (s, e, a) if r is not None and r["status"] == "ok"), None)
        states = next((r["states"] for r in (s, e, a) if r is not None and "states" in r), "")
        buchi = next((r["buchi"] for r in (s, e, a) if r is not None and "buchi" in r), "")
        costs = {r["cost"] for r in (s, e, a) if r is not None and r["status"] == "ok"}
        if len(costs) > 1:
            raise SystemExit(f"the engines disagree on the cost at {mission} {n}: {costs}")
        ok = {k: r["cpu_s"] for k, r in (("s", s), ("e", e), ("a", a)) if r is not None and r["status"] == "ok"}
        ratio = f"{ok['e'] / ok['s']:.2f}" if "s" in ok and "e" in ok and ok["s"] > 0 else "—"
        best = min((v for k, v in ok.items() if k != "a"), default=None)
        auto_ratio = f"{ok['a'] / best:.2f}" if "a" in ok and best else "—"
        ran = f" ({a['ran']})" if a is not None and a.get("ran") else ""
        shown = f"{states:,}" if isinstance(states, int) else str(states)
        out.append(f"| {mission} | {n} | {shown} | {buchi} | {any_ok['cost'] if any_ok else '—'} | {_cell(s)} | "
                   f"{_cell(e)} | {_cell(a)}{ran} | {ratio} | {auto_ratio} |")
    return "\n".join(out)


def plot(rows: list[dict], path: Path, title: str) -> None:
    """Write a log-log plot of CPU seconds against system states, one line per (mission, engine)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    groups: dict[tuple[str, str], list[tuple[int, float]]] = {}
    for r in rows:
        if r["status"] == "ok":
            groups.setdefault((r["mission"], r["engine"]), []).append((r["states"], max(r["cpu_s"], 1e-3)))
    styles = {"symbolic": "-", "explicit": "--", "auto": ":"}
    for (mission, engine), pts in sorted(groups.items()):
        pts.sort()
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], styles[engine], marker="o", ms=3,
                  label=f"{mission} {engine}")
    ax.set_xlabel("system states")
    ax.set_ylabel("CPU seconds (solve)")
    ax.set_title(title)
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_section(name: str, text: str) -> None:
    """Replace (or append) the section ``name`` of benchmarks/README.md with ``text``."""
    start, end = f"<!-- {name}:start -->", f"<!-- {name}:end -->"
    body = f"{start}\n{text.rstrip()}\n{end}"
    doc = README.read_text(encoding="utf-8") if README.exists() else "# Benchmarks\n"
    pattern = re.compile(re.escape(start) + ".*?" + re.escape(end), re.S)
    doc = pattern.sub(lambda _m: body, doc) if pattern.search(doc) else doc.rstrip() + "\n\n" + body + "\n"
    README.write_text(doc, encoding="utf-8")


def machine() -> str:
    """One line naming the machine and the load it ran under."""
    import platform

    cpus = os.cpu_count()
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    return (f"{platform.machine()} {cpus} cores, Python {platform.python_version()}, load average {load} "
            f"(shared machine), {time.strftime('%Y-%m-%d', time.gmtime())}")


if __name__ == "__main__":
    print(json.dumps(child(json.loads(sys.argv[1]))))
