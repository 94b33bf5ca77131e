"""Running out of memory as a resource limit: the message that names the limit that was hit.

A ``MemoryError`` is not a bug in symplan but the input outgrowing the memory this process may
use; ``out_of_memory`` turns it into a ``ResourceLimit`` whose one line says which limit that is:
the process's address-space limit (``ulimit -v``, ``RLIMIT_AS``) when one is set, otherwise
the machine's memory. ``available_memory`` reads, cheaply and before any planning, how much
more this process may take: what ``engine="auto"`` weighs an explicit product against.
"""

from __future__ import annotations

import os

from .errors import ResourceLimit

__all__ = ["address_space_limit", "available_memory", "memory_limit", "out_of_memory"]


def _mib(n: int) -> str:
    return f"{n / 2**30:.1f} GiB" if n >= 2**30 else f"{n // 2**20} MiB"


def memory_limit() -> str:
    """Describe the memory this process may use, e.g. "the address-space limit of 512 MiB (ulimit -v)"."""
    soft = address_space_limit()
    if soft is not None:
        return f"the process's address-space limit of {_mib(soft)} (ulimit -v)"
    total = _meminfo("MemTotal:")
    if total is not None:
        return f"the machine's memory of {_mib(total)}"
    return "the memory available to this process"


def available_memory() -> int | None:
    """Return the bytes this process may still allocate without swapping or passing its limit; None if unknown.

    The machine's share is Linux's ``MemAvailable`` (``/proc/meminfo``: free memory plus the caches
    the kernel can drop), else the free physical pages (``os.sysconf``); an address-space limit
    (``ulimit -v``) caps it at the limit less what the process has mapped already (``VmSize``).
    A few reads of small files, no allocation: cheap enough for every plan.
    """
    machine = _meminfo("MemAvailable:")
    if machine is None:
        try:
            machine = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
        except (AttributeError, OSError, ValueError):  # not POSIX, or not this name (macOS)
            machine = None
    cap = _address_space_left()
    if machine is None:
        return cap
    return machine if cap is None else min(machine, cap)


def _meminfo(key: str, path: str = "/proc/meminfo") -> int | None:
    """The value of ``key`` (e.g. ``"MemAvailable:"``) in a ``/proc`` status file, in bytes; None if absent."""
    try:
        with open(path, encoding="ascii") as fh:
            for line in fh:
                if line.startswith(key):
                    return int(line.split()[1]) * 1024  # the files say kB
    except (OSError, ValueError, IndexError):
        pass
    return None


def address_space_limit() -> int | None:
    """The process's address-space limit in bytes (``ulimit -v``, RLIMIT_AS), or None when none is set."""
    try:
        import resource

        soft, _hard = resource.getrlimit(resource.RLIMIT_AS)
    except (ImportError, OSError, ValueError):  # not POSIX
        return None
    return None if soft in (resource.RLIM_INFINITY, -1) or soft <= 0 else int(soft)


def _address_space_left() -> int | None:
    """Bytes left under the address-space limit, or None when no limit is set."""
    soft = address_space_limit()
    if soft is None:
        return None
    mapped = _meminfo("VmSize:", "/proc/self/status") or 0
    return max(0, soft - mapped)


def out_of_memory(work: str = "the work") -> ResourceLimit:
    """Return the ``ResourceLimit`` to raise when ``work`` (e.g. "the explicit engine") ran out of memory."""
    return ResourceLimit(f"{work} ran out of memory: it needs more than {memory_limit()}; "
                         "give a smaller input or a smaller limit (e.g. --max-states)")
