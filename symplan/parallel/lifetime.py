"""No process outlives its command: children die with their parent, signals become an exception.

Two halves, because either alone leaves a gap:

- **In the child**, ``die_with_parent`` asks Linux (``prctl(PR_SET_PDEATHSIG)``) to SIGKILL it
  when the thread that started it dies — whatever killed the parent, SIGKILL included — and
  exits at once if the parent is already gone (it may die between the fork and that call).
- **In the parent**, ``signals_terminate`` turns SIGTERM, SIGINT and SIGHUP (what ``timeout``,
  CI runners, service managers, Ctrl-C and a closed terminal send) into ``Terminated``, so the
  command unwinds through its ``finally`` blocks: it kills its children's process groups,
  prints the results it has, and exits with ``128 + signal`` (``Terminated.exit_code``).

``ChildGroups`` is the parent's register of the process groups it started, so that one thread
can kill the children every other thread is waiting on.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
from collections.abc import Iterator
from types import FrameType

__all__ = ["TERMINATING_SIGNALS", "ChildGroups", "Terminated", "die_with_parent", "signals_terminate"]

#: The signals that end a command politely (SIGKILL cannot be caught: ``die_with_parent`` covers it).
TERMINATING_SIGNALS = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)

_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


class Terminated(BaseException):
    """The command received ``signum``; like ``KeyboardInterrupt``, not an ``Exception`` (nothing swallows it)."""

    def __init__(self, signum: int) -> None:
        self.signum = signum
        super().__init__(f"terminated by {signal.Signals(signum).name}")

    @property
    def exit_code(self) -> int:
        """The shell's convention for a process ended by a signal: 128 + its number (SIGTERM: 143)."""
        return 128 + self.signum


@contextlib.contextmanager
def signals_terminate() -> Iterator[None]:
    """Within the block, SIGTERM, SIGINT and SIGHUP raise ``Terminated`` in the main thread (once).

    A second signal while the first is being handled is ignored: the clean-up it interrupts is
    the one that kills the children. Outside the main thread (where Python cannot install
    handlers) the block runs unchanged.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    raised = [False]

    def handler(signum: int, _frame: FrameType | None) -> None:
        if raised[0]:
            return
        raised[0] = True
        raise Terminated(signum)

    previous = {s: signal.signal(s, handler) for s in TERMINATING_SIGNALS}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def die_with_parent(parent_pid: int) -> None:
    """Have the kernel SIGKILL this process when its parent dies; exit now if it already has.

    Only Linux has PR_SET_PDEATHSIG; elsewhere the parent's ``signals_terminate`` is the one guard.
    """
    if sys.platform.startswith("linux"):
        import ctypes  # here: only pools' children need it, not every command's start-up

        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):  # no libc symbol: nothing more can be done from here
            pass
    if os.getppid() != parent_pid:  # the parent died before the request took effect
        os._exit(128 + signal.SIGKILL)


class ChildGroups:
    """The process groups of the children a process started and has not reaped yet (thread-safe)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._groups: set[int] = set()

    def add(self, pgid: int) -> None:
        with self._lock:
            self._groups.add(pgid)

    def discard(self, pgid: int) -> None:
        with self._lock:
            self._groups.discard(pgid)

    def kill_all(self) -> None:
        """SIGKILL every registered group (their waiting threads then reap them)."""
        with self._lock:
            groups = list(self._groups)
        for pgid in groups:
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.killpg(pgid, signal.SIGKILL)
