"""The world-model contract a domain implements.

A world is the single authority on state.  The engine calls it in a fixed
pattern: ``setup`` once, then, whenever simulated time moves to ``t``,
``advance(t)`` before anything is sensed or realized at ``t``.  At ``t`` the
engine may ask ``sense(agent, t)`` for a sensation (built from the state at
``t``), ``realize(agent, action, t)`` for an action that takes effect at
``t``, and ``on_event(payload, t)`` for an event the world scheduled for
itself.  ``parse_action`` validates what an agent sent and must not change
the world.

Time is an integer number of ticks; ``tick_seconds`` says how long a tick is.
Latencies are in ticks; the world declares its latencies and the minimum it
guarantees for each.  ``min_act_latency`` must be at least 1: it is what lets
the engine run agents' think cycles in parallel without rollback.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, Protocol

import numpy as np

if TYPE_CHECKING:
    from pydantic import BaseModel

SimTime = int


class ActionError(ValueError):
    """Raised by :meth:`WorldModel.parse_action` for an action the world refuses."""


class NotSetUpError(RuntimeError):
    """Raised when a world is used before :meth:`WorldModel.setup`."""


@dataclass(frozen=True)
class AgentInfo:
    """What a world knows of an agent: its name, role and the config's params."""

    name: str
    role: str
    params: dict[str, Any] = field(default_factory=dict)


class SensingHandle(Protocol):
    """A periodic sensing schedule; ``cancel()`` stops it."""

    def cancel(self) -> None: ...


class WorldContext(Protocol):
    """The engine services a world may use (given to :meth:`WorldModel.setup`)."""

    @property
    def now(self) -> SimTime:
        """The current simulated time."""
        ...

    @property
    def end_time(self) -> SimTime:
        """The run's end time (events after it are not processed)."""
        ...

    @property
    def agents(self) -> Sequence[AgentInfo]:
        """All agents of the run, in configuration order."""
        ...

    @property
    def rng(self) -> np.random.Generator:
        """The world's own random stream, spawned from the run's root seed."""
        ...

    def sense_at(self, t: SimTime, agents: Iterable[str]) -> None:
        """Create sensations for ``agents`` at time ``t`` (``t >= now``)."""
        ...

    def sense_every(
        self, agents: Iterable[str], period: SimTime, first: SimTime | None = None
    ) -> SensingHandle:
        """Create sensations for ``agents`` every ``period`` ticks from ``first``."""
        ...

    def schedule(self, t: SimTime, payload: Any) -> None:
        """Schedule a world event: ``on_event(payload, t)`` is called at ``t``."""
        ...

    def is_lost(self, agent: str) -> bool:
        """Whether ``agent`` has been lost (crashed, hung, spoke garbage)."""
        ...


#: The methods every world must override; the others have working defaults.
REQUIRED_METHODS = ("setup", "sense", "realize")


class WorldModel:
    """Base class of every domain's world model.

    Subclasses set the class attributes below (or instance attributes in
    ``__init__``) and override the methods.  The engine never calls a method
    out of the documented order; :func:`mpades.testing.check_world` checks
    that a world keeps its side of the contract.

    **Required:** :meth:`setup`, :meth:`sense`, :meth:`realize`.
    **Optional** (the default in brackets): :meth:`advance` (nothing),
    :meth:`parse_action` (accept anything), :meth:`action_latency`
    (``act_latency``), :meth:`on_event` (nothing), :meth:`agent_lost`
    (nothing), :meth:`done` (never), :meth:`finish` (nothing),
    :meth:`snapshot` (``None``: the checker then cannot test that
    ``parse_action`` leaves the world alone), :meth:`metrics` (none),
    :meth:`sample_action` (``None``: the checker sends only garbage).

    Everything a world hands out -- sensations, metrics, snapshots, world
    event payloads in the trace -- is JSON data: dicts with str keys, lists
    (tuples are sent as lists), str, int, float, bool, None.  numpy scalars
    and arrays are converted exactly, the same for every host; anything
    else (a set, an object) stops the run with one line naming the call.

    A domain may declare ``Params``, a pydantic model of its parameters; run
    configs are then validated against it before anything runs, and the
    world is built as ``World(**params)`` with the validated values (without
    ``Params``, with the config's ``[world]`` table as it is).  A
    ``Path``-typed field given a relative path is resolved relative to the
    config file.  ``agent_types`` maps short names
    that configs may use (``type = "random"``) to agent classes.

    ``output_dir`` is the folder a world may write its own files into (set
    by the runner before ``setup``; ``None`` when the run writes nothing).
    It is a private staging folder whose files are moved into the run's
    ``--out`` when the run ends, so relative file names belong under it.
    """

    tick_seconds: ClassVar[float] = 0.01
    output_dir: Path | None = None
    sense_latency: SimTime = 1
    act_latency: SimTime = 1
    min_sense_latency: SimTime = 0
    min_act_latency: SimTime = 1

    Params: ClassVar[type[BaseModel] | None] = None
    agent_types: ClassVar[dict[str, str | type]] = {}

    def setup(self, ctx: WorldContext) -> None:
        """Required.  Called once before the run starts: keep ``ctx``, schedule sensing."""
        raise NotImplementedError  # abstract

    def advance(self, to_time: SimTime) -> None:
        """Bring the state to ``to_time`` (called before any work at that time)."""

    def sense(self, agent: str, t: SimTime) -> Any:
        """Required.  The sensation for ``agent`` at ``t`` (JSON data), or ``None`` for none.

        Must raise (typically :class:`NotSetUpError`) if called before setup.
        """
        raise NotImplementedError  # abstract

    def parse_action(self, agent: str, raw: Any) -> Any:
        """Validate what ``agent`` sent and return the action to realize.

        Raises :class:`ActionError` for an invalid action.  Must not change the
        world: it may be called at any time, in any order.
        """
        return raw

    def action_latency(self, agent: str, action: Any) -> SimTime:
        """Ticks between an action's stamp and its effect (default ``act_latency``)."""
        return self.act_latency

    def realize(self, agent: str, action: Any, t: SimTime) -> None:
        """Required.  Apply ``agent``'s ``action``, taking effect at ``t``."""
        raise NotImplementedError  # abstract

    def on_event(self, payload: Any, t: SimTime) -> None:
        """Handle a world event scheduled with ``ctx.schedule``."""

    def agent_lost(self, agent: str, reason: str) -> None:
        """``agent`` is gone (crashed, hung, garbage); the run goes on."""

    def done(self) -> bool:
        """Whether the simulation should stop now."""
        return False

    def finish(self) -> None:
        """Called once when the run ends, however it ends (also after an error):
        flush and close whatever the world opened (logs, files)."""

    def snapshot(self) -> Any:
        """The full state as JSON data (used by checks and debuggers)."""
        return None

    def metrics(self) -> dict[str, Any]:
        """Results of the run as JSON data (scalars or lists for series)."""
        return {}

    def sample_action(self, agent: str, rng: np.random.Generator) -> Any:
        """A random valid raw action for ``agent`` (used by the conformance checker).

        Return ``None`` if the world has no way to sample actions.
        """
        return None


def validate_latencies(world: WorldModel) -> None:
    """Raise :class:`ValueError` naming the first latency a world declares wrongly."""
    name = type(world).__name__
    tick = getattr(world, "tick_seconds", None)
    if not isinstance(tick, (int, float)) or tick <= 0:
        raise ValueError(f"world {name}: tick_seconds must be a positive number, got {tick!r}")
    for attr in ("sense_latency", "act_latency", "min_sense_latency", "min_act_latency"):
        value = getattr(world, attr)
        if not isinstance(value, int) or isinstance(value, bool) or value < 0:
            raise ValueError(f"world {name}: {attr} must be a non-negative int, got {value!r}")
    if world.min_act_latency < 1:
        raise ValueError(
            f"world {name}: min_act_latency must be >= 1 tick (got {world.min_act_latency}); "
            "an action may never take effect in the tick it was decided"
        )
    if world.sense_latency < world.min_sense_latency:
        raise ValueError(
            f"world {name}: sense_latency {world.sense_latency} is below its declared "
            f"min_sense_latency {world.min_sense_latency}"
        )
    if world.act_latency < world.min_act_latency:
        raise ValueError(
            f"world {name}: act_latency {world.act_latency} is below its declared "
            f"min_act_latency {world.min_act_latency}"
        )
