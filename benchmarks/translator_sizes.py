"""Measure the LTL → Büchi translator: states, transitions and seconds per formula family.

    .venv/bin/python benchmarks/translator_sizes.py            # prints the markdown tables
    .venv/bin/python benchmarks/translator_sizes.py --write    # also rewrites benchmarks/translator.md

Formula lists (retyped here in Spot syntax):
- missions A–G: the paper's section 5.2 (Smith et al., IJRR 2011), formula (1) form, π = u1 | u2;
  LTL2BA 1.1 and Spot 2.12 (`ltl2tgba -B`) state counts as given in our issue 2.
- dac: Dwyer, Avrunin, Corbett, "Property Specification Patterns for Finite-State
  Verification" (FMSP'98), the 55 LTL patterns in the numbering of Spot's `genltl --dac-patterns`.
- eh: Etessami & Holzmann, "Optimizing Büchi Automata" (CONCUR'00), 12 formulas (`genltl --eh-patterns`).
- sb: Somenzi & Bloem, "Efficient Büchi Automata from LTL Formulae" (CAV'00), the 27 formulas
  of `genltl --sb-patterns`.
- parametric families (`genltl` names): and-gf, and-f, u-left, u-right, or-gf, ccj-alpha,
  gh fair response θ_n of Gastin & Oddoux (CAV'01). Their reference column is the minimal
  Büchi automaton size proved by Cichoń, Czubak, Jasiński (DepCoS'09) where that paper gives one.
"""

from __future__ import annotations

import argparse
import pathlib
import platform
import sys
import time

from symplan.cases import load_missions
from symplan.ltl.parse import parse
from symplan.ltl.translate import translate

# The paper's missions A–G (§5.2, formula (1) form, π = u1 ∨ u2): encodings/missions.toml is
# their one source.
MISSIONS = {m.case: m.formula for m in load_missions().cases}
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
    "G((p1 & F p2) -> ((!p0 & !p2) U (p2 | ((p0 & !p2) U (p2 | ((!p0 & !p2) U (p2 | ((p0 & !p2) U (p2 | (!p0 U p2))))))))))",
    "G(p1 -> ((!p0 & !p2) U (p2 | ((p0 & !p2) U (p2 | ((!p0 & !p2) U (p2 | ((p0 & !p2) U (p2 | (!p0 W p2) | G p0)))))))))",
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


PARAMETRIC = {
    "and-gf n=1..6 (GF p1 & … & GF pn)": ([" & ".join(f"GF p{i}" for i in range(1, n + 1)) for n in range(1, 7)],
                                         [n + 1 for n in range(1, 7)]),
    "and-f n=1..5 (F p1 & … & F pn)": ([" & ".join(f"F p{i}" for i in range(1, n + 1)) for n in range(1, 6)],
                                      [2 ** n for n in range(1, 6)]),
    "or-gf n=1..6 (GF p1 \\| … \\| GF pn)": ([" | ".join(f"GF p{i}" for i in range(1, n + 1)) for n in range(1, 7)], None),
    "u-left n=2..7 ((p1 U p2) U …) U pn": ([_chain("U", n, True) for n in range(2, 8)], None),
    "u-right n=2..7 p1 U (p2 U (… U pn))": ([_chain("U", n, False) for n in range(2, 8)], None),
    "ccj-alpha n=1..3": ([_ccj_alpha(n) for n in range(1, 4)], None),
    "fair response θn n=1..4 (GO01)": ([_fair_response(n) for n in range(1, 5)], None),
}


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


def family_rows(name: str, formulas: list[str], reference) -> tuple[str, list[str]]:
    states = transitions = plain = 0
    seconds = worst = 0.0
    for formula in formulas:
        s, t, sec = measure(formula)
        plain += plain_go01(formula)
        states += s
        transitions += t
        seconds += sec
        worst = max(worst, sec)
    ref = "unknown" if reference is None else str(sum(reference))
    return f"| {name} | {len(formulas)} | {states} | {transitions} | {plain} | {ref} | {seconds:.2f} | {worst:.3f} |", []


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="rewrite benchmarks/translator.md")
    args = ap.parse_args(argv)
    out = []
    out.append("## Missions A–G (paper, section 5.2)\n")
    out.append("| case | states | transitions | plain GO01 (ours, no reductions) | LTL2BA 1.1 | Spot 2.12 `ltl2tgba -B` | seconds |")
    out.append("|---|---|---|---|---|---|---|")
    for case, formula in MISSIONS.items():
        s, t, sec = measure(formula)
        out.append(
            f"| {case} | {s} | {t} | {plain_go01(formula)} | {LTL2BA_MISSIONS[case]} | {SPOT_MISSIONS[case]} | {sec:.3f} |"
        )
    out.append("")
    out.append("## Standard families\n")
    out.append(
        "| family | formulas | states (total) | transitions (total) | plain GO01 states (total)"
        " | reference states (total) | seconds (total) | seconds (worst) |"
    )
    out.append("|---|---|---|---|---|---|---|---|")
    for name, formulas, ref in [
        ("Dwyer et al. specification patterns (dac)", DAC, None),
        ("Etessami–Holzmann (eh)", EH, None),
        ("Somenzi–Bloem (sb)", SB, None),
    ] + [(k, v[0], v[1]) for k, v in PARAMETRIC.items()]:
        row, _ = family_rows(name, formulas, ref)
        out.append(row)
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

"Reference states" for the parametric families is the proved minimum size of a Büchi
automaton (Cichoń, Czubak, Jasiński, DepCoS'09: n+1 for and-gf, 2^n for and-f). LTL2BA's own
per-formula sizes for the families are not reproduced here: we could not run LTL2BA (no
external binaries) and did not find them tabulated per family, so the column says "unknown"
rather than guess.
"""

if __name__ == "__main__":
    sys.exit(main())
