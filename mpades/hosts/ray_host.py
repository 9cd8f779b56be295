"""Agents as Ray actors: one actor per group, on any machine of a Ray cluster.

Each actor runs the same :class:`~mpades.hosts.worker.AgentGroup` as an agent
process, so think times are measured where the agent runs, and results are
counted in ticks by the engine exactly as for the other hosts.  With no
``ray_address`` a local Ray instance is started and shut down with the run;
with one (``"auto"`` or ``"host:port"``) the run joins that cluster and
leaves it running.

A local instance listens on 127.0.0.1 only and never joins a cluster named
by ``RAY_ADDRESS`` (see :func:`init_ray`); which cluster a run uses is said
on standard error.
"""

from __future__ import annotations

import os
import sys
import time
from typing import TYPE_CHECKING, Any

from mpades.hosts import HostError, HostOptions, init_spec, store_error, store_result
from mpades.hosts.protocol import PROTOCOL_VERSION, ProtocolError, validate_done

if TYPE_CHECKING:
    from mpades.agent_state import AgentState


def init_ray(address: str | None = None, **kwargs: Any) -> str:
    """Start a local Ray instance bound to 127.0.0.1 (``address`` None) or join the
    cluster at ``address``; returns a one-line description of what it did.

    Ray's defaults would bind a local instance to the machine's network address
    and, with ``RAY_ADDRESS`` set, join that cluster instead: neither is what a
    run that asked for nothing wants.
    """
    import ray
    from ray._private import ray_constants

    if address:
        ray.init(address=address, **kwargs)
        return f"ray: joined the cluster at {ray.get_runtime_context().gcs_address}"
    # Ray takes 127.0.0.1 as its node address only with "clusters" switched off
    # (its setting for laptops); the variable reaches the processes Ray starts.
    name = ray_constants.ENABLE_RAY_CLUSTERS_ENV_VAR
    saved_env, saved_flag = os.environ.get(name), ray_constants.ENABLE_RAY_CLUSTER
    os.environ[name] = "0"
    ray_constants.ENABLE_RAY_CLUSTER = False
    try:
        ray.init(address="local", **kwargs)
    finally:
        ray_constants.ENABLE_RAY_CLUSTER = saved_flag
        if saved_env is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = saved_env
    ignored = " (RAY_ADDRESS ignored: give the address to join a cluster)" if os.environ.get(
        "RAY_ADDRESS") else ""
    return f"ray: started a local instance at {ray.get_runtime_context().gcs_address}{ignored}"


class AgentGroupActor:
    """The actor: an AgentGroup behind Ray's method calls (JSON-shaped dicts only)."""

    def __init__(self, init: dict[str, Any]) -> None:
        from mpades.hosts.worker import AgentGroup

        self.group = AgentGroup(init)

    def ready(self) -> dict[str, Any]:
        return {"type": "ready", "protocol": PROTOCOL_VERSION, "agents": list(self.group.agents),
                "node": os.uname().nodename, "pid": os.getpid()}

    def think(self, msg: dict[str, Any]) -> dict[str, Any]:
        return self.group.think(msg)


class RayHost:
    """Runs groups of agents as Ray actors."""

    def __init__(self, options: HostOptions | None = None) -> None:
        self.options = options or HostOptions()
        self.actors: dict[str, Any] = {}      # group -> actor handle
        self.group_of: dict[str, str] = {}    # agent -> group
        self.dead: dict[str, str] = {}        # group -> reason
        self.in_flight: dict[str, tuple[Any, float]] = {}
        self.placement: dict[str, str] = {}   # group -> node name
        self._started_ray = False

    def start(self, agents: list[AgentState], seed: int, tick_seconds: float = 0.01) -> None:
        """Connect to (or start) Ray, create one actor per group, wait until all are ready."""
        try:
            import ray
        except ImportError:
            raise HostError("hosts kind 'ray' needs Ray: pip install 'mpades[ray]'") from None
        for state in agents:
            if state.command:
                raise HostError(f"agent {state.name!r}: command agents run on subprocess hosts, "
                                "not on Ray")
        self._ray = ray
        if not ray.is_initialized():
            paths = [p or os.getcwd() for p in sys.path if p == "" or os.path.isdir(p)]
            kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": True,
                                      "configure_logging": False}
            if not self.options.ray_address:
                # A local instance sees what this process sees.
                kwargs["runtime_env"] = {"env_vars": {"PYTHONPATH": os.pathsep.join(paths)}}
            try:
                print(f"mpades: {init_ray(self.options.ray_address, **kwargs)}", file=sys.stderr)
            except ConnectionError as exc:
                raise HostError(f"cannot reach the Ray cluster: {exc}") from None
            self._started_ray = True
        by_group: dict[str, list[AgentState]] = {}
        for state in agents:
            by_group.setdefault(state.group or state.name, []).append(state)
        actor_cls = ray.remote(AgentGroupActor)
        for key, members in by_group.items():
            init = {"type": "init", "protocol": PROTOCOL_VERSION,
                    "agents": [init_spec(state, seed, tick_seconds) for state in members]}
            # num_cpus=0: an actor that mostly waits must not block others from being
            # placed; SPREAD deals groups over the cluster's nodes.
            self.actors[key] = actor_cls.options(num_cpus=0,
                                                 scheduling_strategy="SPREAD").remote(init)
            for state in members:
                self.group_of[state.name] = key
        refs = {key: actor.ready.remote() for key, actor in self.actors.items()}
        for key, ref in refs.items():
            try:
                info = ray.get(ref, timeout=self.options.startup_timeout_s)
                self.placement[key] = info["node"]
            except Exception as exc:  # the actor failed to build its agents
                self._kill(key, f"failed to start: {_reason(exc)}")

    def submit(self, state: AgentState, t: int, sensation: Any, woken: bool, sent: int) -> None:
        """Call the actor's ``think``; the reference is waited on in :meth:`collect`."""
        key = self.group_of[state.name]
        if key in self.dead:
            store_error(state, self.dead[key])
            return
        state.cycle.ready = False
        msg = {"type": "think", "agent": state.name, "cycle": state.cycle.serial, "time": t, "sent": sent,
               "woken": woken, "sensation": sensation}
        self.in_flight[state.name] = (self.actors[key].think.remote(msg), time.monotonic())

    def collect(self, state: AgentState) -> None:
        """Wait for the result within the think budget; faults lose the whole group."""
        key = self.group_of[state.name]
        ref, sent = self.in_flight.pop(state.name, (None, 0.0))
        if key in self.dead or ref is None:
            store_error(state, self.dead.get(key, "lost"))
            return
        remaining = max(0.0, sent + self.options.think_budget_s - time.monotonic())
        try:
            msg = self._ray.get(ref, timeout=remaining)
        except self._ray.exceptions.GetTimeoutError:
            self._kill(key, f"hung: {state.name} gave no result within "
                            f"{self.options.think_budget_s:g} s of wall time")
            store_error(state, self.dead[key])
            return
        except Exception as exc:
            self._kill(key, f"crashed: Ray actor of group {key!r} failed: {_reason(exc)}")
            store_error(state, self.dead[key])
            return
        if msg["type"] == "error":
            store_error(state, str(msg["message"]), msg.get("traceback"))
            return
        try:
            actions = validate_done(msg)
        except ProtocolError as exc:
            self._kill(key, f"protocol error: {exc}")
            store_error(state, self.dead[key])
            return
        store_result(state, actions, msg["wakes"], msg["cpu_ns"], msg["spent"], msg.get("returned"),
                     msg.get("metrics"))

    def close(self) -> None:
        """Kill the actors; shut Ray down if this host started it."""
        for key in list(self.actors):
            self._kill(key, "closed")
        self.actors.clear()
        if self._started_ray:
            self._ray.shutdown()
            self._started_ray = False

    def _kill(self, key: str, reason: str) -> None:
        self.dead.setdefault(key, reason)
        actor = self.actors.get(key)
        if actor is not None:
            try:
                self._ray.kill(actor)
            except Exception:  # already gone
                pass


def _reason(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[-1] if text else ''}"
