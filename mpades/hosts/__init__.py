"""Agent hosts: where think cycles run when they do not run in the engine's process.

A host receives think requests when cycles start (:meth:`Host.submit`) and
hands back results when the engine needs them (:meth:`Host.collect`).  The
engine submits every cycle that starts before the safe horizon and collects
only when the next event could depend on a result, so cycles on different
hosts run concurrently.  Results are converted to ticks by the agent's clock
on the engine side (:func:`store_result`), so a remote agent's think time is
counted exactly as an in-process one's.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

from mpades.think import ReplayClock

if TYPE_CHECKING:
    from mpades.agent_state import AgentState


class HostError(RuntimeError):
    """A host could not be started (a missing program, no Ray cluster)."""


@dataclass(frozen=True)
class HostOptions:
    """Settings shared by the hosts of one run."""

    think_budget_s: float = 30.0
    max_message_bytes: int = 1 << 20
    startup_timeout_s: float = 60.0
    ray_address: str | None = None
    python: str | None = None  # interpreter for Python agent processes (default: this one)
    env: dict[str, str] = field(default_factory=dict)


class Host(Protocol):
    """What the engine needs of a host."""

    def start(self, agents: list[AgentState], seed: int, tick_seconds: float) -> None:
        """Launch the agents' processes (or actors) and set the agents up; ``seed`` is
        the run's root seed (see :func:`agent_seed`), ``tick_seconds`` the world's tick."""
        ...

    def submit(self, state: AgentState, t: int, sensation: Any, woken: bool, sent: int) -> None:
        """Send the think cycle ``state`` just started; must not wait for its result."""
        ...

    def collect(self, state: AgentState) -> None:
        """Wait for ``state``'s current cycle and store its result (or its error) with
        :func:`store_result` or :func:`store_error`."""
        ...

    def close(self) -> None:
        """Stop every process or actor this host started."""
        ...


def store_result(state: AgentState, raw_actions: list[tuple[int, int, Any]], wakes: list[int],
                 cpu_ns: int, spent: int, returned: Any = None,
                 metrics: dict[str, Any] | None = None) -> None:
    """Convert a remote cycle's raw amounts to ticks with ``state``'s clock and store them.

    ``returned`` is the type name of a non-None value ``think`` returned (if
    any); ``metrics`` the agent metrics the cycle reported (``ctx.metric``).
    """
    clock = state.clock
    cycle = state.cycle
    cycle.actions[:] = [a[2] for a in raw_actions]
    if isinstance(clock, ReplayClock):
        rec = clock.replay_cycle(len(raw_actions))
        cycle.offsets[:] = rec.offsets
        cycle.total = rec.total
    else:
        cycle.offsets[:] = [clock.ticks_of(c, s) for c, s, _ in raw_actions]
        cycle.total = max(clock.ticks_of(cpu_ns, spent), cycle.offsets[-1] if cycle.offsets else 0)
    cycle.wakes[:] = wakes
    cycle.cpu_ns = cpu_ns
    cycle.error = None
    cycle.ready = True
    if isinstance(returned, str) and state.report.returned is None:
        state.report.returned = returned
    if metrics:
        state.ctx.metrics.update(metrics)


def store_error(state: AgentState, reason: str, traceback: Any = None) -> None:
    """Record that ``state``'s current cycle failed: the agent will be lost with ``reason``
    (``traceback``: the agent's own, as text, when it crashed)."""
    state.cycle.error = reason
    state.cycle.traceback = traceback if isinstance(traceback, str) else None
    state.cycle.ready = True


def agent_seed(root_seed: int, index: int) -> dict[str, Any]:
    """The seed an agent process gets: the same SeedSequence child as in-process."""
    return {"entropy": int(root_seed), "spawn_key": [index + 1]}


def init_spec(state: AgentState, root_seed: int, tick_seconds: float) -> dict[str, Any]:
    """The ``init`` entry for one agent."""
    clock = state.clock
    if clock.mode == "measured":
        clock_spec: dict[str, Any] = {"mode": "measured", "cpu_scale": clock.cpu_scale}
    elif clock.mode == "declared":
        clock_spec = {"mode": "declared", "ticks": clock.ticks}
    else:
        clock_spec = {"mode": "replay"}
    return {
        "name": state.name,
        "role": state.role,
        "class": state.agent_class,
        "params": state.params,
        "seed": agent_seed(root_seed, state.index),
        "clock": clock_spec,
        "tick_seconds": tick_seconds,
    }


def make_host(kind: str, options: HostOptions) -> Host:
    """A host of the given kind (imported on demand: Ray is an optional extra)."""
    if kind == "subprocess":
        from mpades.hosts.subprocess_host import SubprocessHost

        return SubprocessHost(options)
    if kind == "ray":
        from mpades.hosts.ray_host import RayHost

        return RayHost(options)
    raise ValueError(f"unknown host kind {kind!r} (one of subprocess, ray)")
