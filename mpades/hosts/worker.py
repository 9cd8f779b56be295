"""The Python side of the agent-host protocol: runs a group of agents.

``python -m mpades.hosts.worker`` speaks the protocol on its standard input
and output (see ``docs/protocol.md``); the Ray host runs the same
:class:`AgentGroup` inside an actor.  Agent code that prints is harmless:
``sys.stdout`` is sent to standard error, the protocol keeps the real one.
"""

from __future__ import annotations

import os
import sys
import time
from typing import Any

import numpy as np

from mpades.agent import AgentSetup, ThinkContext, action_error
from mpades.canonical import NotJSONError, to_json
from mpades.hosts.protocol import (
    DEFAULT_MAX_MESSAGE,
    PROTOCOL_VERSION,
    ProtocolError,
    decode_body,
    encode_message,
)
from mpades.plugins import load_object
from mpades.think import DeclaredClock, MeasuredClock, ThinkClock
from mpades.tracebacks import short_traceback


class RemoteThinkContext(ThinkContext):
    """Records, for each action, the CPU ns and declared ticks used so far."""

    __slots__ = ("raw_actions", "t0")

    def act(self, raw: Any) -> None:
        self.raw_actions.append([time.thread_time_ns() - self.t0, self.spent, raw])


def seed_sequence(spec: dict[str, Any]) -> np.random.SeedSequence:
    """The agent's SeedSequence from the ``seed`` field of an init message."""
    return np.random.SeedSequence(int(spec["entropy"]),
                                  spawn_key=tuple(int(k) for k in spec.get("spawn_key", ())))


def clock_for(spec: dict[str, Any], tick_seconds: float) -> ThinkClock:
    """The clock that answers ``ctx.used()`` inside the agent's process."""
    if spec.get("mode") == "measured":
        return MeasuredClock(tick_seconds, float(spec.get("cpu_scale", 1.0)))
    return DeclaredClock(int(spec.get("ticks", 0)) if spec.get("mode") == "declared" else 0)


class AgentGroup:
    """Agents of one host process or actor, built from an ``init`` message."""

    def __init__(self, init: dict[str, Any]) -> None:
        if init.get("protocol") != PROTOCOL_VERSION:
            raise ProtocolError(f"protocol version {init.get('protocol')!r} is not "
                                f"{PROTOCOL_VERSION}")
        self.agents: dict[str, Any] = {}
        self.contexts: dict[str, RemoteThinkContext] = {}
        self.clocks: dict[str, ThinkClock] = {}
        for spec in init["agents"]:
            name = spec["name"]
            cls = load_object(spec["class"])
            agent = cls(**spec.get("params", {}))
            seq = seed_sequence(spec["seed"])
            rng = np.random.Generator(np.random.PCG64(seq))
            tick = float(spec["tick_seconds"])
            ctx = RemoteThinkContext(name, rng, None)
            clock = clock_for(spec.get("clock", {}), tick)
            clock.bind(ctx)
            agent.setup(AgentSetup(name, spec.get("role", name), dict(spec.get("params", {})),
                                   rng, tick, seq))
            self.agents[name], self.contexts[name], self.clocks[name] = agent, ctx, clock

    def think(self, msg: dict[str, Any]) -> dict[str, Any]:
        """Run one think cycle; the ``done`` (or ``error``) message to send back."""
        name = msg["agent"]
        ctx = self.contexts[name]
        ctx.now = msg["time"]
        ctx.woken = bool(msg["woken"])
        ctx.actions = []
        ctx.raw_actions = []
        ctx.wakes = []
        ctx.spent = 0
        ctx.metrics = {}  # this cycle's metrics travel with its result
        clock = self.clocks[name]
        clock.begin()
        ctx.t0 = time.thread_time_ns()
        try:
            ret = self.agents[name].think(ctx, msg["sensation"])
        except Exception as exc:  # reported; the engine loses the agent
            return {"type": "error", "agent": name, "cycle": msg["cycle"],
                    "message": f"crashed: {type(exc).__name__}: {exc}",
                    "traceback": short_traceback(exc)}
        cpu = time.thread_time_ns() - ctx.t0
        try:  # actions are converted exactly as the engine converts in-process ones
            actions = [[c, s, to_json(raw)] for c, s, raw in ctx.raw_actions]
        except NotJSONError:
            return {"type": "error", "agent": name, "cycle": msg["cycle"],
                    "message": action_error([a[2] for a in ctx.raw_actions])}
        done = {"type": "done", "agent": name, "cycle": msg["cycle"], "actions": actions,
                "wakes": [int(w) for w in ctx.wakes], "cpu_ns": cpu, "spent": ctx.spent}
        if ret is not None:
            done["returned"] = type(ret).__name__
        if ctx.metrics:
            done["metrics"] = ctx.metrics
        return done


def _read_exact(fd: int, n: int) -> bytes | None:
    chunks = []
    while n:
        data = os.read(fd, n)
        if not data:
            return None
        chunks.append(data)
        n -= len(data)
    return b"".join(chunks)


def serve(in_fd: int, out_fd: int, max_message: int = DEFAULT_MAX_MESSAGE) -> int:
    """The worker loop: answer messages until ``shutdown`` or end of input."""
    group: AgentGroup | None = None

    def send(msg: dict[str, Any]) -> None:
        data = encode_message(msg)
        view = memoryview(data)
        while view:
            n = os.write(out_fd, view)
            view = view[n:]

    while True:
        header = _read_exact(in_fd, 4)
        if header is None:
            return 0  # the engine went away: leave quietly
        n = int.from_bytes(header, "big")
        if n > max_message:
            raise ProtocolError(f"message of {n} bytes exceeds the limit of {max_message}")
        body = _read_exact(in_fd, n)
        if body is None:
            return 0
        msg = decode_body(body)
        kind = msg["type"]
        if kind == "think":
            assert group is not None, "think before init"
            reply = group.think(msg)
            try:
                send(reply)
            except (TypeError, ValueError) as exc:  # an action that is not JSON
                send({"type": "error", "agent": msg["agent"], "cycle": msg["cycle"],
                      "message": f"protocol error: action is not JSON data: {exc}"})
        elif kind == "init":
            group = AgentGroup(msg)
            send({"type": "ready", "protocol": PROTOCOL_VERSION, "agents": list(group.agents)})
        elif kind == "shutdown":
            return 0


def main() -> int:
    """Entry point of ``python -m mpades.hosts.worker``."""
    out_fd = os.dup(1)
    os.dup2(2, 1)  # agent prints go to stderr, never into the protocol stream
    sys.stdout = sys.stderr
    return serve(0, out_fd)


if __name__ == "__main__":
    sys.exit(main())
