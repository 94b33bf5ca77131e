"""The ``symplan`` command: argument parsing, output, and the only place errors become exit codes.

Exit codes: 0 success; 1 no run satisfies the specification (or nothing found); 2 bad input
or usage — one line ``symplan: error: ...`` on stderr, no traceback (on a terminal a syntax
error adds the formula with a caret under the fault; ``--json`` gives it as "context"); 3 an internal error, i.e. a bug in symplan (a plan that
fails its own verification, an unexpected exception), also one line. With ``--json`` stdout
carries exactly one JSON document in every case (CONTRACTS.md).

Each subcommand is a pair ``_add_NAME(subparsers)`` / ``_run_NAME(args, out)``; ``out`` collects
what goes to stdout so that nothing is half-written when an error arrives midway.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any, Callable

from . import numbers
from .errors import Infeasible, LTLSyntaxError, SymplanError, VerificationError

__all__ = ["main"]


class UsageError(Exception):
    """Bad command-line usage (argparse's complaints, made one line)."""


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        # No abbreviations: ``--js`` must not pass for ``--json`` (the error path looks for --json).
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message: str):  # argparse would print usage and exit; we want one line
        raise UsageError(message)


class Output:
    """Buffer stdout so a failing command writes nothing but its error."""

    def __init__(self) -> None:
        self.parts: list[str] = []

    def write(self, text: str = "") -> None:
        self.parts.append(text if text.endswith("\n") else text + "\n")

    def json(self, document: Any) -> None:
        self.write(numbers.dumps(document, indent=2))

    def flush_to(self, stream) -> None:
        stream.write("".join(self.parts))
        stream.flush()


def progress(message: str) -> None:
    """Write a progress line to stderr (never to stdout, which may carry JSON)."""
    print(message, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------------------------
# Subcommands: each is ``_add_NAME(parser)`` and ``_run_NAME(args, out) -> exit code``, listed in
# ``_COMMANDS`` at the end of this section.


# ---- translate (issue 2) --------------------------------------------------------------------
def _add_translate(p: argparse.ArgumentParser) -> None:
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("-f", "--formula", help="the LTL formula (Spot's syntax, SPIN's spellings accepted)")
    src.add_argument("-F", "--file", metavar="FILE", help="read the formula from FILE")
    p.add_argument("--format", choices=("hoa", "spin", "dot", "json"), default="hoa",
                   help="hoa: HOA v1 (default); spin: a SPIN never claim; dot: Graphviz; json: a JSON document")
    p.add_argument("--json", action="store_true", help="same as --format json (errors as JSON too)")
    p.add_argument("--stats", action="store_true", help='print only {"states": N, "transitions": M}')
    p.add_argument("--max-states", type=int, default=5000, metavar="N",
                   help="stop when an intermediate automaton exceeds N states (default 5000)")
    p.add_argument("--no-simplify", action="store_true", help="skip the LTL rewrites before translating")


def _run_translate(args, out: Output) -> int:
    from .errors import FormatError
    from .ltl.parse import parse
    from .ltl.translate import translate

    if args.max_states < 1:
        raise UsageError(f"--max-states must be at least 1, not {args.max_states}")
    text = args.formula
    if args.file is not None:
        try:
            with open(args.file, encoding="utf-8") as handle:
                text = handle.read().strip()
        except (OSError, UnicodeDecodeError) as err:
            raise FormatError(f"cannot read the formula: {err.strerror if isinstance(err, OSError) else err}",
                              where=args.file) from None
    formula = parse(text)
    b = translate(formula, max_states=args.max_states, simplify=not args.no_simplify)
    fmt = "json" if args.json else args.format
    if args.stats:
        out.write(numbers.dumps({"states": b.num_states, "transitions": b.num_transitions}))
    elif fmt == "json":
        from .automata.json_form import to_json_form

        out.json(to_json_form(b))
    elif fmt == "spin":
        from .automata.neverclaim import to_never_claim

        out.write(to_never_claim(b, comment=str(formula)))
    elif fmt == "dot":
        from .automata.dot import to_dot

        out.write(to_dot(b, name=str(formula)))
    else:
        from .automata.hoa import to_hoa

        out.write(to_hoa(b, name=str(formula)))
    return 0


# ---- plan (issue 3) -------------------------------------------------------------------------
def _add_plan(p: argparse.ArgumentParser) -> None:
    from .result import COST_MODES

    p.add_argument("system", metavar="SYSTEM.json", help="the weighted transition system (JSON, see CONTRACTS.md)")
    p.add_argument("-f", "--formula", help="the LTL mission; G F pi is conjoined when it is absent")
    p.add_argument("--pi", required=True, help="the optimizing proposition, a propositional formula (e.g. 'u1 | u2')")
    p.add_argument("--automaton", metavar="FILE.hoa",
                   help="the mission as a Büchi automaton (HOA v1, or a SPIN never claim) instead of --formula")
    p.add_argument("--engine", choices=("symbolic", "explicit"), default="symbolic", help="default symbolic")
    p.add_argument("--cost", choices=COST_MODES, default="suffix",
                   help="suffix: minimize C (eq. 2, default); run: C' (eq. 5); lex: C' among the runs minimizing C")
    p.add_argument("--max-states", type=int, default=5000, metavar="N", help="Büchi automaton size limit (default 5000)")
    p.add_argument("--json", action="store_true", help="print the plan as one JSON document")


def _run_plan(args, out: Output) -> int:
    import warnings

    from .ltl.parse import parse_propositional
    from .plan import plan as make_plan
    from .systems.json_io import load_system

    if (args.formula is None) == (args.automaton is None):
        raise UsageError("give the mission with either --formula or --automaton FILE.hoa")
    if args.max_states < 1:
        raise UsageError(f"--max-states must be at least 1, not {args.max_states}")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            system = load_system(args.system)
            pi = parse_propositional(args.pi, what="--pi")
            automaton = None
            if args.automaton is not None:
                automaton = _load_automaton(args.automaton)
            result = make_plan(system, args.formula, pi, automaton=automaton, engine=args.engine,
                               cost=args.cost, max_states=args.max_states)
        finally:
            for w in caught:  # the library warns (duplicate edges); the user sees one line each
                if issubclass(w.category, UserWarning):
                    print(f"symplan: warning: {' '.join(str(w.message).split())}", file=sys.stderr)
    if args.json:
        out.json(result.to_json())
        return 0

    def num(x) -> str:
        return numbers.decimal_text(x) or f"{x.numerator}/{x.denominator}"

    out.write(f"cost {num(result.cost)} (C: the longest time between successive states where {args.pi} holds, "
              "in the repeated suffix)")
    out.write(f"cost_run {num(result.cost_run)} (C': the longest such time over the whole run)")
    out.write(f"prefix: {' '.join(result.prefix) or '(empty)'}")
    out.write(f"suffix: {' '.join(result.suffix)}  (repeated)")
    backend = f", backend {result.backend}" if result.backend else ""
    out.write(f"engine {result.engine}{backend}, cost mode {result.cost_mode}, "
              f"{'verified' if result.verified else 'not verified'}")
    out.write(f"sizes: {result.buchi_states} Büchi states, {result.product_states} product states, "
              f"{result.reachable_states} reachable")
    out.write("seconds: " + ", ".join(f"{k} {v:.3f}" for k, v in result.seconds.items()))
    return 0


def _load_automaton(path: str):
    """Read a Büchi automaton file: a SPIN never claim if it says ``never``, else HOA v1."""
    import re

    from .automata.hoa import read_hoa
    from .automata.neverclaim import read_never_claim
    from .textfile import read_text

    text = read_text(path)
    # A never claim starts with ``never`` after optional comments; HOA with ``HOA:``.
    body = re.sub(r"/\*.*?\*/|//[^\n]*", "", text, flags=re.S).lstrip()
    if body.startswith("never"):
        return read_never_claim(text, where=path)
    return read_hoa(text, where=path)


# ---- bench (issue 7) ------------------------------------------------------------------------
def _grid_sizes(text: str) -> list[int]:
    sizes = []
    for part in text.split(","):
        part = part.strip()
        try:
            sizes.append(int(part))
        except ValueError:
            raise argparse.ArgumentTypeError(f"grid size {part!r} is not an integer") from None
    return sizes


def _add_bench(p: argparse.ArgumentParser) -> None:
    p.add_argument("--grid", type=_grid_sizes, required=True, metavar="N,N,...",
                   help="grid sizes N (an N×N grid of intersections, 4·N² states), comma-separated")
    p.add_argument("--mission", default="A", help="grid mission: A, B, D or F (default A)")
    p.add_argument("--engines", default="symbolic,explicit", help="comma-separated engines (default symbolic,explicit)")
    p.add_argument("--timeout", type=float, default=300.0, metavar="S", help="time limit per run in seconds (default 300)")
    p.add_argument("--memory-mb", type=int, default=None, metavar="MB", help="address-space limit per run (RLIMIT_AS)")
    p.add_argument("--seed", type=int, default=0, help="grid seed (road lengths and lot pattern)")
    p.add_argument("--density", default="0.25", help="fraction of arrival states that are lots, in (0, 1]")
    p.add_argument("--length-period", type=int, default=8, metavar="P",
                   help="road lengths repeat every P rows/columns (a power of two; 0: every one drawn, default 8)")
    p.add_argument("--backend", default=None, help="BDD backend for the symbolic engine (cudd or autoref)")
    p.add_argument("--rows", default=None, metavar="FILE", help="append each row to FILE as a JSON line when it completes")
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true", help="print the rows as one JSON list")
    fmt.add_argument("--csv", action="store_true", help="print the rows as CSV")


def _run_bench(args, out: Output) -> int:
    from . import bench

    engines = [e.strip() for e in args.engines.split(",") if e.strip()]
    bench.validate(args.grid, args.mission, engines, args.density, args.timeout, args.memory_mb, args.length_period,
                   backend=args.backend)
    total = len(args.grid) * len(engines)
    count = [0]
    try:
        rows_file = open(args.rows, "a", encoding="utf-8") if args.rows else None
    except OSError as err:
        raise SymplanError(f"{args.rows}: cannot write the rows: {err.strerror or err}") from None

    def on_row(row):
        count[0] += 1
        cost = "-" if row["cost"] is None else numbers.decimal_text(row["cost"]) or str(row["cost"])
        agree = {True: ", agrees", False: ", DISAGREES"}.get(row["agree"], "")
        seconds = "-" if row["seconds"] is None else f"{row['seconds']:.2f}"
        progress(f"[{count[0]}/{total}] grid {row['grid']} {row['engine']}: {row['status']}, cost {cost}, "
                 f"{seconds} s, {row['peak_rss_mb']} MB{agree}"
                 + (f" ({row['message']})" if row["message"] and row["status"] != "ok" else ""))
        if rows_file:
            rows_file.write(numbers.dumps(row) + "\n")
            rows_file.flush()

    try:
        rows = bench.run_all(args.grid, args.mission, engines, seed=args.seed, density=args.density,
                             length_period=args.length_period,
                             timeout=args.timeout, memory_mb=args.memory_mb, backend=args.backend, on_row=on_row)
    finally:
        if rows_file:
            rows_file.close()
    if args.json:
        out.json(rows)
    elif args.csv:
        out.write(bench.format_csv(rows))
    else:
        out.write(bench.format_table(rows))
    bad = sorted({r["grid"] for r in rows if r["agree"] is False})
    if bad:
        progress(f"symplan: the engines disagree on the cost at grid {', '.join(map(str, bad))}")
        return 3  # one of them has a bug
    failed = [r for r in rows if r["status"] == "error"]
    if failed:  # a crash or an unverified plan in a child: the table is printed, the run is not clean
        progress(f"symplan: {len(failed)} run(s) failed with an error (see the rows' messages)")
        return 3
    return 0

# ---- cases (issue 5) ------------------------------------------------------------------------
def _add_cases(p: argparse.ArgumentParser) -> None:
    p.add_argument("--engine", choices=("symbolic", "explicit"), default="symbolic", help="default symbolic")
    p.add_argument("--missions", metavar="FILE", default=None,
                   help="the missions file (default: encodings/missions.toml of this checkout)")
    p.add_argument("--system", metavar="FILE", default=None,
                   help="the system to plan on (default: the missions file's, encodings/testbed/ts.json)")
    p.add_argument("--case", action="append", default=[], metavar="X",
                   help="run only this case (repeatable; default all)")
    p.add_argument("--json", action="store_true", help="print the rows as one JSON list")


def _run_cases(args, out: Output) -> int:
    from .cases import format_table, load_missions, run_cases

    missions = load_missions(args.missions)

    def on_row(r) -> None:
        progress(f"case {r.case}: cost {numbers.decimal_text(r.cost) or r.cost} {r.unit}, "
                 f"{r.buchi_states} Büchi states, {sum(r.seconds.values()):.2f} s")

    rows = run_cases(missions, system=args.system, engine=args.engine, only=tuple(args.case), on_row=on_row)
    if args.json:
        out.json([r.to_json() for r in rows])
        return 0
    out.write(format_table(rows, missions))
    return 0


# ---- road (issue 5) -------------------------------------------------------------------------
def _add_road(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="road_action", metavar="ACTION", parser_class=_Parser)
    c = sub.add_parser("compile", help="compile a road network (TOML) to a weighted transition system (JSON)",
                       description="compile a road network (TOML) to a weighted transition system (JSON)")
    c.add_argument("roads", metavar="ROADS.toml")
    c.add_argument("-o", "--output", metavar="TS.json", default=None, help="write here (default: stdout)")
    c.add_argument("--json", action="store_true",
                   help="with -o: print a JSON summary (without -o the system itself is the JSON document)")
    s = sub.add_parser("show", help="draw a road network (needs matplotlib)",
                       description="draw a road network (needs matplotlib)")
    s.add_argument("roads", metavar="ROADS.toml")
    s.add_argument("-o", "--output", metavar="PNG", default=None,
                   help="the picture file (default: ROADS.png beside the TOML file)")
    s.add_argument("--names", action="store_true", help="label every state of the compiled system")
    s.add_argument("--json", action="store_true", help="print a JSON summary of what was drawn")


def _run_road(args, out: Output) -> int:
    from pathlib import Path

    from .systems.json_io import dumps_system
    from .systems.roads import compile_network, load_roads

    if args.road_action is None:
        raise UsageError("road needs an action: compile or show")
    net = load_roads(args.roads)
    if args.road_action == "compile":
        ts = compile_network(net)
        text = dumps_system(ts)
        if args.output is None:
            out.write(text)
        else:
            try:
                Path(args.output).write_text(text, encoding="utf-8")
            except OSError as err:
                raise SymplanError(f"{args.output}: cannot write: {err.strerror or err}") from None
            progress(f"{args.output}: {ts.num_states} states, {ts.num_edges} edges")
            if args.json:
                out.json({"status": "ok", "output": args.output, "states": ts.num_states, "edges": ts.num_edges})
        return 0
    from .pictures.network import save_network_picture

    target = args.output or str(Path(args.roads).with_suffix(".png"))
    save_network_picture(net, target, state_names=args.names)
    progress(f"{target}: {len(net.intersections)} intersections, {len(net.roads)} roads, "
             f"{len(net.lots)} lots, {len(net.states)} states")
    if args.json:
        out.json({"status": "ok", "output": target, "intersections": len(net.intersections),
                  "roads": len(net.roads), "lots": len(net.lots), "states": len(net.states)})
    return 0

# ---- simulate (issue 6) ---------------------------------------------------------------------
def _add_simulate(p: argparse.ArgumentParser) -> None:
    from .result import COST_MODES
    from .sim.kinds import FAIL_OPTIONS, KINDS, REMARK_5_1

    p.add_argument("system", metavar="SYSTEM", nargs="?", default=None,
                   help="a road network ROADS.toml, or its compiled TS.json with --roads (omit with --case)")
    p.add_argument("--case", default=None, metavar="X", help="a mission A-G on the testbed (encodings/)")
    p.add_argument("-f", "--formula", help="the LTL mission (with SYSTEM); G F pi is conjoined when absent")
    p.add_argument("--pi", help="the optimizing proposition (with SYSTEM), e.g. 'u1 | u2'")
    p.add_argument("--roads", metavar="ROADS.toml", default=None,
                   help="the road network's geometry (default for --case: the testbed's roads.toml)")
    p.add_argument("--plan", dest="plan_file", metavar="PLAN.json", default=None,
                   help="drive this plan (symplan plan --json) instead of planning")
    p.add_argument("--engine", choices=("symbolic", "explicit"), default="symbolic",
                   help="planner for the plan and the re-plans (default symbolic)")
    p.add_argument("--cost", choices=COST_MODES, default="suffix", help="cost mode of the plan (default suffix)")
    p.add_argument("--speed", default=None, metavar="M/S",
                   help="the car's constant speed in m/s (default 0.04225, Table 1's lengths over its times)")
    p.add_argument("--overhead", action="append", default=[], metavar="KIND=SECONDS",
                   help=f"fixed extra seconds of a primitive (repeatable; kinds: {', '.join(KINDS)}; default 0)")
    p.add_argument("--failures", action="store_true",
                   help="let primitives fail at Remark 5.1's rates (on by default with --trials or any --fail-*)")
    for opt, kind in FAIL_OPTIONS.items():
        default = numbers.decimal_text(REMARK_5_1.get(kind, 0))
        p.add_argument(f"--fail-{opt}", default=None, metavar="P",
                       help=f"failure probability of {kind} in [0, 1] (default {default})")
    p.add_argument("--recover", choices=("none", "replan"), default="none",
                   help="after a failure: none = keep executing the plan's commands blindly (the paper's car); "
                        "replan = re-plan from the current product state")
    p.add_argument("--replan-cost", choices=COST_MODES, default="lex",
                   help="cost mode of the re-plans, which count the time since the last upload: lex (default) = "
                        "optimal steady bound, then the smallest worst gap from the last upload on; run = that "
                        "worst gap alone; suffix = the steady bound only")
    p.add_argument("--trials", type=int, default=None, metavar="N",
                   help="run N seeded trials with failures; report how many are kept, the replans, and the worst "
                        "and median max time between uploads over the kept trials")
    p.add_argument("--seed", type=int, default=0, help="random seed of the failures (default 0)")
    p.add_argument("--cycles", type=int, default=20, metavar="K",
                   help="drive the prefix and K suffix cycles' worth of moves (default 20)")
    p.add_argument("--figure", metavar="PATH.png", default=None,
                   help="draw the run's upload-to-upload snapshots to PATH and the time since the last upload "
                        "to PATH-gaps.png (needs matplotlib)")
    p.add_argument("--snapshots", type=int, default=None, metavar="N",
                   help="snapshots in the figure (default: the uploads of one suffix cycle)")
    p.add_argument("--json", action="store_true", help="print the run (or the trials) as one JSON document")
    p.epilog = (
        "Kept, on the finite horizon driven: the monitor found no violation inevitable, the car was never stuck, "
        "it arrived at an upload after the plan's prefix, and no gap between uploads after the prefix - nor the "
        "gap still open at the end - is longer than the largest bound promised (the plan's, or a re-plan's "
        "counting the time since the last upload) plus the delays inside it. The measured max gap includes the "
        "open gap ('at least', max_gap_open in JSON). Exit codes: one run: 0 kept, 1 not kept (the executed run "
        "does not satisfy the specification; --json still prints the whole run with status 'violation' and its "
        "verdict: violation, stuck, no_upload or overdue); --trials N: 0 (the statistics are the result; read "
        "'kept'); 2 bad input. Every JSON number is exact; times are seconds.")


def _run_simulate(args, out: Output) -> int:
    from .sim.command import SimulateRequest, number, simulate_command
    from .sim.kinds import FAIL_OPTIONS

    if args.case is not None and (args.system or args.formula or args.pi):
        raise UsageError("give either --case X or SYSTEM --formula F --pi P, not both")
    overheads = {}
    for item in args.overhead:
        kind, sep, value = item.partition("=")
        if not sep:
            raise UsageError(f"--overhead {item!r}: write KIND=SECONDS, e.g. enter_lot=5")
        overheads[kind.strip()] = number(value, f"--overhead {kind.strip()}")
    fail = {kind: number(getattr(args, f"fail_{opt}"), f"--fail-{opt}")
            for opt, kind in FAIL_OPTIONS.items() if getattr(args, f"fail_{opt}") is not None}
    req = SimulateRequest(
        case=args.case, system=args.system, formula=args.formula, pi=args.pi, roads=args.roads,
        plan_file=args.plan_file, engine=args.engine, cost=args.cost,
        speed=None if args.speed is None else number(args.speed, "--speed"),
        overheads=overheads, fail=fail, failures_on=args.failures, recover=args.recover,
        trials=args.trials, seed=args.seed, cycles=args.cycles, figure=args.figure, snapshots=args.snapshots,
        replan_cost=args.replan_cost)
    doc, lines = simulate_command(req, progress)
    if args.json:
        out.json(doc)
    else:
        for line in lines:
            out.write(line)
    if doc["status"] == "ok":
        return 0
    if not args.json:  # exit 1 says it on stderr in one line, as the frame does for "nothing found"
        print(f"symplan: {doc['message']}", file=sys.stderr)
    return 1

# ==== end of subcommands ====
_COMMANDS: list[tuple[str, str, Callable, Callable]] = [
    ("translate", "translate an LTL formula into a state-based Büchi automaton", _add_translate, _run_translate),
    ("plan", "plan an optimal run of a weighted transition system under an LTL mission", _add_plan, _run_plan),
    ("bench", "benchmark the engines on scaled road grids", _add_bench, _run_bench),
    ("cases", "the paper's Table 1: missions A-G planned on the testbed, beside the paper's numbers", _add_cases, _run_cases),
    ("road", "compile or draw a road network (TOML)", _add_road, _run_road),
    ("simulate", "drive a plan on the road network: motion primitives, failures, recovery, time between uploads", _add_simulate, _run_simulate),
]



# --------------------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="symplan",
        description="Optimal robot paths under LTL missions (Smith, Tůmová, Belta, Rus, IJRR 2011).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, help_, add, _run in _COMMANDS:
        p = sub.add_parser(name, help=help_, description=help_)
        add(p)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the ``symplan`` command line; return the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    wants_json = "--json" in argv
    out = Output()
    try:
        args = build_parser().parse_args(argv)
        if args.command is None:
            raise UsageError("a command is required (symplan --help lists them)")
        run = {name: r for name, _h, _a, r in _COMMANDS}[args.command]
        code = run(args, out) or 0
    except UsageError as err:
        return _fail(out, wants_json, 2, "error", str(err))
    except Infeasible as err:
        return _fail(out, wants_json, 1, "infeasible", str(err))
    except VerificationError as err:  # a planner bug: never printed as a plan, never "bad input"
        return _fail(out, wants_json, 3, "error", f"internal error: {err}")
    except LTLSyntaxError as err:
        return _fail(out, wants_json, 2, "error", str(err), context=err.context)
    except SymplanError as err:
        return _fail(out, wants_json, 2, "error", str(err))
    except KeyboardInterrupt:
        return _fail(out, wants_json, 130, "error", "interrupted")
    except RecursionError:
        return _fail(out, wants_json, 2, "error", "the input is nested too deeply for symplan")
    except Exception as err:  # a bug: say so in one line instead of a traceback
        return _fail(out, wants_json, 3, "error",
                     f"internal error: {type(err).__name__}: {err} (please report this)")
    out.flush_to(sys.stdout)
    return code


def _fail(out: Output, wants_json: bool, code: int, status: str, message: str, context: str = "") -> int:
    message = " ".join(str(message).split())  # one line, always
    if wants_json:
        document = {"status": status, "message": message}
        if context:
            document["context"] = context
        sys.stdout.write(numbers.dumps(document) + "\n")
    if code == 1 and not wants_json:
        print(f"symplan: {message}", file=sys.stderr)
    elif code != 1:
        print(f"symplan: error: {message}", file=sys.stderr)
        # Spot's habit, for people: the formula and a caret under the fault. Scripts reading a
        # pipe keep the one-line contract; JSON carries it as "context".
        if context and not wants_json and sys.stderr.isatty():
            print("\n".join("  " + line for line in context.splitlines()), file=sys.stderr)
    return code
