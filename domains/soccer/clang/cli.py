"""``mpades clang``: check CLang messages and evaluate conditions from the shell.

* ``mpades clang check`` reads one message per line from standard input and
  writes one line per message: ``OK <canonical CLang>`` or
  ``ERR <line>:<column> <reason>``, where ``<line>`` is the input line.
  Blank lines are skipped.  Exit code 0 if every message is CLang, 1 if not.
  Input is read as bytes: a line that is not UTF-8 is an ``ERR`` like any
  other, and the output is plain ASCII whatever the terminal's encoding.
* ``mpades clang eval CONDITION --state SNAPSHOT.json`` evaluates a condition
  against a game snapshot (see :class:`~domains.soccer.clang.state.Snapshot`)
  and prints ``true`` followed by each satisfying binding of its variables,
  or ``false``.  ``--define FILE`` first reads CLang messages (one per line)
  for the named conditions and regions it uses.  Exit code 0 if true, 1 if
  false, 2 on an error in the input.

This module is the ``clang`` entry of the ``mpades.commands`` entry points;
it imports the parser only when a command runs.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import Any, TextIO

from mpades.cli import UserError


def register(subparsers: Any) -> None:
    """Add the ``clang`` command (with ``check`` and ``eval``) to ``mpades``."""
    clang = subparsers.add_parser(
        "clang", help="check CLang messages, evaluate CLang conditions",
        description="CLang, the standard coach language of the RoboCup soccer server.",
    )
    sub = clang.add_subparsers(dest="clang_command", metavar="SUBCOMMAND")
    sub.required = True

    check = sub.add_parser(
        "check", help="parse messages from stdin, one per line",
        description="Read one CLang message per line from standard input; write "
        "'OK <canonical CLang>' or 'ERR <line>:<column> <reason>' for each.",
    )
    check.set_defaults(func=_check)

    ev = sub.add_parser(
        "eval", help="evaluate a condition against a JSON game snapshot",
        description="Evaluate a CLang condition against a game snapshot given as JSON; "
        "print true (and each binding of its variables) or false.",
    )
    ev.add_argument("condition", help='the condition, e.g. "(bowner our {X})"')
    ev.add_argument("--state", "-s", default="-", metavar="FILE",
                    help="snapshot JSON file, '-' for standard input (default)")
    ev.add_argument("--define", "-d", action="append", default=[], metavar="FILE",
                    help="CLang messages (one per line) defining the names used; repeatable")
    ev.add_argument("--var", action="append", default=[], metavar="NAME=UNUM",
                    help="bind a variable before evaluating; repeatable")
    ev.set_defaults(func=_eval)


def _ascii(text: str) -> str:
    return text.encode("ascii", "backslashreplace").decode("ascii")


def check_lines(lines: Iterable[str | bytes], out: TextIO) -> int:
    """The body of ``mpades clang check``: returns the exit code.

    ``lines`` may be text or bytes (standard input is read as bytes, so no
    input can stop the command).
    """
    from domains.soccer.clang.parser import ClangSyntaxError, parse
    from domains.soccer.clang.printer import to_clang

    status = 0
    for number, raw in enumerate(lines, start=1):
        if isinstance(raw, bytes):
            try:
                raw = raw.decode("utf-8")
            except UnicodeDecodeError as exc:
                out.write(f"ERR {number}:{exc.start + 1} not UTF-8 text "
                          f"(byte 0x{raw[exc.start]:02x})\n")
                status = 1
                continue
        line = raw.rstrip("\n")
        if line.endswith("\r"):
            line = line[:-1]
        if not line.strip():
            continue
        try:
            out.write(f"OK {to_clang(parse(line))}\n")
        except ClangSyntaxError as exc:
            out.write(f"ERR {number}:{exc.column} {_ascii(exc.reason)}\n")
            status = 1
    return status


def _check(args: argparse.Namespace) -> int:
    return check_lines(getattr(sys.stdin, "buffer", sys.stdin), sys.stdout)


def _read(path: str) -> str:
    name = "standard input" if path == "-" else path
    try:
        if path == "-":
            data = getattr(sys.stdin, "buffer", sys.stdin).read()
        else:
            data = Path(path).read_bytes()
    except OSError as exc:
        raise UserError(f"cannot read {name}: {exc.strerror}") from None
    if isinstance(data, str):
        return data
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise UserError(f"{name}: not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                        f"{exc.start})") from None


def _eval(args: argparse.Namespace) -> int:
    from pydantic import ValidationError

    from domains.soccer.clang.eval import ClangEvalError, solutions
    from domains.soccer.clang.parser import ClangSyntaxError, parse, parse_condition
    from domains.soccer.clang.rules import RuleBase
    from domains.soccer.clang.state import Snapshot

    try:
        condition = parse_condition(args.condition)
    except ClangSyntaxError as exc:
        raise UserError(f"condition {exc}") from None
    base = RuleBase()
    for path in args.define:
        for number, line in enumerate(_read(path).splitlines(), start=1):
            if line.strip():
                try:
                    base.apply(parse(line))
                except ClangSyntaxError as exc:
                    raise UserError(f"{path}:{number}:{exc.column} {exc.reason}") from None
    bindings: dict[str, int] = {}
    for item in args.var:
        name, sep, value = item.partition("=")
        if not sep or not value.strip().isdigit():
            raise UserError(f"--var takes NAME=UNUM, not {item!r}")
        bindings[name.strip()] = int(value)
    try:
        state = Snapshot.model_validate(json.loads(_read(args.state)))
    except json.JSONDecodeError as exc:
        raise UserError(f"snapshot is not JSON: {exc}") from None
    except RecursionError:
        raise UserError("snapshot is not a game snapshot: JSON nested too deeply") from None
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"]) or "snapshot"
        raise UserError(f"bad snapshot: {where}: {first['msg']}") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise UserError(f"snapshot is not JSON: {exc}") from None
    try:
        found = list(solutions(condition, state, bindings, base.definitions))
    except ClangEvalError as exc:
        raise UserError(str(exc)) from None
    if not found:
        print("false")
        return 1
    print("true")
    for b in found:
        extra = {k: v for k, v in b.items() if k not in bindings}
        if extra:
            print(" ".join(f"{k}={v}" for k, v in sorted(extra.items())))
    return 0
