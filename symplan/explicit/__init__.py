"""The explicit engine: the paper's Alg. 1–2 and Remark 4.12 on the reachable product, with numpy/scipy.

``solve(system, automaton, pi, cost="suffix") -> Lasso`` is the whole interface.
"""

from .optimal_run import solve

__all__ = ["solve"]
