"""The ``symplan`` command: argument parsing, output, and the only place errors become exit codes.

Exit codes: 0 success; 1 no run satisfies the specification (or nothing found); 2 bad input
or usage — one line ``symplan: error: ...`` on stderr, no traceback (on a terminal a syntax
error adds the formula with a caret under the fault; ``--json`` gives it as "context"); 3 an
internal error, i.e. a bug in symplan (a plan that fails its own verification, an unexpected
exception), also one line. With ``--json`` stdout carries exactly one JSON document in every case
(``--help`` too: ``{"status": "ok", "help": TEXT}``). A stdout that cannot be written (a full
disk, ``> /dev/full``) is an error like any other: one line on stderr, exit 2; a reader that
closed the pipe early (``| head``) ends the command quietly with exit 141 (128 + SIGPIPE).

Each subcommand is a module of this package with ``NAME``, ``HELP``, ``add(parser)`` and
``run(args, out) -> exit code``, named in ``NAMES`` (``COMMANDS`` are the modules); ``frame``
holds what they share. A command line imports only the module of its command (``symplan
translate`` needs neither the sweeps' pools nor the simulator's progress bars). Only this
package prints and exits; the library raises.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import io
import sys
from types import ModuleType
from typing import TYPE_CHECKING, Any

from ..errors import Infeasible, LTLSyntaxError, SymplanError, VerificationError
from ..memory import out_of_memory
from .frame import Output, Parser, UsageError, emit, fail

__all__ = ["main", "build_parser", "COMMANDS", "NAMES"]

#: The subcommands, in the order ``symplan --help`` lists them: each the module ``symplan.cli.NAME``.
NAMES = ("translate", "plan", "team", "mdp", "bench", "cases", "road", "simulate", "examples")


def command(name: str) -> ModuleType:
    """Return the module of the subcommand ``name`` (imported on first use)."""
    return importlib.import_module(f"{__name__}.{name}")


if TYPE_CHECKING:
    COMMANDS: tuple[ModuleType, ...]


def __getattr__(name: str) -> Any:
    if name == "COMMANDS":  # the modules of every subcommand, in NAMES' order (imports them all)
        return tuple(map(command, NAMES))
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """Return the ``symplan`` argument parser with every subcommand.

    With ``only`` (one of ``NAMES``) the other subcommands are bare names, without their
    arguments or help, and their modules are not imported: enough to parse a command line
    that starts with ``only``.
    """
    parser = Parser(
        prog="symplan",
        description="Optimal robot paths under LTL missions (Smith, Tůmová, Belta, Rus, IJRR 2011).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for name in NAMES:
        if only is None or name == only:
            module = command(name)
            module.add(sub.add_parser(name, help=module.HELP, description=module.HELP))
        else:
            sub.add_parser(name)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the ``symplan`` command line; return the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    wants_json = "--json" in argv
    out = Output()
    return emit(out, _run(argv, wants_json, out))


def _parse(argv: list[str], wants_json: bool, out: Output) -> argparse.Namespace | None:
    """Parse ``argv``; for ``--help`` put the help in ``out`` (one JSON document with --json) and return None."""
    text = io.StringIO()
    try:
        with contextlib.redirect_stdout(text):
            # A line that starts with a command is parsed by that command's arguments alone;
            # anything else (--help, no command, a misspelt one) gets the whole parser.
            return build_parser(argv[0] if argv and argv[0] in NAMES else None).parse_args(argv)
    except SystemExit as stop:  # argparse's --help prints and exits 0; every other complaint is a UsageError
        if stop.code not in (0, None):
            raise UsageError(text.getvalue().strip() or "bad usage") from None
    if wants_json:
        out.json({"status": "ok", "help": text.getvalue()})
    else:
        out.write(text.getvalue())
    return None


def _run(argv: list[str], wants_json: bool, out: Output) -> int:
    """Run the command of ``argv`` into ``out``; return its exit code (every failure is one line)."""
    try:
        args = _parse(argv, wants_json, out)
        if args is None:
            return 0
        if args.command is None:
            raise UsageError("a command is required (symplan --help lists them)")
        return command(args.command).run(args, out) or 0
    except UsageError as err:
        return fail(out, wants_json, 2, "error", str(err))
    except Infeasible as err:
        return fail(out, wants_json, 1, "infeasible", str(err))
    except VerificationError as err:  # a planner bug: never printed as a plan, never "bad input"
        return fail(out, wants_json, 3, "error", f"internal error: {err}")
    except LTLSyntaxError as err:
        return fail(out, wants_json, 2, "error", str(err), context=err.context)
    except SymplanError as err:
        return fail(out, wants_json, 2, "error", str(err))
    except KeyboardInterrupt:
        return fail(out, wants_json, 130, "error", "interrupted")
    except RecursionError:
        return fail(out, wants_json, 2, "error", "the input is nested too deeply for symplan")
    except MemoryError:  # a resource limit like the others: the machine's memory, not a bug
        return fail(out, wants_json, 2, "error", str(out_of_memory("symplan")))
    except Exception as err:  # a bug: say so in one line instead of a traceback
        return fail(out, wants_json, 3, "error",
                    f"internal error: {type(err).__name__}: {err} (please report this)")
