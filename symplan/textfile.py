"""Read input files (UTF-8 text, TOML), failing with one line that names the file."""

from __future__ import annotations

import os
import tomllib
from decimal import Decimal
from typing import Any

from .errors import FormatError

__all__ = ["read_text", "parse_toml"]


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
    try:
        return tomllib.loads(text, parse_float=Decimal)
    except tomllib.TOMLDecodeError as err:
        raise FormatError(f"malformed TOML: {err}", where) from None
    except RecursionError:
        raise FormatError("malformed TOML: nested too deeply", where) from None
