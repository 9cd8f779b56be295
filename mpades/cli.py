"""The ``mpades`` command line.

The kernel offers ``run``, ``bench``, ``profile``, ``domains``, ``trace`` and ``check``; further
sub-commands come from the ``mpades.commands`` entry-point group (see
:mod:`mpades.plugins`).  Every handler returns an exit code; user errors are
reported as one line on standard error with exit code 2.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
from collections.abc import Sequence

from mpades.plugins import command_entry_points

EXIT_USAGE = 2


class UserError(Exception):
    """A mistake in the user's input: printed as one line, exit code 2."""


class Terminated(KeyboardInterrupt):
    """SIGTERM (as from ``timeout`` or ``kill``): unwinds exactly like Ctrl-C, so a run
    writes its summary and trace footer and a sweep stops its workers."""


def _on_sigterm(signum: int, frame: object) -> None:
    signal.signal(signal.SIGTERM, signal.SIG_IGN)  # one is enough: let the clean-up finish
    raise Terminated(f"terminated by signal {signum}")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, like every other user error
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


KERNEL_COMMANDS = ("run", "domains", "bench", "profile", "trace", "check")


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser: kernel commands plus command plugins.

    With ``command`` given, only the plugin providing it is loaded (a kernel
    command loads none): each invocation imports just what it uses, and one
    broken plugin cannot disturb the others.
    """
    from mpades import commands

    parser = _Parser(prog="mpades", description="Software-in-the-loop discrete-event simulation.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    commands.register(sub)
    plugins = command_entry_points()
    if command in KERNEL_COMMANDS:
        plugins = {}
    elif command in plugins:
        plugins = {command: plugins[command]}
    for name, ep in plugins.items():
        try:
            ep.load()(sub)
        except Exception as exc:  # keep the kernel's own commands usable
            print(f"mpades: warning: command plugin {name!r} failed to load: {exc}", file=sys.stderr)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    # Resolve "module:Class" names in configs from the working directory too -- but
    # last, so a stray rich.py or json.py there never shadows a real module.
    if "" not in sys.path and "." not in sys.path:
        sys.path.append("")
    # Only the main thread may set handlers; only an unset handler is replaced.
    catch = (threading.current_thread() is threading.main_thread()
             and signal.getsignal(signal.SIGTERM) == signal.SIG_DFL)
    if catch:
        signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        return _dispatch(argv)
    finally:
        if catch:
            signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _dispatch(argv: list[str]) -> int:
    first = next((a for a in argv if not a.startswith("-")), None)
    parser = build_parser(first)
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except UserError as exc:
        print(f"mpades {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except Terminated:
        print("mpades: terminated", file=sys.stderr)
        return 128 + signal.SIGTERM
    except KeyboardInterrupt:
        print("mpades: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `mpades ... | head`: the reader left; leave quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    # `python -m mpades.cli`: run the imported module's main, so that the
    # commands' UserError is the class main() catches (not a __main__ copy).
    from mpades.cli import main as _main

    sys.exit(_main())
