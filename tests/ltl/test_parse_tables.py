"""The parser's tables (parse_tables.py): made from grammar.lark, and the parser the same without them."""

from __future__ import annotations

import hashlib
import random
from pathlib import Path

import lark
import pytest

from symplan.errors import LTLSyntaxError
from symplan.ltl import parse as P
from symplan.ltl import parse_tables
from symplan.ltl.syntax import to_spot

from ltl_random import random_formula

TEXTS = ["a U b & c", "GF (u1 | u2) -> X !a", "a xor b xor c <-> d W e M f", "\"Upload\" R []<> g",
         "a &", "(a", "a b", "U a", "()", "Upload", "a % b", "F (a | )"]


def outcome(text: str) -> object:
    try:
        return P.parse(text)
    except LTLSyntaxError as err:
        return ("error", str(err), err.column)


def test_the_tables_are_made_from_the_grammar():
    # lark numbers its LALR states differently from run to run, so the tables are checked by
    # what they were made from here, and by what they parse below.
    grammar = Path(P.__file__).with_name("grammar.lark").read_bytes()
    assert hashlib.sha256(grammar).hexdigest() == parse_tables.GRAMMAR_SHA256, (
        "grammar.lark changed: run python -m symplan.ltl.parse")
    if lark.__version__ != parse_tables.LARK_VERSION:
        pytest.skip(f"the tables are lark {parse_tables.LARK_VERSION}'s; lark {lark.__version__} builds the parser")
    assert P._parser().source_path == "<deserialized>"  # the tables are what parses


def test_the_parser_built_from_the_grammar_parses_the_same(monkeypatch):
    rng = random.Random(5)
    texts = TEXTS + [to_spot(random_formula(rng, ("a", "b", "c"), 4)) for _ in range(200)]
    texts += [t[: rng.randint(0, len(t))] for t in texts[-100:]]  # cut short: mostly errors
    P._parser.cache_clear()
    with_tables = [outcome(t) for t in texts]
    monkeypatch.setattr(parse_tables, "LARK_VERSION", "another")
    P._parser.cache_clear()
    try:
        built = [outcome(t) for t in texts]
        assert P._parser().source_path != "<deserialized>"
    finally:
        P._parser.cache_clear()
    assert built == with_tables
    assert any(isinstance(o, tuple) for o in built) and not all(isinstance(o, tuple) for o in built)
