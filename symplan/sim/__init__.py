"""The car simulator: plans executed on the road network as motion primitives, with failures.

``prepare`` bundles a mission on a road network; ``Car.drive`` executes a ``Plan`` (event log,
measured time between uploads); ``Monitor`` tracks the executed word through the mission's
Büchi automaton; ``FailureModel`` draws Remark 5.1's primitive failures; ``recovery_policy``
gives ``none`` (blind, as the paper's car) or ``replan``; ``run_trials`` repeats seeded runs.
"""

from .car import DEFAULT_CYCLES, Car, Event, Run, default_speed
from .failures import REMARK_5_1, FailureModel, ScriptedFailures, failure_outcome
from .mission import SimMission, prepare
from .monitor import Monitor, Tracking
from .primitives import KINDS, Primitive, PrimitiveTable, Timing
from .recovery import RECOVERIES, recovery_policy
from .trials import TrialsReport, run_trials

__all__ = [
    "DEFAULT_CYCLES", "Car", "Event", "Run", "default_speed",
    "REMARK_5_1", "FailureModel", "ScriptedFailures", "failure_outcome",
    "SimMission", "prepare", "Monitor", "Tracking",
    "KINDS", "Primitive", "PrimitiveTable", "Timing",
    "RECOVERIES", "recovery_policy", "TrialsReport", "run_trials",
]
