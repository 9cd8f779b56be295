"""Fuzzing: whatever the text, the parser answers with a tree or ClangSyntaxError.

The long run (10^5 inputs) is ``python -m domains.soccer.clang.fuzz -n 100000``.
"""

from __future__ import annotations

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domains.soccer.clang import fuzz
from domains.soccer.clang.grammar import KEYWORDS
from domains.soccer.clang.parser import ClangSyntaxError, parse


@pytest.mark.parametrize("seed", [1, 2])
def test_random_and_mutated_text_only_ever_raises_syntax_errors(seed):
    report = fuzz.run(4000, seed)
    assert report.failures == []
    assert report.total == 4000
    assert report.parsed > 50 and report.rejected > 2000  # both paths are exercised


def test_inputs_are_reproducible_and_include_both_kinds():
    first = list(fuzz.inputs(200, seed=7))
    assert first == list(fuzz.inputs(200, seed=7))
    assert first != list(fuzz.inputs(200, seed=8))
    assert any(text.startswith("(") for text in first)


def test_mutations_change_the_text():
    rng = random.Random(3)
    text = "(rule (on guard))"
    assert any(fuzz.mutate(rng, text) != text for _ in range(20))


def test_the_checker_catches_an_escaping_exception(monkeypatch):
    def broken(text, start="command"):
        raise KeyError("boom")

    monkeypatch.setattr(fuzz, "parse", broken)
    parsed, problem = fuzz.check("(rule (on x))")
    assert not parsed and "KeyError escaped" in problem


def test_the_command_line_reports_failures(capsys, monkeypatch):
    assert fuzz.main(["--count", "300", "--seed", "5"]) == 0
    clean = capsys.readouterr().out
    assert "300 inputs" in clean and clean.rstrip().endswith(", 0 failures")
    real_parse = fuzz.parse

    def leaky(text, start="command"):  # a parser bug: a KeyError on some inputs
        if "rule" in text:
            raise KeyError("boom")
        return real_parse(text, start)

    monkeypatch.setattr(fuzz, "parse", leaky)
    assert fuzz.main(["--count", "300", "--seed", "5"]) == 1
    first, *fails = capsys.readouterr().out.splitlines()
    assert first.startswith("300 inputs") and not first.endswith(", 0 failures")
    assert fails and all(f.startswith("FAIL ") and "KeyError escaped the parser" in f
                         for f in fails)


def _only_syntax_errors(text: str) -> None:
    try:
        parse(text)
    except ClangSyntaxError as exc:
        assert not exc.internal
        assert exc.line >= 1 and exc.column >= 1
        assert exc.reason


@settings(max_examples=500, deadline=None)
@given(st.text(max_size=200))
def test_arbitrary_unicode_text(text):
    _only_syntax_errors(text)


_PIECES = sorted(KEYWORDS) + ["(", ")", "{", "}", '"N"', "X", "1", "-2.5", "+", "*", "<", "=="]


@settings(max_examples=500, deadline=None)
@given(st.lists(st.sampled_from(_PIECES), max_size=40))
def test_arbitrary_token_sequences(pieces):
    _only_syntax_errors(" ".join(pieces))
    _only_syntax_errors("".join(pieces))


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=100), st.sampled_from(["condition", "region", "point", "rule", "action"]))
def test_every_start_symbol_only_raises_syntax_errors(text, start):
    try:
        parse("(" + text, start)
    except ClangSyntaxError as exc:
        assert not exc.internal


def test_check_answers_every_line_of_random_bytes_in_ascii():
    import io

    from domains.soccer.clang.cli import check_lines

    rng = random.Random(18)
    texts = list(fuzz.inputs(300, seed=18))
    lines = []
    for text in texts:
        data = bytearray(text.encode())
        for _ in range(rng.randint(0, 2)):  # a few bytes anywhere, UTF-8 or not
            data.insert(rng.randint(0, len(data)), rng.randrange(1, 256))
        lines.append(bytes(data).replace(b"\n", b" ") + b"\n")
    chain = "(" + " + ".join(["(pt 1 1)"] * 400) + ")"
    lines.append(f'(define (definer "R" (rec (pt 0 0) {chain})))\n'.encode())
    out = io.StringIO()
    check_lines(lines, out)
    answers = out.getvalue().splitlines()
    assert len(answers) == sum(1 for line in lines if line.strip())
    assert all(a.startswith(("OK ", "ERR ")) and a.isascii() for a in answers)
    assert "nested deeper" in answers[-1]
