"""The ``symplan`` command: argument parsing, output, and the only place errors become exit codes.

Exit codes: 0 success; 1 no run satisfies the specification (or nothing found); 2 bad input
or usage — one line ``symplan: error: ...`` on stderr, no traceback. With ``--json`` stdout
carries exactly one JSON document in every case (CONTRACTS.md).

Each subcommand is a pair ``_add_NAME(subparsers)`` / ``_run_NAME(args, out)``; ``out`` collects
what goes to stdout so that nothing is half-written when an error arrives midway.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any, Callable

from . import numbers
from .errors import Infeasible, SymplanError

__all__ = ["main"]


class UsageError(Exception):
    """Bad command-line usage (argparse's complaints, made one line)."""


class _Parser(argparse.ArgumentParser):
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

# ==== end of subcommands ====
_COMMANDS: list[tuple[str, str, Callable, Callable]] = [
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
    except SymplanError as err:
        return _fail(out, wants_json, 2, "error", str(err))
    except KeyboardInterrupt:
        return _fail(out, wants_json, 130, "error", "interrupted")
    out.flush_to(sys.stdout)
    return code


def _fail(out: Output, wants_json: bool, code: int, status: str, message: str) -> int:
    message = " ".join(str(message).split())  # one line, always
    if wants_json:
        sys.stdout.write(numbers.dumps({"status": status, "message": message}) + "\n")
    if code == 1 and not wants_json:
        print(f"symplan: {message}", file=sys.stderr)
    elif code != 1:
        print(f"symplan: error: {message}", file=sys.stderr)
    return code
