"""CPU time (user + system) of external processes and their children, read cheaply and often.

An external team's player is a process the server did not write; to charge
it for its thinking the server reads that process's CPU time at the
sensation and at its ``(done)`` (:mod:`domains.soccer.net.launch` finds
which process a client is).  :class:`ProcessCpu` reads, in nanoseconds:

* the process's own CPU clock (``clock_gettime`` on the Linux process CPU
  clock of that pid: every thread, user + system, nanosecond resolution,
  about a microsecond per read; the clock the process itself reads as
  ``time.process_time``),
* the same clock of each live descendant (found in ``/proc/*/stat`` by parent
  pid; a shared :class:`ProcessTable` reads each process's stat line once and
  rescans the pid list at most every ``rescan_s``),
* and what reaped descendants used (``cutime + cstime`` of every process in
  the tree, in clock ticks: 10 ms on Linux).

Readings never decrease (a child that exits moves from its own clock to its
parent's tick-rounded ``cutime``: the reading holds its high mark).  Linux
only (``/proc``); elsewhere :class:`CpuUnavailable` says so in one line.
"""

from __future__ import annotations

import os
import time

CLOCK_TICK_NS = 1_000_000_000 // os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 10**7
PROC = "/proc"


class CpuUnavailable(RuntimeError):
    """CPU time of other processes cannot be read here (not Linux, or no such process)."""


def process_clock(pid: int) -> int:
    """The clock id of ``pid``'s CPU time (Linux ``MAKE_PROCESS_CPUCLOCK(pid,
    CPUCLOCK_SCHED)``, as ``clock_getcpuclockid`` returns it)."""
    return (~pid << 3) | 2


def own_cpu_ns(pid: int) -> int | None:
    """CPU nanoseconds ``pid`` has used (all its threads), or None if it is gone."""
    try:
        return time.clock_gettime_ns(process_clock(pid))
    except OSError:
        return None


def proc_stat(pid: int) -> tuple[int, int, int] | None:
    """``(ppid, start time, reaped children's CPU ns)`` from ``/proc/PID/stat``, or None."""
    try:
        with open(f"{PROC}/{pid}/stat", "rb") as f:
            line = f.read()
    except OSError:
        return None
    # the command name (field 2) may hold spaces and parentheses: split after the last ')'
    fields = line[line.rfind(b")") + 2:].split()
    try:
        ppid, cutime, cstime, start = int(fields[1]), int(fields[13]), int(fields[14]), int(fields[19])
    except (IndexError, ValueError):
        return None
    return ppid, start, (cutime + cstime) * CLOCK_TICK_NS


class ProcessTable:
    """Parent links of the machine's processes, rescanned at most every ``rescan_s``; one
    table serves any number of :class:`ProcessCpu` meters."""

    def __init__(self, rescan_s: float = 0.002) -> None:
        if not os.path.isdir(f"{PROC}/self"):
            raise CpuUnavailable("CPU time of other processes needs Linux's /proc")
        self.rescan_s = rescan_s
        self._parent: dict[int, int] = {}
        self._scanned = -1.0

    def refresh(self, force: bool = False) -> None:
        """Reread the pid list (new pids' parents are read once; a reused pid has a new
        start time and is read again)."""
        now = time.monotonic()
        if not force and now - self._scanned < self.rescan_s:
            return
        self._scanned = now
        live = {int(name) for name in os.listdir(PROC) if name.isdigit()}
        parent = {p: q for p, q in self._parent.items() if p in live}
        for pid in live - parent.keys():
            st = proc_stat(pid)
            if st is not None:
                parent[pid] = st[0]
        self._parent = parent

    def descendants(self, pid: int) -> list[int]:
        """Live processes below ``pid`` (children, their children, ...), as last scanned."""
        children: dict[int, list[int]] = {}
        for p, q in self._parent.items():
            children.setdefault(q, []).append(p)
        out, todo = [], [pid]
        while todo:
            for child in children.get(todo.pop(), ()):
                out.append(child)
                todo.append(child)
        return out


_shared: ProcessTable | None = None


def shared_table() -> ProcessTable:
    """The process table of this process (created on first use)."""
    global _shared
    if _shared is None:
        _shared = ProcessTable()
    return _shared


class ProcessCpu:
    """CPU nanoseconds used by process ``pid`` since it started, and with ``children`` (the
    default) by its descendants, live and reaped; see the module docstring."""

    def __init__(self, pid: int, *, children: bool = True,
                 table: ProcessTable | None = None) -> None:
        self.table = table or shared_table()
        st = proc_stat(pid)
        if st is None or own_cpu_ns(pid) is None:
            raise CpuUnavailable(f"no process {pid}")
        self.pid = pid
        self.children = children
        self._start = st[1]
        self._high = 0

    def alive(self) -> bool:
        """Whether the process is still there (the same process, not a reused pid)."""
        st = proc_stat(self.pid)
        return st is not None and st[1] == self._start

    def read_ns(self) -> int:
        """CPU ns so far (never less than an earlier reading; the last one once it is gone)."""
        if not self.children:
            own = own_cpu_ns(self.pid) if self.alive() else None
            self._high = max(self._high, own or 0)
            return self._high
        self.table.refresh()
        total = 0
        for pid in [self.pid, *self.table.descendants(self.pid)]:
            st = proc_stat(pid)
            if st is None or (pid == self.pid and st[1] != self._start):
                continue
            total += st[2] + (own_cpu_ns(pid) or 0)
        self._high = max(self._high, total)
        return self._high
