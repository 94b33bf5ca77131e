"""Measure the LTL → Büchi translator: states, transitions and seconds per formula family.

    .venv/bin/python benchmarks/translator_sizes.py            # prints the markdown tables
    .venv/bin/python benchmarks/translator_sizes.py --write    # also rewrites benchmarks/translator.md
    .venv/bin/python benchmarks/translator_sizes.py --ltl2ba PATH   # re-measures LTL2BA with that binary

Without ``--ltl2ba`` the LTL2BA columns come from the numbers recorded in ``LTL2BA_MEASURED``
below; with it, every formula is run through the given binary (``-f``, in its SPIN syntax, with
a per-formula timeout), the columns show those fresh counts, and the measured table is printed
on stderr as Python so it can be pasted over ``LTL2BA_MEASURED``.

Formula lists (retyped here in Spot syntax):
- missions A–G: the paper's section 5.2 (Smith et al., IJRR 2011), formula (1) form, π = u1 | u2;
  LTL2BA 1.1 and Spot 2.12 (`ltl2tgba -B`) state counts as given in our issue 2.
- dac: Dwyer, Avrunin, Corbett, "Property Specification Patterns for Finite-State
  Verification" (FMSP'98), the 55 LTL patterns in the numbering of Spot's `genltl --dac-patterns`.
- eh: Etessami & Holzmann, "Optimizing Büchi Automata" (CONCUR'00), 12 formulas (`genltl --eh-patterns`).
- sb: Somenzi & Bloem, "Efficient Büchi Automata from LTL Formulae" (CAV'00), the 27 formulas
  of `genltl --sb-patterns`.
- parametric families (`genltl` names): and-gf, and-f, u-left, u-right, or-gf, ccj-alpha,
  gh fair response θ_n of Gastin & Oddoux (CAV'01). Their "proved minimum" column is the minimal
  Büchi automaton size proved by Cichoń, Czubak, Jasiński (DepCoS'09) where that paper gives one.
"""

from __future__ import annotations

import argparse
import pathlib
import platform
import re
import subprocess
import sys
import time

from symplan.workloads.cases import load_missions
from symplan.ltl import syntax as S
from symplan.ltl.parse import parse
from symplan.ltl.translate import translate

# The paper's missions A–G (§5.2, formula (1) form, π = u1 ∨ u2): encodings/missions.toml is
# their one source.
MISSIONS = {m.case: m.formula for m in load_missions().cases}
# LTL2BA 1.1 on the missions, as given in our issue 2; the binary described at LTL2BA_MEASURED
# reproduces all seven (which is how that build was validated).
LTL2BA_MISSIONS = {"A": 3, "B": 7, "C": 11, "D": 18, "E": 49, "F": 36, "G": 27}
SPOT_MISSIONS = {"A": 3, "B": 5, "C": 10, "D": 12, "E": 37, "F": 24, "G": 16}

DAC = [
    "G !p0",
    "F p2 -> (!p0 U p2)",
    "G(p1 -> G !p0)",
    "G((p1 & !p2 & F p2) -> (!p0 U p2))",
    "G(p1 & !p2 -> (!p0 W p2))",
    "F p0",
    "!p2 W (p0 & !p2)",
    "G !p1 | F(p1 & F p0)",
    "G(p1 & !p2 -> (!p2 W (p0 & !p2)))",
    "G(p1 & !p2 -> (!p2 U (p0 & !p2)))",
    "!p0 W (p0 W (!p0 W (p0 W G !p0)))",
    "F p2 -> ((!p0 & !p2) U (p2 | ((p0 & !p2) U (p2 | ((!p0 & !p2) U (p2 | ((p0 & !p2) U (p2 | (!p0 U p2)))))))))",
    "F p1 -> (!p1 U (p1 & (!p0 W (p0 W (!p0 W (p0 W G !p0))))))",
    "G((p1 & F p2) -> ((!p0 & !p2) U (p2 | ((p0 & !p2) U (p2 | ((!p0 & !p2) U (p2 | ((p0 & !p2) U (p2 | (!p0 U p2))))))))))",  # noqa: E501 (a formula of the published list, kept on one line)
    "G(p1 -> ((!p0 & !p2) U (p2 | ((p0 & !p2) U (p2 | ((!p0 & !p2) U (p2 | ((p0 & !p2) U (p2 | (!p0 W p2) | G p0)))))))))",  # noqa: E501 (a formula of the published list, kept on one line)
    "G p0",
    "F p2 -> (p0 U p2)",
    "G(p1 -> G p0)",
    "G((p1 & !p2 & F p2) -> (p0 U p2))",
    "G(p1 & !p2 -> (p0 W p2))",
    "!p0 W p3",
    "F p2 -> (!p0 U (p3 | p2))",
    "G !p1 | F(p1 & (!p0 W p3))",
    "G((p1 & !p2 & F p2) -> (!p0 U (p3 | p2)))",
    "G(p1 & !p2 -> (!p0 W (p3 | p2)))",
    "G(p0 -> F p3)",
    "F p2 -> (p0 -> (!p2 U (p3 & !p2))) U p2",
    "G(p1 -> G(p0 -> F p3))",
    "G((p1 & !p2 & F p2) -> ((p0 -> (!p2 U (p3 & !p2))) U p2))",
    "G(p1 & !p2 -> ((p0 -> (!p2 U (p3 & !p2))) W p2))",
    "F p0 -> (!p0 U (p3 & !p0 & X(!p0 U p4)))",
    "F p2 -> (!p0 U (p2 | (p3 & !p0 & X(!p0 U p4))))",
    "G !p1 | (!p1 U (p1 & F p0 -> (!p0 U (p3 & !p0 & X(!p0 U p4)))))",
    "G((p1 & F p2) -> (!p0 U (p2 | (p3 & !p0 & X(!p0 U p4)))))",
    "G(p1 -> (F p0 -> (!p0 U (p2 | (p3 & !p0 & X(!p0 U p4))))))",
    "F(p3 & X F p4) -> (!p3 U p0)",
    "F p2 -> (!(p3 & !p2 & X(!p2 U (p4 & !p2))) U (p2 | p0))",
    "G !p1 | (!p1 U (p1 & (F(p3 & X F p4) -> (!p3 U p0))))",
    "G((p1 & F p2) -> (!(p3 & !p2 & X(!p2 U (p4 & !p2))) U (p2 | p0)))",
    "G(p1 -> (!(p3 & !p2 & X(!p2 U (p4 & !p2))) U (p2 | p0) | G !(p3 & X F p4)))",
    "G(p3 & X F p4 -> X F(p4 & F p0))",
    "F p2 -> (p3 & X(!p2 U p4) -> X(!p2 U (p4 & F p0))) U p2",
    "G(p1 -> G(p3 & X F p4 -> X(!p4 U (p4 & F p0))))",
    "G((p1 & F p2) -> (p3 & X(!p2 U p4) -> X(!p2 U (p4 & F p0))) U p2)",
    "G(p1 -> (p3 & X(!p2 U p4) -> X(!p2 U (p4 & F p0))) U (p2 | G(p3 & X(!p2 U p4) -> X(!p2 U (p4 & F p0)))))",
    "G(p0 -> F(p3 & X F p4))",
    "F p2 -> (p0 -> (!p2 U (p3 & !p2 & X(!p2 U p4)))) U p2",
    "G(p1 -> G(p0 -> (p3 & X F p4)))",
    "G((p1 & F p2) -> (p0 -> (!p2 U (p3 & !p2 & X(!p2 U p4)))) U p2)",
    "G(p1 -> (p0 -> (!p2 U (p3 & !p2 & X(!p2 U p4)))) U (p2 | G(p0 -> (p3 & X F p4))))",
    "G(p0 -> F(p3 & !p5 & X(!p5 U p4)))",
    "F p2 -> (p0 -> (!p2 U (p3 & !p2 & !p5 & X((!p2 & !p5) U p4)))) U p2",
    "G(p1 -> G(p0 -> (p3 & !p5 & X(!p5 U p4))))",
    "G((p1 & F p2) -> (p0 -> (!p2 U (p3 & !p2 & !p5 & X((!p2 & !p5) U p4)))) U p2)",
    "G(p1 -> (p0 -> (!p2 U (p3 & !p2 & !p5 & X((!p2 & !p5) U p4)))) U (p2 | G(p0 -> (p3 & !p5 & X(!p5 U p4)))))",
]

EH = [
    "p0 U (p1 & G p2)",
    "p0 U (p1 & X(p2 U p3))",
    "p0 U (p1 & X(p2 & F(p3 & X F(p4 & X F(p5 & X F p6)))))",
    "F(p0 & X G p1)",
    "F(p0 & X(p1 & X F p2))",
    "F(p0 & X(p1 U p2))",
    "FG p0 | GF p1",
    "G(p0 -> (p1 U p2))",
    "G(p0 & X F(p1 & X F(p2 & X F p3)))",
    "GF p0 & GF p1 & GF p2 & GF p3 & GF p4",
    "(p0 U (p1 U p2)) | (p1 U (p2 U p0)) | (p2 U (p0 U p1))",
    "G(p0 -> (p1 U (G p2 | G p3)))",
]

SB = [
    "p0 U p1",
    "p0 U (p1 U p2)",
    "!(p0 U (p1 U p2))",
    "GF p0 -> GF p1",
    "F p0 U G p1",
    "G p0 U p1",
    "!(F F p0 <-> F p)",
    "!(GF p0 -> GF p)",
    "!(GF p0 <-> GF p)",
    "p0 R (p0 | p1)",
    "(X p0 U X p1) | !X(p0 U p1)",
    "(X p0 U p1) | !X(p0 U (p0 & p1))",
    "G(p0 -> F p1) & ((X p0 U p1) | !X(p0 U (p0 & p1)))",
    "G(p0 -> F p1) & ((X p0 U X p1) | !X(p0 U p1))",
    "G(p0 -> F p1)",
    "!G(p0 -> X(p1 R p2))",
    "!(FG p0 | FG p1)",
    "G(F p0 & F p1)",
    "F p0 & F !p0",
    "(X p1 & p2) R X(((p3 U p0) R p2) U (p3 R p2))",
    "(G(p1 | GF p0) & G(p2 | GF !p0)) | G p1 | G p2",
    "(G(p1 | FG p0) & G(p2 | FG !p0)) | G p1 | G p2",
    "!((G(p1 | GF p0) & G(p2 | GF !p0)) | G p1 | G p2)",
    "!((G(p1 | FG p0) & G(p2 | FG !p0)) | G p1 | G p2)",
    "G(p1 | X G p0) & G(p2 | X G !p0)",
    "G(p1 | (X p0 & X !p0))",
    "(p0 U p0) | (p1 U p0)",
]


def _chain(op: str, n: int, left: bool) -> str:
    names = [f"p{i}" for i in range(1, n + 1)]
    if left:
        text = names[0]
        for p in names[1:]:
            text = f"({text} {op} {p})"
        return text
    text = names[-1]
    for p in reversed(names[:-1]):
        text = f"({p} {op} {text})"
    return text


def u_left_fooling_set(n: int) -> list[tuple[list[frozenset], list[frozenset], list[frozenset]]]:
    """Return 2^(n-1) words (u, v, cycle) proving that every Büchi automaton of u-left n has
    at least 2^(n-1) states.

    With φ1 = p1 and φk = φ(k-1) U pk, reading a letter turns φk into true when pk holds, else
    into φk ∧ (what φ(k-1) becomes). So for S ⊆ {2..n}, after u_S = {p1} · ({p1} ∪ {pi : i ∉ S})
    what remains of φn is the conjunction of the φk, k ∈ S; and v_S = {pk : k ∈ S} · ∅^ω
    satisfies φk exactly for k ∈ S. Hence u_S v_T satisfies φn iff S ⊆ T: for S ≠ T one of the
    two crossings fails, so no two u_S can lead an automaton's accepting runs to one state
    (a fooling set; ``check_fooling_set`` verifies it on the lassos).
    """
    from itertools import combinations

    rest = range(2, n + 1)
    words = []
    for r in range(n):
        for subset in combinations(rest, r):
            u = [frozenset({"p1"}), frozenset({"p1"} | {f"p{i}" for i in rest if i not in subset})]
            words.append((u, [frozenset(f"p{k}" for k in subset)], [frozenset()]))
    return words


def check_fooling_set(formula: str, words) -> bool:
    """Tell whether each u·v·cycle^ω satisfies ``formula`` and, for each two, a crossing does not."""
    from symplan.ltl.lasso import holds_on_lasso

    f = parse(formula)
    holds = [[holds_on_lasso(f, u + v, c) for v, c in ((v, c) for _, v, c in words)] for u, _, _ in words]
    return all(holds[i][i] for i in range(len(words))) and all(
        not (holds[i][j] and holds[j][i]) for i in range(len(words)) for j in range(i)
    )


def _ccj_alpha(n: int) -> str:
    def nest(v: str) -> str:
        text = f"{v}{n}"
        for i in range(n - 1, 0, -1):
            text = f"{v}{i} & F({text})"
        return f"F({text})"

    return f"{nest('p')} & {nest('q')}"


def _fair_response(n: int) -> str:
    fair = " & ".join(f"GF p{i}" for i in range(1, n + 1))
    return f"!(({fair}) -> G(q -> F r))"


PARAMETRIC = [  # (key, display name, formulas, proved minimum sizes or None)
    ("and-gf", "and-gf n=1..6 (GF p1 & … & GF pn)",
     [" & ".join(f"GF p{i}" for i in range(1, n + 1)) for n in range(1, 7)], [n + 1 for n in range(1, 7)]),
    ("and-f", "and-f n=1..5 (F p1 & … & F pn)",
     [" & ".join(f"F p{i}" for i in range(1, n + 1)) for n in range(1, 6)], [2 ** n for n in range(1, 6)]),
    ("or-gf", "or-gf n=1..6 (GF p1 \\| … \\| GF pn)",
     [" | ".join(f"GF p{i}" for i in range(1, n + 1)) for n in range(1, 7)], None),
    ("u-left", "u-left n=2..7 ((p1 U p2) U …) U pn", [_chain("U", n, True) for n in range(2, 8)],
     [2 ** (n - 1) for n in range(2, 8)]),
    ("u-right", "u-right n=2..7 p1 U (p2 U (… U pn))", [_chain("U", n, False) for n in range(2, 8)], None),
    ("ccj-alpha", "ccj-alpha n=1..3", [_ccj_alpha(n) for n in range(1, 4)], None),
    ("fair-response", "fair response θn n=1..4 (GO01)", [_fair_response(n) for n in range(1, 5)], None),
]

# Families whose automata stay small while the generalized automaton has one acceptance mark
# per operand: the translator's time, not its size, is what they test. Each cell is one run.
SCALING = [  # (key, display name, formula for n)
    ("u-chain", "p0 U p1 U … U p(n-1)", lambda n: " U ".join(f"p{i}" for i in range(n))),
    ("u-chain3", "p0 U p1 U p2 U p0 U … (n operands over 3 propositions)",
     lambda n: " U ".join(f"p{i % 3}" for i in range(n))),
    ("and-gf", "GF p1 & … & GF pn", lambda n: " & ".join(f"GF p{i}" for i in range(1, n + 1))),
]
SCALING_N = (8, 10, 12, 16, 20)
# The same cells at commit eefbbc1, before the work limit and the fixes of 9ad0622 (one run
# each in a subprocess killed after 60 s; states, seconds).
SCALING_BEFORE = {
    "u-chain": {8: "8, 0.05", 10: "10, 0.06", 12: "12, 0.16", 16: "16, 4.10", 20: "killed after 60 s"},
    "u-chain3": {8: "6, 0.05", 10: "7, 0.05", 12: "9, 0.05", 16: "11, 0.09", 20: "14, 0.82"},
    "and-gf": {8: "9, 0.13", 10: "11, 0.23", 12: "13, 2.25", 16: "killed after 60 s",
               20: "transition limit, 0.55"},
}

FAMILIES = [
    ("dac", "Dwyer et al. specification patterns (dac)", DAC, None),
    ("eh", "Etessami–Holzmann (eh)", EH, None),
    ("sb", "Somenzi–Bloem (sb)", SB, None),
] + PARAMETRIC

# LTL2BA 1.1's Büchi state counts, one per formula in the order of the lists above. Measured
# 2026-12-12 with `--ltl2ba PATH` on a binary built outside this repository, for measurement
# only, from the public LTL2BA 1.1 C sources as stored in GitHub utwente-fmt/ltl2ba
# (alternating.c, buchi.c, generalized.c, util.c at commit 92bed4de; main.c, ltl2ba.h at
# 57b713c3; lex.c, parse.c at 2e9e1a61; cache.c, rewrt.c at 42f23344; mem.c, set.c, trans.c at
# d71bf20d; its CMake project says version 1.1, the binary has no -v option), compiled with
# gcc 12.2 `-O2 -DNXT -fcommon` (NXT enables X as in LTL2BA's own build; -fcommon restores the
# pre-GCC-10 linking of its shared tentative definitions), algorithm untouched. A count is the
# number of labels in the never claim (`T0_init:`, `T1_S3:`, `accept_S2:`, `accept_all:`), one
# per Büchi state including the initial one; this rule reproduces the issue's mission numbers
# A–G (3, 7, 11, 18, 49, 36, 27) and Cichoń et al.'s 25 states for ccj-alpha n=3.
LTL2BA_MEASURED = {
    "dac": [1, 4, 2, 4, 2, 2, 2, 5, 2, 2, 5, 8, 8, 16, 10, 1, 4, 2, 4, 2, 2, 4, 5, 4, 2, 2, 6, 3, 8, 3,
            5, 5, 5, 10, 10, 5, 6, 7, 8, 12, 11, 20, 12, 35, 31, 5, 10, 4, 16, 24, 5, 10, 4, 16, 24],
    "eh": [2, 3, 7, 2, 4, 3, 5, 2, 8, 6, 8, 4],
    "sb": [2, 3, 3, 5, 6, 4, 7, 3, 11, 2, 1, 4, 6, 2, 2, 3, 3, 3, 4, 21, 11, 12, 12, 10, 3, 1, 2],
    "and-gf": [2, 3, 4, 5, 6, 7],
    "and-f": [2, 4, 8, 16, 32],
    "or-gf": [2, 2, 2, 2, 2, 2],
    "u-left": [2, 6, 15, 37, 89, 209],
    "u-right": [2, 3, 4, 5, 6, 7],
    "ccj-alpha": [4, 12, 25],
    "fair-response": [3, 4, 5, 6],
}
LTL2BA_TIMEOUT_S = 120  # per formula, when --ltl2ba runs a binary


def ltl2ba_syntax(f: S.Formula) -> str:
    """Write ``f`` in LTL2BA's input syntax (SPIN's: && || ! -> <-> U V [] <> X), fully parenthesized.

    LTL2BA has no W or M: ``a W b`` is written ``b V (b || a)`` and ``a M b`` as ``b U (b && a)``.
    For W that is the form on which LTL2BA does better (the other one, ``(a U b) || [] a``, gives
    it 449 states instead of 425 on dac), so the comparison is the harder one for us.
    """
    if isinstance(f, S.Const):
        return "true" if f.value else "false"
    if isinstance(f, S.Prop):
        if not re.fullmatch(r"[a-z][a-zA-Z0-9_]*", f.name):
            raise ValueError(f"proposition {f.name!r} cannot be written in LTL2BA's syntax")
        return f.name
    if isinstance(f, S.Not):
        return f"!({ltl2ba_syntax(f.arg)})"
    if isinstance(f, (S.And, S.Or)):
        op = " && " if isinstance(f, S.And) else " || "
        return "(" + op.join(ltl2ba_syntax(a) for a in f.args) + ")"
    unary = {S.Next: "X", S.Finally: "<>", S.Globally: "[]"}
    if type(f) in unary:
        return f"{unary[type(f)]}({ltl2ba_syntax(f.arg)})"
    a, b = ltl2ba_syntax(f.left), ltl2ba_syntax(f.right)
    binary = {S.Implies: "->", S.Equiv: "<->", S.Until: "U", S.Release: "V"}
    if type(f) in binary:
        return f"({a} {binary[type(f)]} {b})"
    if isinstance(f, S.Xor):
        return f"!({a} <-> {b})"
    if isinstance(f, S.WeakUntil):
        return f"({b} V ({b} || {a}))"
    if isinstance(f, S.StrongRelease):
        return f"({b} U ({b} && {a}))"
    raise TypeError(f"unknown formula node {type(f).__name__}")


def ltl2ba_states(binary: str, formula: str) -> int | None:
    """Return the number of states in the never claim ``binary -f`` prints (None on failure or timeout)."""
    text = ltl2ba_syntax(parse(formula))
    if len(text) >= 4096:  # LTL2BA copies the formula into a 4096-byte buffer unchecked
        return None
    try:
        run = subprocess.run([binary, "-f", text], capture_output=True, text=True, timeout=LTL2BA_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return None
    if run.returncode != 0 or "never {" not in run.stdout:
        return None
    return len(re.findall(r"^\S+:$", run.stdout, re.MULTILINE))


def plain_go01(formula: str) -> int:
    """Return the states of the same pipeline with every reduction off (GO01's constructions
    with their pruning, the textbook degeneralization, unreachable/dead states removed)."""
    from symplan.automata.reduce import Graph, new_manager, trim
    from symplan.ltl.normal import nnf
    from symplan.ltl.syntax import props
    from symplan.ltl.translate.alternating import build_alternating
    from symplan.ltl.translate.degeneralize import degeneralize
    from symplan.ltl.translate.generalized import build_generalized

    f = nnf(parse(formula))
    ap = tuple(sorted(props(f)))
    bdd = new_manager(ap)
    gba = build_generalized(build_alternating(f, ap, bdd, 100000), 100000)
    g = Graph(bdd, ap, len(gba.states), gba.initial, gba.edges, gba.num_marks, None)
    return trim(degeneralize(g, 100000)).num_states


def measure(formula: str) -> tuple[int, int, float]:
    """Return (states, transitions, seconds) of translating ``formula`` (best of three runs)."""
    f = parse(formula)
    best = float("inf")
    b = None
    for _ in range(3):
        t = time.perf_counter()
        b = translate(f)
        best = min(best, time.perf_counter() - t)
    return b.num_states, b.num_transitions, best


def family_rows(name: str, formulas: list[str], reference, ltl2ba) -> tuple[str, list[tuple[str, int, int]]]:
    """Return the family's table row and the formulas where ours is larger than LTL2BA (formula, ours, LTL2BA)."""
    ours = []
    transitions = plain = 0
    seconds = worst = 0.0
    for formula in formulas:
        s, t, sec = measure(formula)
        ours.append(s)
        plain += plain_go01(formula)
        transitions += t
        seconds += sec
        worst = max(worst, sec)
    ref = "unknown" if reference is None else str(sum(reference))
    larger = []
    if ltl2ba is None:
        theirs_total = verdict = count = "unknown"
    else:
        # A formula LTL2BA failed on (timeout, error) is left out of both totals.
        known = [i for i, c in enumerate(ltl2ba) if c is not None]
        missing = len(formulas) - len(known)
        theirs = sum(ltl2ba[i] for i in known)
        theirs_total = str(theirs) + (f" ({missing} failed)" if missing else "")
        verdict = "yes" if sum(ours[i] for i in known) <= theirs else "**no**"
        larger = [(formulas[i], ours[i], ltl2ba[i]) for i in known if ours[i] > ltl2ba[i]]
        count = str(len(larger))
    return (
        f"| {name} | {len(formulas)} | {sum(ours)} | {transitions} | {plain} | {theirs_total} | {verdict} | {count}"
        f" | {ref} | {seconds:.2f} | {worst:.3f} |",
        larger,
    )


def scaled(formula: str) -> tuple[str, str, str]:
    """Return (states, transitions, seconds) of one translation, or ("limit", which limit, seconds)."""
    from symplan.errors import ResourceLimit

    t = time.perf_counter()
    try:
        b = translate(parse(formula))
    except ResourceLimit as e:
        which = re.search(r"the (\w+) limit|exceeds \d+ states", str(e))
        name = "state" if which is None or which.group(1) is None else which.group(1)
        return "limit", f"{name} limit", f"{time.perf_counter() - t:.2f}"
    return str(b.num_states), str(b.num_transitions), f"{time.perf_counter() - t:.2f}"


def scaling_table() -> list[str]:
    """Return the markdown rows of the SCALING families at SCALING_N."""
    out = [
        "| family | n | states | transitions | seconds | before (eefbbc1): states, seconds |",
        "|---|---|---|---|---|---|",
    ]
    for key, name, make in SCALING:
        for n in SCALING_N:
            states, transitions, seconds = scaled(make(n))
            before = SCALING_BEFORE[key].get(n, "not measured")
            cell = name.replace("|", "\\|")
            out.append(f"| {cell} | {n} | {states} | {transitions} | {seconds} | {before} |")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="rewrite benchmarks/translator.md")
    ap.add_argument("--ltl2ba", metavar="PATH", help="an LTL2BA binary to re-measure its sizes with")
    args = ap.parse_args(argv)
    if args.ltl2ba:
        ltl2ba = {key: [ltl2ba_states(args.ltl2ba, f) for f in formulas] for key, _, formulas, _ in FAMILIES}
        missions = {case: ltl2ba_states(args.ltl2ba, f) for case, f in MISSIONS.items()}
        if missions != LTL2BA_MISSIONS:
            print(f"warning: {args.ltl2ba} gives {missions} on the missions, not LTL2BA 1.1's "
                  f"{LTL2BA_MISSIONS}", file=sys.stderr)
        print("LTL2BA_MEASURED = " + repr(ltl2ba), file=sys.stderr)
    else:
        ltl2ba = LTL2BA_MEASURED
        missions = LTL2BA_MISSIONS
    for n in range(2, 8):  # the u-left minimum in the table rests on these
        if not check_fooling_set(_chain("U", n, True), u_left_fooling_set(n)):
            raise AssertionError(f"the u-left n={n} fooling set does not hold")
    out = []
    out.append("## Missions A–G (paper, section 5.2)\n")
    out.append("| case | states | transitions | plain GO01 (ours, no reductions) | LTL2BA 1.1 | "
               "Spot 2.12 `ltl2tgba -B` | seconds |")
    out.append("|---|---|---|---|---|---|---|")
    for case, formula in MISSIONS.items():
        s, t, sec = measure(formula)
        out.append(
            f"| {case} | {s} | {t} | {plain_go01(formula)} | {missions[case]} | {SPOT_MISSIONS[case]} | {sec:.3f} |"
        )
    out.append("")
    out.append("## Standard families\n")
    out.append(
        "| family | formulas | states (total) | transitions (total) | plain GO01 states (total)"
        " | LTL2BA 1.1 states (total) | ours ≤ LTL2BA (total) | formulas where ours > LTL2BA"
        " | proved minimum states (total) | seconds (total) | seconds (worst) |"
    )
    out.append("|---|---|---|---|---|---|---|---|---|---|---|")
    larger = []
    for key, name, formulas, ref in FAMILIES:
        row, worse = family_rows(name, formulas, ref, ltl2ba.get(key))
        out.append(row)
        larger.extend((name, *w) for w in worse)
    out.append("")
    out.append("### Formulas where ours is larger than LTL2BA\n")
    if larger:
        out.append("| family | formula | ours | LTL2BA 1.1 |")
        out.append("|---|---|---|---|")
        for fam, f, o, t in larger:
            cell = f.replace("|", "\\|")  # a bare | would end the table cell, even inside backticks
            out.append(f"| {fam} | `{cell}` | {o} | {t} |")
    else:
        out.append("None.")
    out.append("")
    out.append("## Many acceptance marks: time, and the limits, as n grows\n")
    out.extend(scaling_table())
    text = "\n".join(out)
    print(text)
    if args.write:
        path = pathlib.Path(__file__).with_name("translator.md")
        path.write_text(_HEADER.format(python=platform.python_version()) + text + "\n" + _FOOTER)
    return 0


_HEADER = """# Translator sizes (LTL → state-based Büchi)

Regenerate with `.venv/bin/python benchmarks/translator_sizes.py --write` (Python {python};
seconds are the best of three runs of `translate` on a parsed formula, on the 2-core shared
development machine, so they carry noise). Formula sources are listed in the script's docstring.

"""
_FOOTER = """
"Plain GO01" is our own pipeline with every reduction switched off: Gastin & Oddoux's
alternating and generalized automata with their transition pruning (plus our one-state
G F φ, see `alternating.py`), the textbook level degeneralization, then only unreachable and
dead states removed. It is not LTL2BA (which also merges equivalent states), only a measure
of what the reductions buy.

Known third-party numbers: for ccj-alpha n=3, F(p1&F(p2&Fp3)) & F(q1&F(q2&Fq3)), Cichoń et
al. report LTL2BA 25 states, Spot (of 2009) 31, minimum 16; we build 16 (n=1..3: 4, 9, 16).

"LTL2BA 1.1" numbers are measured (how, and the binary's provenance, is in the comment at
`LTL2BA_MEASURED` in the script; `--ltl2ba PATH` re-measures with a binary): the number of
states of the never claim LTL2BA prints for the formula written in its SPIN syntax (a W b as
`b V (b || a)`). "Ours ≤ LTL2BA" compares the family totals; the last table lists every single
formula where our automaton is larger.

"Many acceptance marks": one translation per cell, default limits (`--max-states` 5000, so
100,000 transitions and 2,000,000 work steps, see `symplan/automata/limits.py`); "limit" is
the ResourceLimit the translator raised, named by the limit it hit. and-gf n had 2^n
transitions in its generalized automaton, so it reached the transition limit at n = 17; from
7 recurrences on they now share one mark kept by a level counter (`generalized.py`), n + 1
states as before, O(n) transitions per state (benchmarks/translator_scale.md has more).
The "before" column was measured at eefbbc1 (the commit before these fixes) the same way,
each cell in a subprocess killed after 60 s.

"Proved minimum" for the parametric families is the proved minimum size of a Büchi automaton
(Cichoń, Czubak, Jasiński, DepCoS'09: n+1 for and-gf, 2^n for and-f; for u-left, 2^(n-1) by the
fooling set of `u_left_fooling_set` in the script, which checks it on every run). So u-left's
doubling is the language's, not the translator's: no reduction or rewrite can remove it, and
LTL2BA 1.1 (2, 6, 15, 37, 89, 209) is above the minimum from n=3 on.
"""

if __name__ == "__main__":
    sys.exit(main())
