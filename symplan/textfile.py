"""Read an input file as UTF-8 text, failing with one line that names the file."""

from __future__ import annotations

import os

from .errors import FormatError

__all__ = ["read_text"]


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
