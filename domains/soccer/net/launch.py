"""Launching external teams: ``--left "cmd:./start.sh -h {host} -p {port} -t {team}"``.

A team given as ``cmd:COMMAND`` is started by the server itself, once the
server listens: ``cmd:`` runs COMMAND once (a team's start script, which
starts its players), ``cmd*N:`` runs it N times, one process per player,
unum 1..N in order (each started once the previous one has opened its UDP
socket, so they connect in unum order).  COMMAND is split like a shell line
(:func:`shlex.split`) and run without a shell, from the current folder, each
process in a session of its own; its output goes to
``OUT/launch-SIDE[-UNUM].log``.  Placeholders, filled in per argument:

=================  ======================================================
``{host}``         the address the server listens on
``{port}``         the player port (6000)
``{olcoach_port}`` the online coach's port (6002)
``{coach_port}``   the trainer's (offline coach's) port (6001)
``{team}``         the team's name
``{side}``         ``l`` or ``r``
``{unum}``         the player's uniform number (``cmd*N:`` only)
``{out}``          the run's output folder (for the team's own logs)
=================  ======================================================

``{{`` and ``}}`` are literal braces.

**Which process is a client?**  When a client's ``(init ...)`` arrives, the
server asks :meth:`Launcher.owner` for the process that owns the socket it
came from: the source port is looked up in ``/proc/net/udp`` (and ``udp6``)
to get the socket's inode, and the launched processes and their
descendants are searched for the file descriptor ``socket:[INODE]``.  This
holds however a team's script starts its players (in any order, through
shells or ``exec``), unlike the order of launches or of connections; a
client that is not one of ours (another machine, another user) has no owner
and is charged no CPU time.  Several clients in one process (a team that
runs its players as threads) share that process's CPU time: each is charged
what the whole process used between its sensation and its ``(done)``.

**Ending.**  After a game that ended, the team's processes get
:data:`TEAM_EXIT_WAIT_S` to quit by themselves (teams quit on ``time_over``,
writing their own logs); then :meth:`Launcher.close` (at once on error and
Ctrl-C, as a context manager) sends SIGTERM to every launched process group
and to every descendant that left its group, waits ``grace_s``, then
SIGKILLs what is left: no process outlives the run.
"""

from __future__ import annotations

import os
import re
import shlex
import signal
import string
import subprocess
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from domains.soccer.net.cpu import ProcessCpu, ProcessTable, proc_stat

PREFIX = re.compile(r"^cmd(?:\*(\d+))?:")
PLACEHOLDERS = ("host", "port", "olcoach_port", "coach_port", "team", "side", "unum", "out")
MAX_PLAYERS = 12  # 11 players and a coach, as one team may have


class LaunchError(RuntimeError):
    """A team command that cannot be used or started; the message is one line."""


def is_command(spec: str) -> bool:
    """Whether a ``--left``/``--right`` value is an external team's command (``cmd:...``)."""
    return PREFIX.match(spec) is not None


@dataclass(frozen=True)
class TeamCommand:
    """A parsed ``cmd[*N]:COMMAND``: ``count`` processes (None: one for the whole team)."""

    argv: tuple[str, ...]
    count: int | None = None

    @classmethod
    def parse(cls, spec: str, where: str = "team") -> TeamCommand:
        """Parse and check a team command; raises :class:`LaunchError` naming ``where``."""
        m = PREFIX.match(spec)
        if m is None:
            raise LaunchError(f"{where}: {spec!r} is not a team command (cmd:COMMAND)")
        count = int(m.group(1)) if m.group(1) is not None else None
        if count is not None and not 1 <= count <= MAX_PLAYERS:
            raise LaunchError(f"{where}: cmd*N needs 1 <= N <= {MAX_PLAYERS}, got {count}")
        try:
            argv = tuple(shlex.split(spec[m.end():]))
        except ValueError as exc:
            raise LaunchError(f"{where}: cannot split the command: {exc}") from None
        if not argv:
            raise LaunchError(f"{where}: empty command after {m.group(0)!r}")
        for arg in argv:
            try:
                names = [f[1] for f in string.Formatter().parse(arg) if f[1] is not None]
            except ValueError as exc:
                raise LaunchError(f"{where}: bad placeholder in {arg!r}: {exc}") from None
            for name in names:
                if name not in PLACEHOLDERS:
                    known = ", ".join("{" + p + "}" for p in PLACEHOLDERS)
                    raise LaunchError(f"{where}: unknown placeholder {{{name}}} in {arg!r} "
                                      f"(known: {known})")
                if name == "unum" and count is None:
                    raise LaunchError(f"{where}: {{unum}} needs one process per player: "
                                      "write cmd*N:COMMAND")
        return cls(argv, count)

    def argvs(self, **values: object) -> list[list[str]]:
        """The command lines to run, placeholders filled in (one per process)."""
        unums = [None] if self.count is None else list(range(1, self.count + 1))
        return [[arg.format(**values, unum=unum) for arg in self.argv] for unum in unums]


@dataclass
class Launched:
    """One launched process."""

    side: str
    unum: int | None
    argv: list[str]
    proc: subprocess.Popen
    log: Path
    start_time: int = 0
    _out: IO[bytes] | None = field(default=None, repr=False)

    def describe(self) -> str:
        who = f"{self.side} team" + (f" player {self.unum}" if self.unum else "")
        line = shlex.join(self.argv)
        return f"{who} command `{line if len(line) <= 80 else line[:77] + '...'}` (pid {self.proc.pid})"


def _udp_inodes(port: int) -> set[int]:
    """Inodes of the UDP sockets bound to local ``port`` (IPv4 and IPv6)."""
    out = set()
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            with open(table) as f:
                next(f)
                for line in f:
                    cols = line.split()
                    if len(cols) > 9 and int(cols[1].rpartition(":")[2], 16) == port:
                        out.add(int(cols[9]))
        except (OSError, StopIteration):
            continue
    return out


def _sockets_of(pid: int) -> set[int]:
    """Inodes of the sockets ``pid`` holds open."""
    out = set()
    try:
        fds = os.listdir(f"/proc/{pid}/fd")
    except OSError:
        return out
    for fd in fds:
        try:
            link = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if link.startswith("socket:["):
            out.add(int(link[8:-1]))
    return out


class Launcher:
    """Starts the external teams of one run, maps clients to processes and ends them all."""

    def __init__(self, host: str, port: int, out: str | os.PathLike, *,
                 olcoach_port: int = 6002, coach_port: int = 6001, grace_s: float = 1.0,
                 start_timeout_s: float = 5.0) -> None:
        self.host, self.port = host, port
        self.olcoach_port, self.coach_port = olcoach_port, coach_port
        self.out = Path(out)
        self.grace_s = grace_s
        self.start_timeout_s = start_timeout_s
        self.launched: list[Launched] = []
        # meters rescan the pid list at most every 20 ms; lookups and ending force a rescan
        self.table = ProcessTable(rescan_s=0.02)

    def __enter__(self) -> Launcher:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ---- starting --------------------------------------------------------------------------

    def start(self, command: TeamCommand, side: str, team: str) -> list[Launched]:
        """Start a team's processes; raises :class:`LaunchError` (one line) if one cannot be
        started (the ones already started keep running until :meth:`close`)."""
        self.out.mkdir(parents=True, exist_ok=True)
        values = dict(host=self.host, port=self.port, olcoach_port=self.olcoach_port,
                      coach_port=self.coach_port, team=team, side=side, out=str(self.out))
        started = []
        for i, argv in enumerate(command.argvs(**values)):
            unum = None if command.count is None else i + 1
            log = self.out / (f"launch-{side}" + (f"-{unum}" if unum else "") + ".log")
            logf = open(log, "wb")  # kept open for the process's life
            try:
                proc = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=logf,
                                        stderr=subprocess.STDOUT, start_new_session=True,
                                        close_fds=True)
            except OSError as exc:
                logf.close()
                raise LaunchError(f"{side} team: cannot start {argv[0]!r}: "
                                  f"{exc.strerror or exc}") from None
            launched = Launched(side, unum, argv, proc, log, _out=logf)
            self.launched.append(launched)
            started.append(launched)
            if command.count is not None and i + 1 < command.count:
                self.wait_for_sockets([launched], settle_s=0.0)
        return started

    def wait_for_sockets(self, started: list[Launched], settle_s: float = 0.5) -> None:
        """Wait until each of ``started`` (or a descendant) holds a socket and no further
        process of theirs has opened one for ``settle_s`` (a team script starting its
        players); gives up after ``start_timeout_s`` or once they have all exited."""
        deadline = time.monotonic() + self.start_timeout_s
        seen, quiet_since = 0, time.monotonic()
        while time.monotonic() < deadline and any(s.proc.poll() is None for s in started):
            trees = [self._tree(s.proc.pid) for s in started]
            holders = [[pid for pid in tree if _sockets_of(pid)] for tree in trees]
            count = sum(len(h) for h in holders)
            if count > seen:
                seen, quiet_since = count, time.monotonic()
            if all(holders) and time.monotonic() - quiet_since >= settle_s:
                return
            time.sleep(0.005 if settle_s == 0 else 0.02)

    def _tree(self, pid: int) -> list[int]:
        self.table.refresh(force=True)
        return [pid, *self.table.descendants(pid)]

    def failed(self) -> str | None:
        """A one-line account of the first launched process that has exited with an error
        (None while none has), e.g. to stop waiting for a team that will never connect."""
        for launched in self.launched:
            code = launched.proc.poll()
            if code:
                tail = _last_line(launched.log)
                return (f"{launched.describe()} exited with code {code}"
                        + (f": {tail}" if tail else ""))
        return None

    # ---- mapping clients ---------------------------------------------------------------------

    def owner(self, source_port: int) -> int | None:
        """The pid of the launched process (or descendant) that owns the UDP socket bound to
        ``source_port`` -- the topmost one if several hold it -- or None."""
        inodes = _udp_inodes(source_port)
        if not inodes:
            return None
        for launched in self.launched:
            for pid in self._tree(launched.proc.pid):  # parents before their children
                if _sockets_of(pid) & inodes:
                    return pid
        return None

    def meter(self, source_port: int) -> ProcessCpu | None:
        """A CPU meter of the process (and its children) behind a client, or None."""
        pid = self.owner(source_port)
        if pid is None:
            return None
        try:
            return ProcessCpu(pid, table=self.table)
        except RuntimeError:
            return None  # it has just exited

    def cpu_meter(self, addr_of: Callable[[str], tuple[str, int] | None]
                  ) -> Callable[[str], int | None]:
        """The gateway's ``cpu_meter``: slot -> CPU ns of the process behind the slot's client
        (``addr_of(slot)`` is the client's address), or None for a client not launched here.
        The process is looked up once per client address."""
        meters: dict[tuple[str, tuple[str, int]], ProcessCpu | None] = {}

        def read(slot: str) -> int | None:
            addr = addr_of(slot)
            if addr is None:
                return None
            key = (slot, addr)
            if key not in meters:
                meters[key] = self.meter(addr[1])
            meter = meters[key]
            return meter.read_ns() if meter is not None else None

        return read

    # ---- ending --------------------------------------------------------------------------------

    def close(self, exit_wait_s: float = 0.0) -> None:
        """End every launched process and its descendants and reap them: wait up to
        ``exit_wait_s`` for them to end by themselves (a team quits when it hears
        ``time_over``), then SIGTERM, then SIGKILL after ``grace_s``."""
        if not self.launched:
            return
        deadline = time.monotonic() + exit_wait_s
        while time.monotonic() < deadline and any(
                launched.proc.poll() is None for launched in self.launched):
            time.sleep(0.01)
        tree = self._live_tree()
        self._signal(tree, signal.SIGTERM)
        deadline = time.monotonic() + self.grace_s
        while time.monotonic() < deadline and any(
                launched.proc.poll() is None for launched in self.launched):
            time.sleep(0.01)
        tree.update(self._live_tree())
        self._signal(tree, signal.SIGKILL)
        for launched in self.launched:
            launched.proc.wait()
            if launched._out is not None:
                launched._out.close()
        self.launched.clear()

    def _live_tree(self) -> dict[int, int]:
        """Every launched process and descendant, with its start time (against pid reuse)."""
        self.table.refresh(force=True)
        out = {}
        for launched in self.launched:
            for pid in [launched.proc.pid, *self.table.descendants(launched.proc.pid)]:
                st = proc_stat(pid)
                if st is not None:
                    out[pid] = st[1]
        return out

    def _signal(self, tree: dict[int, int], sig: int) -> None:
        for launched in self.launched:
            try:
                os.killpg(launched.proc.pid, sig)
            except (ProcessLookupError, PermissionError):
                pass
        for pid, started in tree.items():  # descendants that left the group (setsid)
            st = proc_stat(pid)
            if st is None or st[1] != started:
                continue  # gone, or the pid is another process's now
            try:
                os.kill(pid, sig)
            except (ProcessLookupError, PermissionError):
                pass


def _last_line(path: Path, limit: int = 200) -> str:
    try:
        lines = path.read_bytes()[-4096:].decode("utf-8", "replace").strip().splitlines()
    except OSError:
        return ""
    return lines[-1][:limit] if lines else ""


# ---- served games with launched teams ------------------------------------------------------


def launched_commands(left: str | None, right: str | None) -> dict[str, TeamCommand]:
    """The sides given as team commands, parsed (``"l"``/``"r"`` -> command)."""
    out = {}
    for side, flag, spec in (("l", "--left", left), ("r", "--right", right)):
        if spec is not None and is_command(spec):
            out[side] = TeamCommand.parse(spec, flag)
    return out

#: the ``{team}`` of a launched side
TEAM_NAMES = {"l": "left", "r": "right"}


#: how long a launched team may take to quit by itself once its game is over, s
TEAM_EXIT_WAIT_S = 5.0


def serve_launched(config: dict, out: Path, gateway: Any,
                   commands: dict[str, TeamCommand]) -> dict[str, Any]:
    """Play the served game of ``config`` through ``gateway`` with the sides in ``commands``
    (``"l"``/``"r"`` -> command) launched here, once the gateway listens: the left first,
    the right once the left's processes have opened their sockets (so the left team
    connects first and gets the left side).  Their clients' CPU time is the gateway's
    ``cpu_meter``; a command that fails before its players connect ends the wait with its
    one-line error.  Every launched process is ended when the game is (or on any error).
    """
    from domains.soccer.net.serve import serve

    host = "127.0.0.1" if gateway.host in ("", "0.0.0.0") else gateway.host
    launcher = Launcher(host, gateway.ports[0], out, coach_port=gateway.ports[1],
                        olcoach_port=gateway.ports[2])
    over = False
    try:
        sides = [side for side in ("l", "r") if side in commands]
        for i, side in enumerate(sides):
            started = launcher.start(commands[side], side, TEAM_NAMES[side])
            if i + 1 < len(sides):
                launcher.wait_for_sockets(started)
        gateway.cpu_meter = launcher.cpu_meter(
            lambda slot: gateway.remotes[slot].addr if slot in gateway.remotes else None)
        gateway.abort_wait = launcher.failed
        summary = serve(config, out, gateway)
        over = True
    finally:  # a game that is over lets the team quit first; an error ends it at once
        launcher.close(exit_wait_s=TEAM_EXIT_WAIT_S if over else 0.0)
    return summary


def cmd_match_launched(args: Any) -> int:
    """``mpades soccer match`` with a side given as ``cmd:COMMAND``: ``mpades soccer serve``
    in synch mode on free loopback ports, the commands launched with those ports."""
    import argparse

    from domains.soccer.net.serve import cmd_serve
    from mpades.cli import UserError

    if args.advice:
        raise UserError("--advice is for our in-process coaches; with a cmd: team use --coach "
                        "or mpades soccer serve")
    served = argparse.Namespace(**vars(args), host="127.0.0.1", port=0, mode="synch",
                                connect_timeout=30.0, quiet=False)
    return cmd_serve(served)
