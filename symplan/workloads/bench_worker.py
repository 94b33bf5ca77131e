"""One benchmark run in its own process: build a grid, translate its mission, plan, report.

Run by ``symplan.workloads.bench`` as ``python -m symplan.workloads.bench_worker REQUEST_JSON [PARENT_PID]``
(given the parent's pid, it dies with that parent: ``symplan.parallel.lifetime``); it writes one JSON
object to stdout (the measured part of a benchmark row) and exits 0, also when the run fails in
an expected way (``status`` then says how). The parent owns the time limit and measures the
process from outside; this side measures the phases from inside.
"""

from __future__ import annotations

import json
import os
import resource
import sys
import time
from typing import TYPE_CHECKING, Any

from .. import numbers
from ..errors import Infeasible, ResourceLimit

if TYPE_CHECKING:
    from ..automata.buchi import Buchi
    from ..ltl.syntax import Formula
    from ..result import Lasso
    from ..systems.grid import GridSpec

#: Keys of an engine's ``Lasso.stats`` copied into the row, with the row field each feeds.
_STAT_KEYS = {
    "backend": "backend", "largest_set_nodes": "bdd_nodes", "relation_nodes": "relation_nodes",
    "probes": "tau_probes", "reordering": "reordering", "image_ops": "image_ops",
}


def _set_memory_limit(megabytes: int | None) -> None:
    if megabytes:
        limit = int(megabytes) * 1024 * 1024
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        # OpenBLAS reserves buffers per thread at import; under an address-space limit that alone
        # can fail or hang. The engines do no BLAS work, so one thread costs nothing.
        os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def _build(request: dict[str, Any]) -> tuple[Any, Any]:
    from ..systems.grid import grid_spec

    spec = grid_spec(request["grid"], request.get("m"), seed=request.get("seed", 0),
                     density=request.get("density", "0.25"), length_period=request.get("length_period", 8) or None)
    if request["engine"] == "explicit":  # the explicit system built from the grid by numpy, as auto builds it
        from ..systems.grid_ts import grid_ts

        return spec, grid_ts(spec)
    from ..symbolic.grid_encoding import grid_encoding

    return spec, grid_encoding(spec, **request.get("encoding", {}))


def _solve(request: dict[str, Any], system: Any, automaton: Buchi, pi: Formula) -> Lasso:
    cost = request.get("cost", "suffix")
    if request["engine"] == "explicit":
        from ..explicit import solve as solve_explicit

        return solve_explicit(system, automaton, pi, cost)
    if request["engine"] == "auto":
        # the rule's choice runs, with its options; a grid it gives the explicit engine is built
        # explicitly here, inside the timed solve
        from ..engine_choice import choose, explicit_form

        request = {**request, "engine": choose(system, automaton.num_states, cost).engine}
        if request["engine"] == "explicit":
            return _solve(request, explicit_form(system), automaton, pi)
    from ..symbolic import solve

    kwargs = {k: request[k] for k in ("backend",) if request.get(k)}
    if request.get("memory_mb"):  # CUDD's own ceiling below the process limit, to fail cleanly
        kwargs["max_memory"] = int(request["memory_mb"]) * 1024 * 1024 * 3 // 4
    return solve(system, automaton, pi, cost, **kwargs)


def _check(spec: GridSpec, task: Any, lasso: Lasso) -> list[str]:
    """Return why ``lasso`` is not a correct plan of ``task`` on the grid (``symplan.verify``, on a lazy view)."""
    from ..systems.grid import GridView
    from ..verify import check

    return check(GridView(spec), task.formula, task.pi, lasso)


def _team_formula(request: dict[str, Any]) -> tuple[str, str]:
    """Return the team run's mission and π as text (``symplan.workloads.bench``'s module docstring)."""
    from .bench import TEAM_MISSION
    from .grid_missions import mission

    if request["mission"] == TEAM_MISSION:
        return " & ".join(f"GF r{i + 1}.gather" for i in range(request["robots"])), "upload"
    task = mission(request["mission"])
    return task.text, task.pi_text


def _execute_team(request: dict[str, Any], row: dict[str, Any], wall0: float) -> None:
    """Plan a team of ``request["robots"]`` robots on the grid, one per corner; fill ``row``."""
    from ..systems.grid import GridView, explicit_system, grid_spec
    from ..team.plan import plan_team

    spec = grid_spec(request["grid"], request.get("m"), seed=request.get("seed", 0),
                     density=request.get("density", "0.25"), length_period=request.get("length_period", 8) or None)
    explicit = request["engine"] == "explicit"
    # The explicit engine reads every robot's edges anyway; the symbolic one encodes a grid arithmetically.
    robots = {f"r{i + 1}": (explicit_system if explicit else GridView)(spec.corner_start(i))
              for i in range(request["robots"])}
    row["system_states"] = spec.num_states
    row["build_seconds"] = time.perf_counter() - wall0
    formula, pi = _team_formula(request)
    options: dict[str, Any] = {}
    if explicit:  # the bench's time and memory limits decide where it stops, not the engine's work limits
        options.update(max_team_states=10**12, max_team_edges=10**13)
    else:
        options.update({k: request[k] for k in ("backend",) if request.get(k)})
        if request.get("memory_mb"):
            options["max_memory"] = int(request["memory_mb"]) * 1024 * 1024 * 3 // 4
    plan = plan_team(robots, formula, pi, engine=request["engine"], cost=request.get("cost", "suffix"), **options)
    seconds = plan.seconds
    row["translate_seconds"] = seconds.get("translate")
    row["solve_seconds"] = seconds.get("plan")
    row["verify_seconds"] = seconds.get("verify")
    row["verified"] = bool(plan.verified)
    row["status"] = "ok"
    row["cost"], row["cost_run"] = plan.cost, plan.cost_run
    row["buchi_states"] = plan.buchi_states
    row["team_states"] = plan.team_states
    row["product_states"] = plan.stats.get("product_states")
    row["reachable_states"] = plan.stats.get("reachable_product_states")
    row["cycle_length"] = len(plan.team_suffix)
    for key, field in _STAT_KEYS.items():
        if key in plan.stats and row.get(field) is None:
            row[field] = plan.stats[key]


def _execute_single(request: dict[str, Any], row: dict[str, Any], wall0: float) -> None:
    """Plan one robot on the grid with the single-robot engines; fill ``row``."""
    from .grid_missions import mission
    from ..ltl.translate import translate

    spec, system = _build(request)
    row["system_states"] = spec.num_states
    row["build_seconds"] = time.perf_counter() - wall0
    t = time.perf_counter()
    task = mission(request["mission"])
    automaton = translate(task.formula)
    row["buchi_states"] = len(automaton.names)
    row["product_states"] = spec.num_states * len(automaton.names)
    row["translate_seconds"] = time.perf_counter() - t
    t = time.perf_counter()
    lasso = _solve(request, system, automaton, task.pi)
    row["solve_seconds"] = time.perf_counter() - t
    t = time.perf_counter()
    faults = _check(spec, task, lasso)
    row["verify_seconds"] = time.perf_counter() - t
    if faults:
        raise RuntimeError(f"the plan fails verification: {'; '.join(faults)}")
    row["verified"] = True
    row["status"] = "ok"
    row["cost"] = lasso.cost
    row["cost_run"] = lasso.cost_run
    row["product_states"] = lasso.product_states or row["product_states"]
    row["reachable_states"] = lasso.reachable_states
    row["cycle_length"] = len(lasso.suffix)
    for key, field in _STAT_KEYS.items():
        if key in lasso.stats and row.get(field) is None:
            row[field] = lasso.stats[key]


def execute(request: dict[str, Any]) -> dict[str, Any]:
    """Run one (grid, mission, engine) request; return the measured fields of its row."""
    row: dict[str, Any] = {}
    try:
        # Imports first, outside the clock: the rows time the work, not Python's start-up.
        import importlib

        # auto may run either engine: both are imported here, so neither's import (scipy's for the
        # explicit one) is inside its clock, as it is not for a row that names its engine
        for name in (("engine_choice", "symbolic", "explicit") if request["engine"] == "auto"
                     else (request["engine"],)):
            importlib.import_module(f"symplan.{name}")
        importlib.import_module("symplan.workloads.grid_missions")
        importlib.import_module("symplan.ltl.translate")
        if request.get("robots"):
            # auto plans every team with the symbolic engine
            team_engine = "symbolic" if request["engine"] == "auto" else request["engine"]
            importlib.import_module(f"symplan.{team_engine}.team")
            importlib.import_module("symplan.team.plan")
    except MemoryError as err:
        return {"status": "memory", "message": f"out of memory while importing: {err}"}
    except (ImportError, OSError) as err:
        # A shared library that cannot be mapped under the address-space limit is out of memory too.
        status = "memory" if request.get("memory_mb") else "error"
        return {"status": status, "message": f"{type(err).__name__} while importing: {err}"}
    except Exception as err:
        return {"status": "error", "message": f"{type(err).__name__}: {err}"}
    wall0, cpu0 = time.perf_counter(), time.process_time()
    try:
        if request.get("robots"):
            _execute_team(request, row, wall0)
        else:
            _execute_single(request, row, wall0)
    except Infeasible as err:
        row.update(status="infeasible", message=str(err))
    except (MemoryError, ResourceLimit) as err:
        row.update(status="memory", message=str(err) or type(err).__name__)
    except Exception as err:  # a bench must record every failure as a row, never lose it
        row.update(status="error", message=f"{type(err).__name__}: {err}")
    row["seconds"] = time.perf_counter() - wall0
    row["cpu_seconds"] = time.process_time() - cpu0
    row["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    if request["engine"] == "explicit" and row.get("status") == "ok":
        row.setdefault("backend", None)
    return row


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) > 1:  # first, before any work: a worker never outlives the bench that started it
        from ..parallel.lifetime import die_with_parent

        die_with_parent(int(argv[1]))
    request = json.loads(argv[0])
    _set_memory_limit(request.get("memory_mb"))
    row = execute(request)
    sys.stdout.write(numbers.dumps(row) + "\n")
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
