"""``mpades clang check`` and ``mpades clang eval``."""

from __future__ import annotations

import argparse
import io
import json

import pytest

from domains.soccer.clang.cli import check_lines, register
from mpades.cli import UserError


def clang(argv: list[str], stdin: str = "", monkeypatch=None) -> tuple[int, str]:
    parser = argparse.ArgumentParser(prog="mpades")
    register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["clang", *argv])
    out = io.StringIO()
    monkeypatch.setattr("sys.stdin", io.StringIO(stdin))
    monkeypatch.setattr("sys.stdout", out)
    return args.func(args), out.getvalue()


def test_check_writes_one_line_per_message():
    lines = io.StringIO(
        "(rule (on x))\n"
        "(rule (on our))\n"
        "\n"
        "(say (define (definerule r1 direc (( 100 < time) (do our {1} (shoot))))))\r\n"
        '(freeform "a,b")'
    )
    out = io.StringIO()
    assert check_lines(lines, out) == 1
    assert out.getvalue().splitlines() == [
        "OK (rule (on x))",
        "ERR 2:11 unexpected 'our', expected one of \"(\", \"all\", variable",
        "OK (say (define (definerule r1 direc ((time > 100) (do our {1} (shoot))))))",
        "ERR 5:11 unexpected character '\"' (a quoted name is 1 or more of 0-9 A-Z a-z ( ) . + - * / "
        "? < > _ and space, then '\"'), expected quoted name",
    ]


def test_check_exit_code_is_zero_when_everything_parses(monkeypatch):
    code, out = clang(["check"], "(delete all)\n(meta (ver 8))\n", monkeypatch)
    assert code == 0
    assert out == "OK (delete all)\nOK (meta (ver 8))\n"


SNAPSHOT = {
    "time": 1200, "play_mode": "play_on", "ball": [40, 0], "ball_owner": ["our", 9],
    "our": {"9": [40, 0.5], "10": [45, 3]}, "opp": {"2": [41, 0]},
}


@pytest.fixture
def snapshot(tmp_path):
    path = tmp_path / "state.json"
    path.write_text(json.dumps(SNAPSHOT))
    return str(path)


def test_eval_prints_true_and_the_bindings(monkeypatch, snapshot):
    code, out = clang(["eval", "(ppos our {X} 1 1 (rec (pt 38 -5) (pt 52 5)))", "--state", snapshot],
                      monkeypatch=monkeypatch)
    assert code == 0
    assert out.splitlines() == ["true", "X=9", "X=10"]


def test_eval_false_exits_one(monkeypatch, snapshot):
    code, out = clang(["eval", "(playm ko_our)", "-s", snapshot], monkeypatch=monkeypatch)
    assert (code, out) == (1, "false\n")


def test_eval_reads_the_snapshot_from_stdin_and_binds_variables(monkeypatch):
    code, out = clang(["eval", "(bowner our {X})", "--var", "X=9"], json.dumps(SNAPSHOT), monkeypatch)
    assert (code, out) == (0, "true\n")
    code, out = clang(["eval", "(bowner our {X})", "--var", "X=10"], json.dumps(SNAPSHOT), monkeypatch)
    assert (code, out) == (1, "false\n")


def test_eval_uses_definitions(monkeypatch, snapshot, tmp_path):
    defs = tmp_path / "defs.clang"
    defs.write_text('(define (definer "Box" (rec (pt 36 -20) (pt 52.5 20))))\n\n'
                    '(define (definec "Ours" (bowner our {0})))\n')
    code, out = clang(["eval", '(and "Ours" (bpos "Box"))', "-s", snapshot, "--define", str(defs)],
                      monkeypatch=monkeypatch)
    assert (code, out) == (0, "true\n")


@pytest.mark.parametrize(("argv", "stdin", "message"), [
    (["eval", "(true"], "{}", "condition 1:6 unexpected end of input"),
    (["eval", "(true)"], "not json", "snapshot is not JSON"),
    (["eval", "(true)"], '{"play_mode": "foo"}', "bad snapshot: play_mode"),
    (["eval", "(true)"], '{"our": {"12": [0, 0]}}', "bad snapshot: our.12"),
    (["eval", '"C"'], "{}", "no condition named 'C'"),
    (["eval", "(true)", "--var", "X"], "{}", "--var takes NAME=UNUM"),
    (["eval", "(true)", "--state", "/nonexistent/x.json"], "", "cannot read /nonexistent/x.json"),
])
def test_eval_user_errors(monkeypatch, argv, stdin, message):
    with pytest.raises(UserError, match=message.replace("(", r"\(")):
        clang(argv, stdin, monkeypatch)


def test_bad_definitions_file_names_the_line(monkeypatch, snapshot, tmp_path):
    defs = tmp_path / "defs.clang"
    defs.write_text("(delete all)\n(rule (on our))\n")
    with pytest.raises(UserError, match=r"defs.clang:2:11 unexpected 'our'"):
        clang(["eval", "(true)", "-s", snapshot, "--define", str(defs)], monkeypatch=monkeypatch)


def test_through_the_mpades_command_line(monkeypatch, capsys):
    from mpades.cli import main

    monkeypatch.setattr("sys.stdin", io.StringIO("(rule (on x))\n"))
    assert main(["clang", "check"]) == 0
    assert capsys.readouterr().out == "OK (rule (on x))\n"
    monkeypatch.setattr("sys.stdin", io.StringIO("{}"))
    assert main(["clang", "eval", "(true"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("mpades clang: error: condition 1:6 ")


# ---- issue 18: input that is not UTF-8, deep JSON, arithmetic chains -------------------

def _mpades(args, stdin: bytes, env_extra=None):
    import os
    import subprocess
    import sys

    env = {**os.environ, **(env_extra or {})}
    return subprocess.run([sys.executable, "-c", "import sys; from mpades.cli import main; "
                           "sys.exit(main())", "clang", *args],
                          input=stdin, capture_output=True, env=env, timeout=120)


@pytest.mark.parametrize("encoding", ["utf-8", "ascii", ""])
def test_check_reports_lines_that_are_not_utf8_whatever_the_locale(encoding):
    env = {"PYTHONIOENCODING": encoding} if encoding else {}
    proc = _mpades(["check"], b"(delete all)\n(rule (on \xff))\n(rule (on \xc3\xa9))\n", env)
    assert proc.returncode == 1, proc.stderr
    assert proc.stderr == b""
    lines = proc.stdout.decode("ascii").splitlines()
    assert lines[0] == "OK (delete all)"
    assert lines[1] == "ERR 2:11 not UTF-8 text (byte 0xff)"
    assert lines[2].startswith("ERR 3:11 unexpected character '\\xe9'")


def test_eval_refuses_a_snapshot_that_is_not_utf8_or_nested_too_deeply(tmp_path, monkeypatch):
    bad = tmp_path / "state.json"
    bad.write_bytes(b'{"time": 1, "play_mode": "pl\xffay_on"}')
    with pytest.raises(UserError, match="not UTF-8 text"):
        clang(["eval", "(true)", "--state", str(bad)], monkeypatch=monkeypatch)
    bad.write_text('{"time": ' + "[" * 100_000 + "]" * 100_000 + "}")
    with pytest.raises(UserError, match="nested too deeply"):
        clang(["eval", "(true)", "--state", str(bad)], monkeypatch=monkeypatch)
    proc = _mpades(["eval", "(true)"], b"\xff\xfe", {"PYTHONIOENCODING": "utf-8"})
    assert proc.returncode == 2
    assert proc.stderr.decode().count("\n") == 1 and b"not UTF-8 text" in proc.stderr


def test_a_long_point_arithmetic_chain_is_refused_not_a_recursion_error():
    from domains.soccer.clang.parser import MAX_DEPTH, ClangSyntaxError, parse
    from domains.soccer.clang.printer import to_clang

    def message(terms: int) -> str:
        chain = "(" + " + ".join(["(pt 1 -1)"] * terms) + ")"
        return f'(define (definer "R" (rec (pt 0 0) {chain})))'

    long = message(500)
    assert len(long) < 8154  # within what the server accepts
    with pytest.raises(ClangSyntaxError, match=f"nested deeper than {MAX_DEPTH} levels"):
        parse(long)
    ok = parse(message(MAX_DEPTH // 2))
    assert parse(to_clang(ok)) == ok and isinstance(hash(ok), int)
    out = io.StringIO()
    assert check_lines([long + "\n"], out) == 1 and "nested deeper" in out.getvalue()
