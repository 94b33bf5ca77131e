"""What ``symplan bench`` and ``symplan simulate --trials`` share: where their runs go, and how a sweep stops.

``--workers K`` runs K at a time on this machine; ``--dask ADDRESS`` (a scheduler's address, or
``local:K`` for a local Dask cluster of K workers started and shut down by the command) runs
them as tasks on a Dask cluster. Either way the results are those of the serial run. A sweep
that stops early — SIGTERM, SIGINT or SIGHUP (``Terminated``), or a cluster lost
(``ClusterError``) — kills its children and prints the results it had finished, then exits with
128 + the signal's number (143 for SIGTERM) or 2, with one line on stderr saying why.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from typing import TYPE_CHECKING

from ..errors import ClusterError
from ..parallel.lifetime import Terminated

if TYPE_CHECKING:
    from ..parallel.pool import Pool

__all__ = ["STOP_HELP", "add_options", "check", "pool_of", "stop_code"]

#: The help text's words on stopping, for the commands' epilogs.
STOP_HELP = ("Stopped by SIGTERM, SIGINT or SIGHUP, the command kills every process it started, prints what it had "
             "finished and exits with 128 + the signal's number (SIGTERM: 143, SIGINT: 130, SIGHUP: 129); "
             "a Dask scheduler that cannot be reached, or is lost mid-sweep, ends it with exit 2, also printing "
             "what was finished. With --json the document then has status 'terminated' or 'error', a message, "
             "and the finished part.")


def add_options(p: argparse.ArgumentParser, what: str) -> None:
    """Add ``--workers`` and ``--dask`` to ``p``; ``what`` names the runs ("rows", "trials")."""
    p.add_argument("--workers", type=int, default=None, metavar="K",
                   help=f"run K {what} at a time on this machine (local processes; default 1)")
    p.add_argument("--dask", default=None, metavar="ADDRESS",
                   help=f"run the {what} as tasks on a Dask distributed cluster: a scheduler address "
                        "(tcp://host:8786), or local:K for a local cluster of K workers started and stopped by "
                        "this command; the same results as a local run (needs pip install 'symplan[cluster]')")


def check(args: argparse.Namespace) -> None:
    """Reject bad ``--workers`` / ``--dask`` values before any work starts (exit 2)."""
    # The pools (multiprocessing, threads) are imported by the commands that run one, not by
    # every command's start-up.
    from ..parallel.pool import check_options

    check_options(args.workers, args.dask)


def pool_of(args: argparse.Namespace, *, threads: bool = False, stop: Callable[[], None] = lambda: None) -> Pool:
    """Return the pool ``--workers`` / ``--dask`` ask for (``symplan.parallel.pool.open_pool``)."""
    from ..parallel.pool import open_pool

    return open_pool(args.workers, args.dask, threads=threads, stop=stop)


def stop_code(err: BaseException, finished: str) -> int:
    """Say in one line on stderr why the sweep stopped and what was kept; return the exit code."""
    if isinstance(err, Terminated):
        print(f"symplan: error: {err}; {finished}", file=sys.stderr)
        return err.exit_code
    assert isinstance(err, ClusterError)
    print(f"symplan: error: {' '.join(str(err).split())}; {finished}", file=sys.stderr)
    return 2
