"""CPU accounting of external processes: real child processes that burn known amounts of CPU."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest

from domains.soccer.net.cpu import CpuUnavailable, ProcessCpu, ProcessTable, own_cpu_ns

# Burns the CPU milliseconds it reads on stdin, then prints its own CPU time
# (time.process_time_ns, the clock ProcessCpu reads for it); "spawn MS" starts a
# child that burns MS and exits; "wait" waits for that child.
BURNER = r"""
import subprocess, sys, time
def burn(ms):
    end = time.process_time() + ms / 1000
    while time.process_time() < end:
        pass
child = None
for line in sys.stdin:
    word, _, arg = line.strip().partition(" ")
    if word == "spawn":
        child = subprocess.Popen([sys.executable, "-c", "import sys; exec(sys.argv[1])",
                                  "import time\nend = time.process_time() + %s / 1000\n"
                                  "while time.process_time() < end: pass" % arg.strip()])
    elif word == "wait":
        child.wait()
    else:
        burn(float(word))
    print(time.process_time_ns(), flush=True)
"""


@pytest.fixture
def burner():
    proc = subprocess.Popen([sys.executable, "-c", BURNER], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True)

    def ask(line: str) -> int:
        proc.stdin.write(line + "\n")
        proc.stdin.flush()
        return int(proc.stdout.readline())

    ask("0")  # started
    yield proc, ask
    proc.kill()
    proc.wait()


def test_own_cpu_matches_what_the_process_reads_itself(burner):
    proc, ask = burner
    meter = ProcessCpu(proc.pid, children=False)
    before = meter.read_ns()
    self_reported = ask("150")
    after = meter.read_ns()
    assert 150e6 <= after - before < 170e6
    # the same clock: what it printed, plus the little it used to print and block
    assert 0 <= after - self_reported < 5e6


def test_children_are_counted_while_alive_and_once_reaped(burner):
    proc, ask = burner
    with_children = ProcessCpu(proc.pid)
    alone = ProcessCpu(proc.pid, children=False)
    start, start_alone = with_children.read_ns(), alone.read_ns()
    ask("spawn 200")
    deadline = time.monotonic() + 10
    while with_children.read_ns() - start < 50e6 and time.monotonic() < deadline:
        time.sleep(0.005)  # the child burns: its own clock is counted while it lives
    assert with_children.read_ns() - start >= 50e6
    assert alone.read_ns() - start_alone < 20e6
    ask("wait")  # reaped: now in the parent's cutime (10 ms ticks)
    total = with_children.read_ns()
    # the child's 200 ms plus its interpreter's start-up, counted once
    assert 200e6 <= total - start < 400e6
    assert with_children.read_ns() >= total  # never decreases
    assert alone.read_ns() - start_alone < 20e6


def test_a_gone_process_keeps_its_last_reading():
    proc = subprocess.Popen([sys.executable, "-c", "import time\nend = time.process_time() + 0.05"
                             "\nwhile time.process_time() < end: pass\ninput()"],
                            stdin=subprocess.PIPE, text=True)
    meter = ProcessCpu(proc.pid)
    deadline = time.monotonic() + 10
    while meter.read_ns() < 50e6 and time.monotonic() < deadline:
        time.sleep(0.01)
    last = meter.read_ns()
    assert meter.alive()
    proc.kill()
    proc.wait()
    assert not meter.alive()
    assert own_cpu_ns(proc.pid) is None
    assert meter.read_ns() == last


def test_no_such_process_is_one_line():
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    with pytest.raises(CpuUnavailable, match=f"^no process {proc.pid}$"):
        ProcessCpu(proc.pid)


def test_table_finds_grandchildren_by_parent_links(burner):
    proc, ask = burner
    ask("spawn 100")
    table = ProcessTable(rescan_s=0)
    table.refresh()
    kids = table.descendants(proc.pid)
    assert len(kids) == 1
    assert {proc.pid, kids[0]} <= set(table.descendants(os.getpid()))
    ask("wait")
    table.refresh()
    assert table.descendants(proc.pid) == []
