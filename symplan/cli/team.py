"""``symplan team``: an optimal run of a team of robots, each on its own system, under one LTL mission."""

from __future__ import annotations

import argparse
from typing import Any

from .. import numbers
from .frame import Output, UsageError, warn

NAME = "team"
HELP = "plan an optimal run of a team of robots (each on its own system) under one LTL mission"


def add(p: argparse.ArgumentParser) -> None:
    from ..result import MAX_GAP_MODES

    p.add_argument("--robot", action="append", default=[], metavar="NAME=SYSTEM", required=True,
                   help="a robot: its name (an identifier) and its system, a system JSON or a road "
                        "network TOML (by the file's extension: .toml is a road network, anything else "
                        "JSON); repeat for every robot")
    p.add_argument("-f", "--formula", required=True,
                   help="the LTL mission over the team propositions NAME.p (robot NAME is at a p-state) and p "
                        "(some robot is); G F pi is conjoined when it is absent")
    p.add_argument("--pi", required=True, help="the optimizing proposition, a propositional formula (e.g. 'upload')")
    p.add_argument("--engine", choices=("auto", "symbolic", "explicit"), default="auto",
                   help="auto (default): symbolic for road grids and teams of more than 4,096 combined "
                        "positions, explicit for a few small systems")
    p.add_argument("--cost", choices=MAX_GAP_MODES, default="suffix",
                   help="suffix: minimize C (default); run: C'; lex: C' among the runs minimizing C")
    p.add_argument("--max-states", type=int, default=5000, metavar="N",
                   help="Büchi automaton size limit (default 5000)")
    p.add_argument("--max-team-states", type=int, default=None, metavar="N",
                   help="explicit engine: the most reachable team states it may build (default 1000000)")
    p.add_argument("--json", action="store_true", help="print the team plan as one JSON document")
    p.epilog = ("Time is team time: the team moves from one instant at which some robot arrives to the next; "
                "C is the longest time between successive such instants where pi holds. Each robot's run is "
                "printed as a prefix and a suffix repeated forever; every suffix lasts one team period. "
                "Exit codes as symplan plan: 0 a plan, 1 no team run satisfies the mission, 2 bad input "
                "(also a team too large: a work limit), 3 an internal error.")


def _robot(spec: str) -> tuple[str, str]:
    name, sep, path = spec.partition("=")
    if not sep or not path:
        raise UsageError(f"--robot {spec!r}: expected NAME=SYSTEM (e.g. --robot r1=system.json)")
    return name, path


def _load(path: str) -> Any:
    """Read a robot's system: a road network if the file ends in .toml, else a system JSON."""
    if path.lower().endswith(".toml"):
        from ..systems.roads import compile_network, load_roads

        return compile_network(load_roads(path))
    from ..systems.json_io import load_system

    return load_system(path)


def run(args: argparse.Namespace, out: Output) -> int:
    import warnings

    from ..ltl.parse import parse_propositional
    from ..team.model import check_names, team_of
    from ..team.plan import plan_team

    if args.max_states < 1:
        raise UsageError(f"--max-states must be at least 1, not {args.max_states}")
    options = {}
    if args.max_team_states is not None:
        if args.max_team_states < 1:
            raise UsageError(f"--max-team-states must be at least 1, not {args.max_team_states}")
        if args.engine != "explicit":
            raise UsageError("--max-team-states limits the explicit engine: give it with --engine explicit")
        options["max_team_states"] = args.max_team_states
    specs = [_robot(s) for s in args.robot]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            check_names([name for name, _ in specs])  # before any file is read
            team = team_of([(name, _load(path)) for name, path in specs])
            pi = parse_propositional(args.pi, what="--pi")
            result = plan_team(team, args.formula, pi, engine=args.engine, cost=args.cost,
                               max_states=args.max_states, **options)
        finally:
            for w in caught:  # the library warns (duplicate edges); the user sees one line each
                if issubclass(w.category, UserWarning):
                    warn(str(w.message))
    if args.json:
        document = result.to_json()
        document["unit"] = team.unit
        out.json(document)
        return 0

    def num(x: Any) -> str:
        return numbers.decimal_text(x) or f"{x.numerator}/{x.denominator}"

    out.write(f"cost {num(result.cost)} (C: the longest time between successive team states where {args.pi} holds, "
              "in the repeated suffix)")
    out.write(f"cost_run {num(result.cost_run)} (C': the longest such time over the whole run)")
    out.write(f"period {num(result.period)} (every robot's suffix lasts this long)")
    width = max(len(run.name) for run in result.robots)
    for run in result.robots:
        out.write(f"robot {run.name:<{width}}  prefix: {' '.join(run.prefix) or '(empty)'}")
        out.write(f"      {'':<{width}}  suffix: {' '.join(run.suffix)}  (repeated)")
    backend = f", backend {result.backend}" if result.backend else ""
    out.write(f"engine {result.engine}{backend}, cost mode {result.cost_mode}, "
              f"{'verified' if result.verified else 'not verified'}")
    out.write(f"sizes: {result.buchi_states} Büchi states, {result.team_states} team states")
    out.write("seconds: " + ", ".join(f"{k} {v:.3f}" for k, v in result.seconds.items()))
    return 0

