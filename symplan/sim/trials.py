"""Many seeded runs with failures: how often the mission is kept, re-plans, observed gaps.

Trial ``k`` of ``run_trials(..., seed=S)`` draws its failures from ``random.Random(f"{S}/{k}")``:
the same seed gives the same trials, and a trial can be replayed alone.

**Kept, on a finite horizon.** Each trial drives the plan's prefix and ``cycles`` suffix
cycles' worth of moves. An infinite mission cannot be *satisfied* by a finite drive; a trial
is **kept** when, at the end of its horizon, the monitor has detected no inevitable violation
and the car is not stuck — i.e. the driven prefix can still be extended to a run satisfying the
mission. A safety violation (a forbidden road taken by a failed turn) is never kept, whatever
the recovery.

The worst and median observed max gaps are over the kept trials (a lost trial's gaps are not
the mission's); trials with fewer than two steady-state uploads have no max gap. Beside them:
``planned_gap``, the original plan's steady bound (what the car would live without failures),
and ``worst_promised_gap``, the worst gap a re-plan promised, counted from the last upload
before its failure (what re-planning could still guarantee; a second failure before the next
upload can exceed it, which the observed gaps then show).
"""

from __future__ import annotations

import random
import statistics
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from ..result import Plan
from .car import DEFAULT_CYCLES, Car, Run
from .failures import FailureSource
from .mission import SimMission
from .recovery import Recovery

__all__ = ["TrialRow", "TrialsReport", "trial_rng", "run_trials"]


@dataclass(frozen=True)
class TrialRow:
    """One trial's outcome."""

    trial: int
    kept: bool
    failures: int
    replans: int
    max_gap: Fraction | None
    violation_step: int | None
    stuck: str | None
    promised_gap: Fraction | None = None

    @classmethod
    def of(cls, k: int, run: Run) -> "TrialRow":
        return cls(k, run.kept, run.failures, run.replans, run.max_gap, run.violation_step, run.stuck,
                   run.promised_gap)


@dataclass(frozen=True)
class TrialsReport:
    """All trials: kept missions, violations, failures, re-plans, and the observed max gaps."""

    rows: tuple[TrialRow, ...]
    seed: int
    cycles: int
    recovery: str
    planned_gap: Fraction | None

    @property
    def trials(self) -> int:
        return len(self.rows)

    @property
    def kept(self) -> int:
        return sum(r.kept for r in self.rows)

    @property
    def violations(self) -> int:
        """Trials where the monitor found a violation inevitable."""
        return sum(r.violation_step is not None for r in self.rows)

    @property
    def stuck(self) -> int:
        """Trials where the car could not carry out its next command."""
        return sum(r.stuck is not None for r in self.rows)

    @property
    def replans(self) -> int:
        return sum(r.replans for r in self.rows)

    @property
    def failures(self) -> int:
        return sum(r.failures for r in self.rows)

    def _kept_gaps(self) -> list[Fraction]:
        return [r.max_gap for r in self.rows if r.kept and r.max_gap is not None]

    @property
    def worst_max_gap(self) -> Fraction | None:
        gaps = self._kept_gaps()
        return max(gaps) if gaps else None

    @property
    def median_max_gap(self) -> Fraction | None:
        gaps = self._kept_gaps()
        return statistics.median(gaps) if gaps else None

    @property
    def worst_promised_gap(self) -> Fraction | None:
        """The worst gap any re-plan of a kept trial promised (elapsed time included), None without re-plans."""
        gaps = [r.promised_gap for r in self.rows if r.kept and r.promised_gap is not None]
        return max(gaps) if gaps else None

    def to_json(self) -> dict[str, Any]:
        """Return the report as ``symplan simulate --trials N --json`` writes it (gaps exact, seconds)."""
        def minutes(x: Fraction | None) -> float | None:
            return None if x is None else round(float(x) / 60, 3)

        return {
            "trials": self.trials,
            "kept": self.kept,
            "violations": self.violations,
            "stuck": self.stuck,
            "failures": self.failures,
            "replans": self.replans,
            "recovery": self.recovery,
            "seed": self.seed,
            "cycles": self.cycles,
            "planned_gap_seconds": self.planned_gap,
            "worst_max_gap_seconds": self.worst_max_gap,
            "median_max_gap_seconds": self.median_max_gap,
            "worst_promised_gap_seconds": self.worst_promised_gap,
            "planned_gap_minutes": minutes(self.planned_gap),
            "worst_max_gap_minutes": minutes(self.worst_max_gap),
            "median_max_gap_minutes": minutes(self.median_max_gap),
            "rows": [
                {"trial": r.trial, "kept": r.kept, "failures": r.failures, "replans": r.replans,
                 "max_gap_seconds": r.max_gap, "promised_gap_seconds": r.promised_gap,
                 "violation_step": r.violation_step, "stuck": r.stuck}
                for r in self.rows
            ],
        }


def trial_rng(seed: int, k: int) -> random.Random:
    """Return the random source of trial ``k`` under ``seed``."""
    return random.Random(f"{seed}/{k}")


def run_trials(car: Car, mission: SimMission, plan: Plan, *, trials: int, seed: int,
               failures: FailureSource, recovery: Recovery, cycles: int = DEFAULT_CYCLES) -> TrialsReport:
    """Drive ``plan`` ``trials`` times with ``failures`` and ``recovery``; return the report."""
    from ..errors import ModelError

    if trials < 1:
        raise ModelError(f"trials must be at least 1, not {trials}")
    rows = []
    for k in range(trials):
        run = car.drive(plan, mission.pi, monitor=mission.monitor, failures=failures,
                        rng=trial_rng(seed, k), recovery=recovery, cycles=cycles)
        rows.append(TrialRow.of(k, run))
    return TrialsReport(tuple(rows), seed, cycles, recovery.name, car.planned_gap(plan, mission.pi))
