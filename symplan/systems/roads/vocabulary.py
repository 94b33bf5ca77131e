"""The fixed words of a road network: an intersection's arms and their directions, length units, names."""

from __future__ import annotations

import re
from fractions import Fraction

#: Arms of an intersection, and the unit vector pointing out of the intersection through each.
ARMS = ("N", "E", "S", "W")
_ARM_VECTOR = {"N": (0.0, 1.0), "E": (1.0, 0.0), "S": (0.0, -1.0), "W": (-1.0, 0.0)}
_OPPOSITE = {"N": "S", "S": "N", "E": "W", "W": "E"}

#: Length units a network may be measured in, as metres per unit (exact).
UNITS = {
    "m": Fraction(1),
    "cm": Fraction(1, 100),
    "mm": Fraction(1, 1000),
    "in": Fraction(254, 10000),  # the international inch, 2.54 cm exactly
    "ft": Fraction(3048, 10000),
}

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
