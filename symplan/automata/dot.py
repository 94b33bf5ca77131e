"""Draw a Büchi automaton in Graphviz DOT, with Spot's conventions.

Accepting states have a double circle (``peripheries=2``), each initial state an arrow from
an invisible node, each edge its guard in Spot's syntax as the label.
"""

from __future__ import annotations

from ..ltl.printer import to_spot
from .buchi import Buchi

__all__ = ["to_dot"]


def _quote(text: str) -> str:
    """Return ``text`` as a DOT string literal (quotes, backslashes and newlines escaped)."""
    escaped = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return f'"{escaped}"'


def to_dot(b: Buchi, name: str = "buchi") -> str:
    """Return ``b`` as a DOT digraph; states are nodes ``0..n-1`` labelled with their names."""
    lines = [f"digraph {_quote(name)} {{", "  rankdir=LR;", "  node [shape=circle];"]
    for s in sorted(b.initial):
        lines.append(f'  I{s} [label="", style=invis, width=0];')
        lines.append(f"  I{s} -> {s};")
    for s, state_name in enumerate(b.names):
        extra = ", peripheries=2" if s in b.accepting else ""
        lines.append(f"  {s} [label={_quote(state_name)}{extra}];")
    for src, guard, dst in b.edges:
        lines.append(f"  {src} -> {dst} [label={_quote(to_spot(guard))}];")
    lines.append("}")
    return "\n".join(lines) + "\n"
