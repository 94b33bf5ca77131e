"""The names of the motion primitives and Remark 5.1's failure rates (no imports: the CLI reads them).

See ``symplan.sim.primitives`` for what each primitive is and ``symplan.sim.failures`` for how
one fails.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Mapping

__all__ = ["KINDS", "REMARK_5_1", "FAIL_OPTIONS"]

#: Every kind of motion primitive.
KINDS = ("straight", "turn_left", "turn_right", "follow_road", "enter_lot", "leave_lot")

#: Failure probability per primitive kind observed on the paper's Khepera III (Remark 5.1:
#: in 50 trials each, 3 failed left turns, 1 right turn, 3 lot entries, 1 lot exit).
REMARK_5_1: Mapping[str, Fraction] = {
    "turn_left": Fraction(3, 50),
    "turn_right": Fraction(1, 50),
    "enter_lot": Fraction(3, 50),
    "leave_lot": Fraction(1, 50),
}

#: Short names of the primitive kinds (``symplan simulate --fail-NAME P``).
FAIL_OPTIONS = {
    "left": "turn_left",
    "right": "turn_right",
    "straight": "straight",
    "road": "follow_road",
    "enter": "enter_lot",
    "leave": "leave_lot",
}
