"""``symplan bench``: every run gives a row, engines are cross-checked, limits are reported, bad input exits 2."""

from __future__ import annotations

import csv
import io
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from symplan.cli import main  # noqa: E402
from symplan.workloads.bench import ROW_FIELDS, TIMING_FIELDS, BenchRun, run_all, run_one  # noqa: E402
from tests.procs import cmdline, marked, marked_env  # noqa: E402


def outcome(rows: list[dict]) -> str:
    """The rows as JSON without what measures a run (times, memory): what must not depend on where it ran."""
    from symplan import numbers

    return numbers.dumps([{k: v for k, v in r.items() if k not in TIMING_FIELDS} for r in rows])


def test_both_engines_finish_agree_and_report_sizes():
    rows = run_all([4, 6], "B", ["symbolic", "explicit"], seed=1, timeout=120)
    assert [(r["grid"], r["engine"]) for r in rows] == [
        (4, "symbolic"), (4, "explicit"), (6, "symbolic"), (6, "explicit")]
    for r in rows:
        assert r["status"] == "ok", r["message"]
        assert r["agree"] is True
        assert r["system_states"] == 4 * r["grid"] ** 2
        assert r["product_states"] == r["system_states"] * r["buchi_states"]
        assert r["cost"] > 0 and r["seconds"] > 0 and r["cpu_seconds"] > 0 and r["peak_rss_mb"] > 0
    assert rows[0]["cost"] == rows[1]["cost"] and rows[2]["cost"] == rows[3]["cost"]
    symbolic = rows[0]
    assert symbolic["backend"] in ("cudd", "autoref") and symbolic["bdd_nodes"] > 0 and symbolic["tau_probes"] >= 1


def test_an_auto_row_has_both_engines_imported_before_its_clock():
    # A fresh worker: were only the symbolic engine imported, the rule's start-up reason (the
    # explicit engine not loaded yet) would send this small aperiodic grid to the symbolic engine
    # and time scipy's import inside the solve had it not.
    request = {"grid": 8, "length_period": 0, "mission": "A", "engine": "auto"}
    proc = subprocess.run([sys.executable, "-m", "symplan.workloads.bench_worker", json.dumps(request)],
                          capture_output=True, text=True, check=True, cwd=ROOT, timeout=120)
    row = json.loads(proc.stdout)
    assert row["status"] == "ok" and row["verified"] and row["backend"] == "scipy"  # the explicit engine ran


def test_a_run_over_its_time_limit_is_killed_and_reported_as_timeout():
    row = run_one(BenchRun(grid=64, mission="D", engine="explicit", timeout=0.2))
    assert row["status"] == "timeout"
    assert "time limit" in row["message"] and row["cost"] is None
    assert 0.2 <= row["seconds"] < 30


def test_a_run_over_its_memory_limit_is_reported_as_memory():
    # 256²: the explicit engine's int32 product plans 128² within 250 MB now
    row = run_one(BenchRun(grid=256, mission="A", engine="explicit", timeout=60, memory_mb=250))
    assert row["status"] == "memory", row["message"]


def test_after_a_timeout_larger_grids_are_listed_not_run(tmp_path):
    rows_file = tmp_path / "rows.jsonl"
    code = main(["bench", "--grid", "16,8", "--engines", "explicit", "--timeout", "0.05",
                 "--rows", str(rows_file), "--json"])
    assert code == 0
    written = [json.loads(line) for line in rows_file.read_text().splitlines()]
    assert [(r["grid"], r["status"]) for r in written] == [(8, "timeout"), (16, "timeout")]
    assert written[1]["message"].startswith("not run")


def test_json_and_csv_rows_have_the_documented_fields(capsys):
    assert main(["bench", "--grid", "4", "--mission", "F", "--engines", "explicit", "--json"]) == 0
    captured = capsys.readouterr()
    rows = json.loads(captured.out)
    assert len(rows) == 1 and set(ROW_FIELDS) <= set(rows[0])
    for key in ("grid", "engine", "status", "cost", "seconds", "cpu_seconds", "peak_rss_mb",
                "system_states", "product_states", "backend"):
        assert key in rows[0]
    assert rows[0]["status"] == "ok" and rows[0]["mission"] == "F"
    assert captured.err == ""  # --json and stderr not a terminal: no progress

    assert main(["bench", "--grid", "4", "--engines", "explicit", "--csv"]) == 0
    captured = capsys.readouterr()
    assert "[1/1] grid 4 explicit: ok" in captured.err  # a log gets one line per row
    table = list(csv.DictReader(io.StringIO(captured.out)))
    assert list(table[0]) == list(ROW_FIELDS) and table[0]["status"] == "ok" and table[0]["grid"] == "4"


@pytest.mark.parametrize("args,message", [
    (["--grid", "0"], "impossible"), (["--grid", "8,-2"], "impossible"), (["--grid", "1"], "impossible"),
    (["--grid", "8,x"], "not an integer"), (["--grid", "2.5"], "not an integer"),
    (["--grid", "8", "--density", "0"], "outside"), (["--grid", "8", "--density", "1.01"], "outside"),
    (["--grid", "8", "--density", "lots"], "not a number"),
    (["--grid", "8", "--mission", "Z"], "unknown grid mission"),
    (["--grid", "8", "--engines", "symbolic,quantum"], "unknown engine"),
    (["--grid", "8", "--timeout", "0"], "positive"), (["--grid", "8", "--length-period", "3"], "power of two"),
    (["--grid", "8", "--robots", "0"], "impossible"), (["--grid", "8", "--robots", "2,5"], "impossible"),
    (["--grid", "8", "--robots", "two"], "not an integer"), (["--grid", "8", "--mission", "T"], "team mission"),
    (["--grid", "8", "--robots", "2", "--mission", "Z"], "unknown grid mission"),
])
def test_bad_input_exits_2_with_a_one_line_message(args, message, capsys):
    assert main(["bench", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1


def test_team_rows_plan_robots_at_distinct_corners_with_both_team_engines():
    rows = run_all([4], "T", ["symbolic", "explicit"], robots=[2, 1], seed=1, timeout=120)
    assert [(r["robots"], r["engine"]) for r in rows] == [
        (1, "symbolic"), (1, "explicit"), (2, "symbolic"), (2, "explicit")]
    for r in rows:
        assert r["status"] == "ok" and r["verified"] is True and r["agree"] is True, r["message"]
        assert r["system_states"] == 64 and r["team_states"] > 0 and r["mission"] == "T"
    one, two = rows[0], rows[2]
    assert rows[1]["team_states"] == one["team_states"] and rows[3]["team_states"] == two["team_states"]
    assert two["team_states"] > one["team_states"] and two["cost"] <= one["cost"]  # a second car can only help


def test_team_rows_in_json_and_the_log_name_the_team(capsys):
    assert main(["bench", "--grid", "4", "--robots", "2", "--engines", "symbolic", "--mission", "A", "--csv"]) == 0
    captured = capsys.readouterr()
    table = list(csv.DictReader(io.StringIO(captured.out)))
    assert list(table[0]) == list(ROW_FIELDS) and table[0]["robots"] == "2" and int(table[0]["team_states"]) > 0
    assert "[1/1] grid 4 2 robots symbolic: ok" in captured.err
    assert main(["bench", "--grid", "4", "--engines", "explicit", "--json"]) == 0
    (row,) = json.loads(capsys.readouterr().out)
    assert row["robots"] is None and row["team_states"] is None  # a single-robot row, as before


@pytest.mark.parametrize("args,message", [
    (["--grid", "2", "--density", "1e-9"], "too small"),  # was a 4.3e9-slot lot pattern per worker
    (["--grid", "2", "--memory-mb", "99999999999999"], "beyond any machine"),  # was an OverflowError row
    (["--grid", "2", "--memory-mb", "32"], "too small"),
    (["--grid", "2", "--workers", "0"], "between 1 and"),
    (["--grid", "2", "--dask", "local:x"], "integer"),
    (["--grid", "2", "--workers", "2", "--dask", "local:2"], "not both"),
])
def test_unbounded_or_impossible_limits_are_refused_in_one_line(args, message, capsys):
    assert main(["bench", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1


def test_a_full_disk_for_the_rows_is_exit_2_naming_the_file(capsys):
    assert main(["bench", "--grid", "4", "--engines", "explicit", "--rows", "/dev/full"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == "symplan: error: /dev/full: cannot write the rows: No space left on device"
    assert not any("internal error" in line for line in err)


def test_a_worker_that_cannot_allocate_under_the_memory_limit_is_memory():
    row = run_one(BenchRun(grid=4, mission="A", engine="explicit", timeout=60, memory_mb=64))
    assert row["status"] == "memory", row["message"]  # OpenBLAS gives up at import: not an "error"


def test_local_workers_give_the_serial_rows():
    serial = run_all([4, 6], "D", ["symbolic", "explicit"], seed=2, timeout=120)
    from symplan.parallel.pool import Threads
    from symplan.workloads.bench import CHILDREN

    with Threads(2, stop=CHILDREN.kill_all) as pool:
        parallel = run_all([6, 4], "D", ["symbolic", "explicit"], seed=2, timeout=120, pool=pool)
    assert [r["status"] for r in serial] == ["ok"] * 4
    assert outcome(parallel) == outcome(serial)


def test_with_workers_an_engine_that_timed_out_is_not_run_on_larger_grids(tmp_path, capsys):
    rows_file = tmp_path / "rows.jsonl"
    code = main(["bench", "--grid", "16,8,12", "--engines", "explicit", "--timeout", "0.05", "--workers", "3",
                 "--rows", str(rows_file), "--json"])
    assert code == 0
    rows = json.loads(capsys.readouterr().out)
    assert [(r["grid"], r["status"]) for r in rows] == [(8, "timeout"), (12, "timeout"), (16, "timeout")]
    assert rows[1]["message"] == rows[2]["message"] == "not run: timeout already at grid 8"
    written = [json.loads(line) for line in rows_file.read_text().splitlines()]
    assert [r["grid"] for r in written] == [8, 12, 16]  # in grid order, whatever order they finished in


@pytest.mark.parametrize("extra", [[], ["--workers", "2"]])
def test_sigterm_kills_every_child_and_prints_the_finished_rows(tmp_path, extra):
    rows_file = tmp_path / "rows.jsonl"
    env, mark = marked_env()
    argv = [sys.executable, "-m", "symplan", "bench", "--grid", "4,128,256", "--engines", "explicit",
            "--timeout", "200", "--rows", str(rows_file), "--json", *extra]
    with subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                          cwd=ROOT) as proc:
        deadline = time.monotonic() + 120
        # Wait for the first row, and for a worker of a large grid to be running. Either large grid
        # will do: with two workers the 128 row can finish within one poll of /proc (its plan takes
        # a few tenths of a second), and waiting for it alone then waited out the deadline.
        def large_worker() -> list[int]:
            return [p for p in marked(mark) if "bench_worker" in cmdline(p)
                    and ('"grid": 128' in cmdline(p) or '"grid": 256' in cmdline(p))]

        while time.monotonic() < deadline and not (
                rows_file.exists() and rows_file.read_text().strip() and large_worker()):
            time.sleep(0.05)
        assert large_worker(), "no benchmark worker of a large grid was running"
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=60)
    assert proc.returncode == 143  # 128 + SIGTERM
    doc = json.loads(out)
    assert doc["status"] == "terminated" and "SIGTERM" in doc["message"]
    # the rows finished before the signal, in grid order: 4, perhaps 128, never 256 (still running)
    grids = [r["grid"] for r in doc["rows"]]
    assert grids in ([4], [4, 128]) and all(r["status"] == "ok" for r in doc["rows"])
    assert [json.loads(line)["grid"] for line in rows_file.read_text().splitlines()] == grids
    assert err.strip().splitlines()[-1].startswith(
        f"symplan: error: terminated by SIGTERM; {len(grids)} of 3 rows finished")
    time.sleep(0.2)
    assert marked(mark) == []  # no worker, nor anything else, outlived the command
