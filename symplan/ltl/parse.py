"""Read LTL formulas in Spot's syntax (SPIN's spellings accepted) into ``syntax.py`` values.

The grammar is ``grammar.lark`` (one rule per precedence level, Spot's table). Lark's own
exceptions never leave this module: every failure is an ``LTLSyntaxError`` whose message says
what was expected ("missing right operand for 'U'", "unbalanced parenthesis", ...) and whose
1-based column points at the fault.
"""

from __future__ import annotations

import functools
import hashlib
import json
import re
from pathlib import Path

from typing import Any, cast

import lark
from lark import Lark, Token, Transformer, v_args
from lark.exceptions import LarkError, UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from ..errors import LTLSyntaxError
from .names import KEYWORDS, NAME_PATTERN
from .syntax import (
    FALSE, TRUE, And, Equiv, Finally, Formula, Globally, Implies, Next, Not, Or, Prop, Release,
    StrongRelease, Until, WeakUntil, Xor, is_propositional,
)

__all__ = ["parse", "parse_propositional", "as_formulas", "NAME_PATTERN", "KEYWORDS", "MAX_DEPTH"]

#: The deepest operator nesting accepted (X X a nests 2 deep). Formula values hash and print recursively, so a
#: deeper formula would fail later with a RecursionError; it is refused here, clearly.
MAX_DEPTH = 400


_BINARY = {
    "_IMPLIES", "_EQUIV", "_OR", "_XOR_SIGN", "_XOR_WORD", "_AND",
    "_UNTIL", "_RELEASE", "_WEAK_UNTIL", "_STRONG_RELEASE",
}
_UNARY = {"_NOT", "_NEXT", "_FINALLY", "_GLOBALLY"}
_OPERAND = {"NAME", "QUOTED", "TRUE", "FALSE", "CAPITALIZED"}
_TEMPORAL = {"_NEXT", "_FINALLY", "_GLOBALLY", "_UNTIL", "_RELEASE", "_WEAK_UNTIL", "_STRONG_RELEASE"}
# Characters that may make up an operator; an unknown operator is reported as the whole run.
_OPERATOR_CHARS = set("!&|^<>=-~/\\[]%*+:;,.@#$?'`{}")


def _flat(kind: type[And] | type[Or], args: tuple[Formula, ...]) -> Formula:
    out: list[Formula] = []
    for a in args:
        out.extend(a.args if isinstance(a, kind) else (a,))
    return kind(tuple(out))


def _start(t: Token) -> int:
    """Return the token's offset in the text (the lexer always sets it; lark's types allow None)."""
    assert t.start_pos is not None
    return t.start_pos


def _end(t: Token) -> int:
    """Return the offset just after the token (set by the lexer, as ``_start``)."""
    assert t.end_pos is not None
    return t.end_pos


def _unquote(token: str) -> str:
    return re.sub(r"\\(.)", r"\1", token[1:-1], flags=re.DOTALL)


@v_args(inline=True)
class _Build(Transformer):
    """Turn each grammar rule into its syntax node (run inside the LALR parser)."""

    def prop(self, tok: Token) -> Formula:
        return Prop(str(tok))

    def quoted(self, tok: Token) -> Formula:
        return Prop(_unquote(str(tok)))

    def true(self, _tok: Token) -> Formula:
        return TRUE

    def false(self, _tok: Token) -> Formula:
        return FALSE

    def not_(self, a: Formula) -> Formula:
        return Not(a)

    def next_(self, a: Formula) -> Formula:
        return Next(a)

    def finally_(self, a: Formula) -> Formula:
        return Finally(a)

    def globally(self, a: Formula) -> Formula:
        return Globally(a)

    def until(self, a: Formula, b: Formula) -> Formula:
        return Until(a, b)

    def release(self, a: Formula, b: Formula) -> Formula:
        return Release(a, b)

    def weak_until(self, a: Formula, b: Formula) -> Formula:
        return WeakUntil(a, b)

    def strong_release(self, a: Formula, b: Formula) -> Formula:
        return StrongRelease(a, b)

    def conjunction(self, *args: Formula) -> Formula:
        return _flat(And, args)

    def disjunction(self, *args: Formula) -> Formula:
        return _flat(Or, args)

    def exclusive(self, *args: Formula) -> Formula:
        # xor is left-associative, as in Spot: a xor b xor c = (a xor b) xor c.
        out = args[0]
        for a in args[1:]:
            out = Xor(out, a)
        return out

    def implies(self, a: Formula, b: Formula) -> Formula:
        return Implies(a, b)

    def equiv(self, a: Formula, b: Formula) -> Formula:
        return Equiv(a, b)


_OPTIONS: dict[str, Any] = {"start": "formula", "parser": "lalr", "lexer": "basic"}


def _grammar() -> str:
    return (Path(__file__).with_name("grammar.lark")).read_text(encoding="utf-8")


@functools.lru_cache(maxsize=1)
def _parser() -> Lark:
    """Return the parser of ``grammar.lark``: from the tables in ``parse_tables.py`` when they
    were made from this grammar by this version of lark (building the tables is most of the
    time a short command spends parsing), else built from the grammar."""
    grammar = _grammar()
    from . import parse_tables

    if (lark.__version__ == parse_tables.LARK_VERSION
            and hashlib.sha256(grammar.encode()).hexdigest() == parse_tables.GRAMMAR_SHA256):
        # Lark's own loader (what its cache and standalone parsers use).
        data, memo = json.loads(parse_tables.TABLES, object_hook=_decode)
        return Lark._load_from_dict(data, memo, transformer=_Build())
    return Lark(grammar, transformer=_Build(), **_OPTIONS)


# The tables are JSON (one string literal: quick to compile where no bytecode cache is kept,
# quick to read); lark's tuples and dictionaries with integer keys are spelled as objects
# with one of these keys.
_TUPLE, _ITEMS = "#tuple", "#items"


def _encode(x: Any) -> Any:
    if isinstance(x, dict):
        if all(isinstance(k, str) and not k.startswith("#") for k in x):
            return {k: _encode(v) for k, v in x.items()}
        return {_ITEMS: [[k, _encode(v)] for k, v in x.items()]}
    if isinstance(x, tuple):
        return {_TUPLE: [_encode(v) for v in x]}
    if isinstance(x, list):
        return [_encode(v) for v in x]
    return x


def _decode(d: dict[str, Any]) -> Any:
    if len(d) == 1:
        if _TUPLE in d:
            return tuple(d[_TUPLE])
        if _ITEMS in d:
            return {k: v for k, v in d[_ITEMS]}
    return d


def tables_source() -> str:
    """Return the text of ``parse_tables.py`` for ``grammar.lark`` and the installed lark."""
    from lark.grammar import Rule
    from lark.lexer import TerminalDef

    grammar = _grammar()
    tables = json.dumps(_encode(Lark(grammar, **_OPTIONS).memo_serialize([TerminalDef, Rule])),
                        separators=(",", ":"), ensure_ascii=True)
    pieces = [tables[i:i + 100] for i in range(0, len(tables), 100)]
    return "\n".join([
        '"""The LALR tables of grammar.lark as lark builds them (generated: do not edit).',
        "",
        "``python -m symplan.ltl.parse`` rewrites this file; ``parse.py`` uses it only while the grammar",
        "and lark's version are the ones below, and builds the parser from the grammar otherwise.",
        '"""',
        "",
        f"LARK_VERSION = {lark.__version__!r}",
        f"GRAMMAR_SHA256 = {hashlib.sha256(grammar.encode()).hexdigest()!r}",
        "TABLES = (",
        *(f"    {p!r}" for p in pieces),
        ")",
        "",
    ])


def parse(text: str) -> Formula:
    """Parse the LTL formula ``text`` (Spot syntax, SPIN spellings accepted).

    Raises ``LTLSyntaxError`` with the 1-based column of the fault.
    """
    from ..arguments import require

    require(text, str, "parse", "text", "LTL text (a str)")
    tokens = _tokens(text)
    _check_tokens(text, tokens)
    try:
        f = cast(Formula, _parser().parse(text))  # the transformer builds Formula nodes, not trees
    except UnexpectedToken as e:
        raise _explain(text, tokens, e.token) from None
    except UnexpectedInput as e:  # not expected after _tokens(), but never leak lark's errors
        raise LTLSyntaxError("cannot parse the formula", text, getattr(e, "column", 0) or 0) from None
    except LarkError as e:
        raise LTLSyntaxError(f"cannot parse the formula ({type(e).__name__})", text, 0) from None
    depth = _depth(f)
    if depth > MAX_DEPTH:
        raise LTLSyntaxError(
            f"formula nested {depth} operators deep; at most {MAX_DEPTH} are supported", text, 1)
    return f


def _depth(f: Formula) -> int:
    """Return how many operators deep ``f`` nests (an atom: 0), without recursion."""
    deepest, stack = 0, [(f, 0)]
    while stack:
        g, d = stack.pop()
        deepest = max(deepest, d)
        stack.extend((k, d + 1) for k in g.children())
    return deepest


def parse_propositional(text: str, what: str = "--pi") -> Formula:
    """Parse ``text`` as a propositional formula; ``what`` names it in the error message."""
    f = parse(text)
    if not is_propositional(f):
        tok = next(t for t in _tokens(text) if t.type in _TEMPORAL)
        raise LTLSyntaxError(
            f"{what} must be propositional, but it uses the temporal operator '{tok}'",
            text, _start(tok) + 1,
        )
    return f


def _tokens(text: str) -> list[Token]:
    """Lex ``text`` completely, turning an unknown character into an ``LTLSyntaxError``."""
    try:
        return list(_parser().lex(text))
    except UnexpectedCharacters as e:
        pos = cast(int, e.pos_in_stream)  # always set when the lexer stops at a character
        char = text[pos]
        if char == '"':
            raise LTLSyntaxError("unclosed quotation mark", text, pos + 1) from None
        if char in _OPERATOR_CHARS:
            end = pos
            while end < len(text) and text[end] in _OPERATOR_CHARS:
                end += 1
            raise LTLSyntaxError(f"unknown operator '{text[pos:end]}'", text, pos + 1) from None
        raise LTLSyntaxError(
            f"unexpected character {char!r} (an unquoted proposition starts with a lowercase "
            "letter or _; put other names in double quotes)", text, pos + 1,
        ) from None


def _check_tokens(text: str, tokens: list[Token]) -> None:
    """Reject what a token scan can name precisely: emptiness, bad names, unbalanced parentheses."""
    if not tokens:
        raise LTLSyntaxError("empty formula", text, 1)
    open_at: list[Token] = []
    for t in tokens:
        if t.type == "CAPITALIZED":
            raise LTLSyntaxError(
                f"proposition {t} starts with an uppercase letter; write it in double quotes: \"{t}\"",
                text, _start(t) + 1,
            )
        if t.type == "QUOTED" and len(t) == 2:
            raise LTLSyntaxError("empty proposition name \"\"", text, _start(t) + 1)
        if t.type == "_LPAR":
            open_at.append(t)
        elif t.type == "_RPAR":
            if not open_at:
                raise LTLSyntaxError(
                    "unbalanced parenthesis: ')' without a matching '('", text, _start(t) + 1)
            open_at.pop()
    if open_at:
        raise LTLSyntaxError(
            "unbalanced parenthesis: '(' is never closed", text, _start(open_at[-1]) + 1)


def _explain(text: str, tokens: list[Token], bad: Token) -> LTLSyntaxError:
    """Say in words why the parser could not accept token ``bad``."""
    at_end = bad.type == "$END"
    index = len(tokens) if at_end else next(
        (i for i, t in enumerate(tokens) if _start(t) == _start(bad)), len(tokens))
    prev = tokens[index - 1] if index > 0 else None
    column = len(text.rstrip()) + 1 if at_end else _start(bad) + 1

    def err(message: str, tok: Token | None = None) -> LTLSyntaxError:
        follow = tokens[index + 1] if index + 1 < len(tokens) else None
        if (not at_end and len(bad) == 1 and bad.isupper() and follow is not None
                and follow.type == "NAME" and _start(follow) == _end(bad)):
            # "Upload" reads as U pload: say how to name such a proposition.
            message += f' (for a proposition named "{bad}{follow}", write it in double quotes)'
        return LTLSyntaxError(message, text, _start(tok) + 1 if tok is not None else column)

    if prev is not None and prev.type in _BINARY:
        return err(f"missing right operand for '{prev}'", prev)
    if prev is not None and prev.type in _UNARY:
        return err(f"missing operand for '{prev}'", prev)
    if not at_end and bad.type in _BINARY:
        return err(f"missing left operand for '{bad}'")
    if not at_end and bad.type == "_RPAR" and prev is not None and prev.type == "_LPAR":
        return err("empty parentheses '()'", prev)
    if not at_end and (bad.type in _OPERAND or bad.type in _UNARY or bad.type == "_LPAR"):
        return err(f"missing operator before '{bad}'")
    return err(f"unexpected {'end of formula' if at_end else repr(str(bad))}")


def as_formulas(formula: Formula | str | None, pi: Formula | str | None) -> tuple[Formula | None, Formula]:
    """Return ``(formula, pi)`` as formula values, parsing whichever is text (``pi`` must be propositional)."""
    from ..arguments import text_or_formula

    text_or_formula(formula, "plan", "formula", optional=True)
    text_or_formula(pi, "plan", "pi")
    if isinstance(formula, str):
        formula = parse(formula)
    if isinstance(pi, str):
        pi = parse_propositional(pi, what="pi")
    assert pi is not None  # text_or_formula refused it
    return formula, pi


if __name__ == "__main__":  # python -m symplan.ltl.parse: rewrite parse_tables.py
    Path(__file__).with_name("parse_tables.py").write_text(tables_source(), encoding="utf-8")
