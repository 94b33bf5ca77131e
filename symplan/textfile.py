"""Read input files (UTF-8 text, TOML) and write output files, failing with one line that names the file.

Writing: ``write_output`` writes exactly the path it is given (never a name derived from it),
refuses an empty path and a directory, and turns every failure of the write — a full disk,
``/dev/full``, a missing folder, no permission — into one ``SymplanError`` naming the path; a
regular file it created and could not finish is removed, so nothing is left half-written.
"""

from __future__ import annotations

import os
import stat
from decimal import Decimal
from typing import Any

from .errors import FormatError, SymplanError

__all__ = ["read_text", "parse_toml", "check_output_path", "write_output"]


def read_text(path: str | os.PathLike) -> str:
    """Return the text of the file ``path``; raise ``FormatError`` naming it when it cannot be read."""
    where = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as fh:
            return fh.read()
    except OSError as err:
        raise FormatError(f"cannot read the file: {err.strerror or err}", where) from None
    except UnicodeDecodeError as err:
        raise FormatError(f"not UTF-8 text (byte {err.start})", where) from None


def parse_toml(text: str, where: str) -> dict[str, Any]:
    """Parse TOML with decimals read as ``Decimal``; raise ``FormatError`` with tomllib's line and column."""
    import tomllib  # only where TOML is read: not on the start-up of commands that read none

    try:
        return tomllib.loads(text, parse_float=Decimal)
    except tomllib.TOMLDecodeError as err:
        raise FormatError(f"malformed TOML: {err}", where) from None
    except RecursionError:
        raise FormatError("malformed TOML: nested too deeply", where) from None


def check_output_path(path: str | os.PathLike, what: str = "the output") -> str:
    """Return ``path`` as text when it can name an output file; raise ``SymplanError`` for '' or a directory."""
    where = os.fspath(path)
    if not where:
        raise SymplanError(f"{what}: the file name is empty")
    if os.path.isdir(where):
        raise SymplanError(f"{where}: is a directory; give a file name for {what}")
    return where


def write_output(path: str | os.PathLike, data: str | bytes, what: str = "the output") -> None:
    """Write ``data`` (text as UTF-8) to exactly ``path``; raise ``SymplanError`` naming it when that fails."""
    where = check_output_path(path, what)
    payload = data.encode("utf-8") if isinstance(data, str) else data
    existed = os.path.lexists(where)
    try:
        with open(where, "wb") as fh:
            fh.write(payload)
            fh.flush()  # a full device reports here or at close, both inside the try
    except OSError as err:
        if not existed:
            _remove_partial(where)
        raise SymplanError(f"{where}: cannot write {what}: {err.strerror or err}") from None


def _remove_partial(where: str) -> None:
    try:
        if stat.S_ISREG(os.lstat(where).st_mode):
            os.remove(where)
    except OSError:  # nothing was created, or it cannot be removed either: the error already says why
        pass
