"""Exact numbers in and out: decimals read as decimals, costs printed exactly.

JSON numbers are parsed with ``Decimal`` (``2.54`` is 254/100, never a binary float) and
turned into ``Fraction``; a ``Fraction`` is written as an integer, a finite decimal, or — only
when no finite decimal exists — a string ``"p/q"`` (CONTRACTS.md).
"""

from __future__ import annotations

import json
import re
from decimal import Decimal
from fractions import Fraction
from typing import Any

__all__ = ["to_fraction", "decimal_text", "json_value", "dumps"]


def to_fraction(value: Any) -> Fraction:
    """Return ``value`` (int, Decimal, Fraction, decimal text, or "p/q") as an exact Fraction.

    Raises ``ValueError`` for anything else, including binary floats with no exact intent
    and booleans.
    """
    if isinstance(value, bool):
        raise ValueError(f"{value!r} is not a number")
    if isinstance(value, (int, Fraction)):
        return Fraction(value)
    if isinstance(value, Decimal):
        if not value.is_finite():
            raise ValueError(f"{value} is not a finite number")
        return Fraction(value)
    if isinstance(value, float):
        # A float reached us from Python code: read it as the decimal it prints as.
        if value != value or value in (float("inf"), float("-inf")):
            raise ValueError(f"{value} is not a finite number")
        return Fraction(Decimal(repr(value)))
    if isinstance(value, str):
        text = value.strip()
        if re.fullmatch(r"[+-]?\d+/\d+", text):
            num, den = text.split("/")
            if int(den) == 0:
                raise ValueError(f"{value!r} divides by zero")
            return Fraction(int(num), int(den))
        try:
            d = Decimal(text)
        except ArithmeticError:
            raise ValueError(f"{value!r} is not a number") from None
        if not d.is_finite():
            raise ValueError(f"{value!r} is not a finite number")
        return Fraction(d)
    raise ValueError(f"{value!r} is not a number")


def decimal_text(value: Fraction) -> str | None:
    """Return the exact decimal spelling of ``value``, or ``None`` when it has none."""
    value = Fraction(value)
    den = value.denominator
    twos = fives = 0
    while den % 2 == 0:
        den //= 2
        twos += 1
    while den % 5 == 0:
        den //= 5
        fives += 1
    if den != 1:
        return None
    if value.denominator == 1:
        return str(value.numerator)
    digits = max(twos, fives)
    scaled = value * 10**digits
    sign = "-" if scaled < 0 else ""
    mag = str(abs(scaled.numerator))
    mag = mag.rjust(digits + 1, "0")
    return f"{sign}{mag[:-digits]}.{mag[-digits:]}"


_MARK = "\u0000num:"


def json_value(value: Fraction | Decimal | int) -> Any:
    """Return a JSON-ready stand-in for an exact number (resolved by ``dumps``)."""
    if isinstance(value, bool):
        return value
    if isinstance(value, int):
        return value
    frac = Fraction(value)
    text = decimal_text(frac)
    if text is None:
        return f"{frac.numerator}/{frac.denominator}"
    return _MARK + text


def _prepare(obj: Any) -> Any:
    if isinstance(obj, (Fraction, Decimal)):
        return json_value(obj)
    if isinstance(obj, dict):
        return {k: _prepare(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_prepare(v) for v in obj]
    return obj


def dumps(obj: Any, **kwargs: Any) -> str:
    """Serialize ``obj`` to JSON, writing ``Fraction``/``Decimal`` values as exact numbers."""
    text = json.dumps(_prepare(obj), **kwargs)
    return re.sub(r'"\\u0000num:(-?[0-9.]+)"', r"\1", text)


def loads(text: str) -> Any:
    """Parse JSON with numbers as ``int`` or ``Decimal`` (never float)."""
    return json.loads(text, parse_float=Decimal)
