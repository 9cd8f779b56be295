"""Agents in separate OS processes, speaking the framed protocol over pipes.

Each *group* of agents is one process: ``python -m mpades.hosts.worker`` for
Python agents, or any program given as the agent's ``command``.  A process
that crashes, is killed, answers garbage or an oversized message, or stays
silent past the wall-clock think budget is killed; every agent in it is
lost with the reason, and the run goes on.

Each process starts in a session (and process group) of its own, and the
whole group is killed when the host closes: processes an agent forked do
not outlive the run.
"""

from __future__ import annotations

import os
import selectors
import signal
import subprocess
import sys
import time
from typing import TYPE_CHECKING, Any

from mpades.hosts import HostError, HostOptions, init_spec, store_error, store_result
from mpades.hosts.protocol import (
    PROTOCOL_VERSION,
    FrameReader,
    ProtocolError,
    decode_body,
    encode_message,
    validate_done,
    validate_reply,
)

if TYPE_CHECKING:
    from mpades.agent_state import AgentState


SPIN_S = 50e-6


class _Group:
    """One agent process."""

    def __init__(self, key: str, command: list[str], agents: list[AgentState], env: dict[str, str],
                 max_message: int) -> None:
        self.key = key
        self.agents = {state.name: state for state in agents}
        # A session of its own: Ctrl-C on the terminal goes to the engine only, and
        # killpg reaches everything the agent forked.
        self.proc = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     bufsize=0, close_fds=True, env=env,
                                     start_new_session=True)
        assert self.proc.stdin is not None and self.proc.stdout is not None
        self.wfd = self.proc.stdin.fileno()
        self.rfd = self.proc.stdout.fileno()
        os.set_blocking(self.wfd, False)
        self.reader = FrameReader(max_message)
        self.dead: str | None = None
        self.results: dict[tuple[str, int], dict[str, Any]] = {}
        self.sent_at: dict[str, float] = {}
        self.ready = False

    def describe(self) -> str:
        return f"agent process {self.key} (pid {self.proc.pid})"

    def kill_group(self) -> None:
        """Kill the process and everything it started (its process group)."""
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass  # the group is empty already


class SubprocessHost:
    """Runs agents in OS processes; one :class:`_Group` per process."""

    def __init__(self, options: HostOptions | None = None) -> None:
        self.options = options or HostOptions()
        self.groups: list[_Group] = []
        self.by_agent: dict[str, _Group] = {}
        self.selector = selectors.DefaultSelector()

    # ---- lifecycle ---------------------------------------------------------

    def _env(self) -> dict[str, str]:
        env = dict(os.environ)
        # Whatever the engine can import (tests, examples, the working dir), so can a
        # worker, in the engine's order (the working dir, if at all, last).
        paths = [p or os.getcwd() for p in sys.path if p == "" or os.path.isdir(p)]
        env["PYTHONPATH"] = os.pathsep.join(dict.fromkeys(paths))
        env.update(self.options.env)
        return env

    def start(self, agents: list[AgentState], seed: int, tick_seconds: float = 0.01) -> None:
        """Start one process per group and set every agent up; failures lose the agents."""
        by_group: dict[str, list[AgentState]] = {}
        for state in agents:
            by_group.setdefault(state.group or state.name, []).append(state)
        env = self._env()
        python = self.options.python or sys.executable
        for key, members in by_group.items():
            # -P: `python -m` would otherwise put the working dir first on sys.path.
            command = members[0].command or [python, "-P", "-m", "mpades.hosts.worker"]
            try:
                g = _Group(key, list(command), members, env, self.options.max_message_bytes)
            except OSError as exc:
                self.close()
                raise HostError(f"agent {members[0].name!r}: cannot start {command[0]!r}: "
                                f"{exc.strerror}") from None
            self.groups.append(g)
            self.selector.register(g.rfd, selectors.EVENT_READ, g)
            for state in members:
                self.by_agent[state.name] = g
            init = {"type": "init", "protocol": PROTOCOL_VERSION,
                    "agents": [init_spec(state, seed, tick_seconds) for state in members]}
            self._send(g, init)
        deadline = time.monotonic() + self.options.startup_timeout_s
        for g in self.groups:
            while g.dead is None and not g.ready:
                if not self._pump(deadline):
                    self._kill(g, f"failed to start: no 'ready' within "
                                  f"{self.options.startup_timeout_s:g} s")

    def close(self) -> None:
        """Ask every process to stop, then make sure it has."""
        for g in self.groups:
            if g.dead is None:
                try:
                    self._send(g, {"type": "shutdown"})
                except OSError:
                    pass
        end = time.monotonic() + 2.0
        for g in self.groups:
            try:
                g.proc.wait(timeout=max(0.0, end - time.monotonic()))
            except subprocess.TimeoutExpired:
                g.proc.kill()
                g.proc.wait()
            g.kill_group()  # whatever the agent forked goes with it
            for f in (g.proc.stdin, g.proc.stdout):
                if f is not None:
                    f.close()
        self.groups.clear()
        self.selector.close()

    # ---- think cycles --------------------------------------------------------

    def submit(self, state: AgentState, t: int, sensation: Any, woken: bool, sent: int) -> None:
        """Send a think request; results are read later by :meth:`collect`."""
        g = self.by_agent[state.name]
        if g.dead is not None:
            store_error(state, g.dead)
            return
        state.cycle.ready = False
        g.sent_at[state.name] = time.monotonic()
        self._send(g, {"type": "think", "agent": state.name, "cycle": state.cycle.serial, "time": t,
                       "sent": sent, "woken": woken, "sensation": sensation})

    def collect(self, state: AgentState) -> None:
        """Wait for ``state``'s current cycle, within the think budget."""
        g = self.by_agent[state.name]
        key = (state.name, state.cycle.serial)
        deadline = g.sent_at.get(state.name, time.monotonic()) + self.options.think_budget_s
        # Spin briefly before sleeping: a quick answer then costs no wake-up of an idle core.
        spin_until = time.perf_counter() + SPIN_S
        while key not in g.results and g.dead is None and time.perf_counter() < spin_until:
            for k, _ in self.selector.select(0):
                self._read(k.data)
        while key not in g.results and g.dead is None:
            if not self._pump(deadline):
                self._kill(g, f"hung: {state.name} gave no result within "
                              f"{self.options.think_budget_s:g} s of wall time")
        msg = g.results.pop(key, None)
        if msg is None:
            store_error(state, g.dead or "lost")
        elif msg["type"] == "error":
            store_error(state, str(msg["message"]), msg.get("traceback"))
        else:
            store_result(state, msg["_actions"], msg["wakes"], msg["cpu_ns"], msg["spent"],
                         msg.get("returned"), msg.get("metrics"))

    # ---- plumbing ------------------------------------------------------------

    def _send(self, g: _Group, msg: dict[str, Any]) -> None:
        try:
            data = memoryview(encode_message(msg))
        except (TypeError, ValueError) as exc:
            raise ProtocolError(f"cannot send to {g.describe()}: not JSON data: {exc}") from None
        while data and g.dead is None:
            try:
                n = os.write(g.wfd, data)
                data = data[n:]
            except BlockingIOError:
                # The child is busy writing to us: drain its output, then retry.
                self._pump(time.monotonic() + 0.05)
            except (BrokenPipeError, OSError):
                self._kill(g, self._exit_reason(g))

    def _pump(self, deadline: float) -> bool:
        """Read from every process that has output, waiting until ``deadline`` at most.

        Returns False if the deadline passed with nothing to read.
        """
        timeout = deadline - time.monotonic()
        if timeout <= 0:
            return False
        ready = self.selector.select(timeout)
        for key, _ in ready:
            self._read(key.data)
        return bool(ready) or time.monotonic() < deadline

    def _read(self, g: _Group) -> None:
        try:
            data = os.read(g.rfd, 1 << 16)
        except OSError:
            data = b""
        if not data:
            self._kill(g, self._exit_reason(g))
            return
        try:
            for body in g.reader.feed(data):
                self._accept(g, decode_body(body))
        except ProtocolError as exc:
            self._kill(g, f"protocol error: {str(exc)[:300]}")

    def _accept(self, g: _Group, msg: dict[str, Any]) -> None:
        kind = msg["type"]
        validate_reply(msg)
        if kind == "ready":
            if msg["protocol"] != PROTOCOL_VERSION:
                raise ProtocolError(f"agent speaks protocol {msg['protocol']!r}, "
                                    f"not {PROTOCOL_VERSION}")
            g.ready = True
            return
        if kind not in ("done", "error"):
            raise ProtocolError(f"unexpected {kind!r} message from the agent")
        name, cycle = msg["agent"], msg["cycle"]
        state = g.agents.get(name)
        if state is None or cycle != state.cycle.serial or not state.thinking:
            raise ProtocolError(f"result for {name!r} cycle {cycle!r}, which is not thinking")
        if kind == "done":
            msg["_actions"] = validate_done(msg)
        g.results[(name, cycle)] = msg

    def _exit_reason(self, g: _Group) -> str:
        try:
            code = g.proc.wait(timeout=1.0)
        except subprocess.TimeoutExpired:
            return f"crashed: {g.describe()} closed its output"
        return f"crashed: {g.describe()} exited with code {code}"

    def _kill(self, g: _Group, reason: str) -> None:
        if g.dead is not None:
            return
        g.dead = reason
        try:
            self.selector.unregister(g.rfd)
        except (KeyError, ValueError):
            pass
        if g.proc.poll() is None:
            g.proc.kill()
        g.proc.wait()
        g.kill_group()
