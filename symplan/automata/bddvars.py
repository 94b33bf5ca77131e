"""Name the BDD variables of automaton labels: proposition number i is the variable ``p<i>``.

Propositions may be called anything — ``_acc``, ``_c0``, ``a b``, ``x'`` — so a proposition's
own name never reaches the BDD manager: the i-th proposition of the sorted alphabet ``ap``
is the variable ``p<i>``, and every auxiliary variable the reductions declare starts with
``_`` (``aux``), so the two kinds can never collide. This module is the one place where
names become variables and variables become names again.
"""

from __future__ import annotations

from typing import Sequence

__all__ = ["prop_var", "prop_of_var", "prop_index", "aux"]


def prop_var(i: int) -> str:
    """Return the BDD variable name of the ``i``-th proposition."""
    return f"p{i}"


def prop_index(ap: Sequence[str]) -> dict[str, str]:
    """Return the map from each proposition of ``ap`` to its BDD variable name."""
    return {name: prop_var(i) for i, name in enumerate(ap)}


def prop_of_var(ap: Sequence[str], var: str) -> str:
    """Return the proposition of ``ap`` that the BDD variable ``var`` stands for."""
    if not var.startswith("p") or not var[1:].isdigit():
        raise ValueError(f"BDD variable {var!r} is not a proposition's")
    return ap[int(var[1:])]


def aux(name: str) -> str:
    """Return the BDD variable name of the auxiliary ``name`` (never a proposition's)."""
    return f"_{name}"
