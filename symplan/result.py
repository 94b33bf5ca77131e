"""The one result type both engines produce: a lasso-shaped run and what it cost.

``Lasso`` is what an engine returns (state indices of the system); ``Plan`` is what
``symplan.plan`` returns to users (state names, sizes, timings, the engine's statistics).
Everything downstream — verification, the simulator, pictures, the benchmark — reads a ``Plan``
and never asks which engine made it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

__all__ = ["Lasso", "Plan", "COST_MODES"]

#: ``suffix`` minimizes C (eq. 2); ``run`` minimizes C′ (eq. 5); ``lex`` minimizes C′ among
#: the runs that minimize C (Remark 4.12).
COST_MODES = ("suffix", "run", "lex")


@dataclass(frozen=True)
class Lasso:
    """An engine's answer: the run ``prefix · suffix^ω`` of the system, by state index.

    ``prefix`` starts at the initial state (when it is empty, ``suffix`` does);
    ``prefix + suffix`` is a path and the last suffix state steps to the first.
    ``cost`` is C of the run and ``cost_run`` its C′, in the system's own weight units.
    ``buchi_path`` is the automaton state paired with each system state of the run
    (``len(prefix) + len(suffix)`` entries): the product run it projects from.
    """

    prefix: tuple[int, ...]
    suffix: tuple[int, ...]
    cost: Fraction
    cost_run: Fraction
    product_states: int
    reachable_states: int
    buchi_path: tuple[int, ...] = ()
    stats: dict[str, Any] = field(default_factory=dict, compare=False)


@dataclass(frozen=True)
class Plan:
    """An optimal run of the system and how it was found (CONTRACTS.md, ``symplan plan --json``)."""

    prefix: tuple[str, ...]
    suffix: tuple[str, ...]
    cost: Fraction
    cost_run: Fraction
    cost_mode: str
    engine: str
    backend: str | None
    buchi_states: int
    product_states: int
    reachable_states: int
    seconds: dict[str, float]
    buchi_path: tuple[int, ...] = ()
    stats: dict[str, Any] = field(default_factory=dict, compare=False)
    verified: bool | None = None

    @property
    def run(self) -> tuple[str, ...]:
        """The lasso's states, prefix then one copy of the suffix."""
        return self.prefix + self.suffix

    def to_json(self) -> dict[str, Any]:
        """Return the JSON document of CONTRACTS.md; costs stay ``Fraction`` (write it with ``numbers.dumps``)."""
        return {
            "status": "ok",
            "engine": self.engine,
            "backend": self.backend,
            "cost_mode": self.cost_mode,
            "cost": self.cost,
            "cost_run": self.cost_run,
            "prefix": list(self.prefix),
            "suffix": list(self.suffix),
            "buchi_states": self.buchi_states,
            "product_states": self.product_states,
            "reachable_states": self.reachable_states,
            "seconds": {k: round(v, 6) for k, v in self.seconds.items()},
            "stats": self.stats,
            "verified": self.verified,
        }
