"""Producing observation data: running behaviour agents and keeping what a coach sees.

:func:`collect_observations` runs the maze's behaviour agents in a given
maze, in-process through the kernel's engine, and returns the observation
log (states over time, no actions).  :func:`observe_config` runs a whole run
config and writes its log to a file.  Both are deterministic in their seed.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from domains.maze.obslog import ObservationLog
from domains.maze.world import RULES_KEYS, MazeWorld
from mpades.config import RunConfig, parse_config
from mpades.engine import AgentEntry, Engine
from mpades.runner import run
from mpades.think import DeclaredClock


def collect_observations(
    layout_text: str,
    rules: Mapping[str, Any],
    agents: Sequence[str],
    episodes: int,
    seed: int,
    *,
    per_type: int = 1,
    think_ticks: int = 1,
) -> ObservationLog:
    """Run ``per_type`` of each behaviour agent type in ``agents`` for ``episodes`` episodes.

    ``layout_text`` is the maze and ``rules`` the world's rules (the keys a
    coach is told, e.g. ``slip`` and ``phase_steps``; others are refused).
    Agents are named ``<type>-<i>`` with role ``<type>``.
    """
    unknown = [a for a in agents if a not in MazeWorld.agent_types]
    if unknown:
        known = ", ".join(sorted(MazeWorld.agent_types))
        raise ValueError(f"unknown behaviour agent {unknown[0]!r} (the maze offers: {known})")
    if episodes < 1 or per_type < 1:
        raise ValueError(f"episodes and per_type must be >= 1, got {episodes} and {per_type}")
    extra = sorted(set(rules) - set(RULES_KEYS))
    if extra:
        raise ValueError(f"unknown world rule {extra[0]!r} (known: {', '.join(RULES_KEYS)})")
    params = {**dict(rules), "layout_text": layout_text, "episodes": int(episodes),
              "keep_observations": True, "observation_log": None, "observe_roles": None}
    world = MazeWorld(**params)
    entries = []
    for kind in agents:
        cls = MazeWorld.agent_types[kind]
        assert isinstance(cls, type)
        for i in range(per_type):
            entries.append(AgentEntry(f"{kind}-{i}", cls(), DeclaredClock(think_ticks), role=kind))
    p = world.params
    # Every episode ends by max_steps; the bound is never what stops the run.
    end = (episodes + 1) * (p.max_steps + 2) * p.step_ticks
    Engine(world, entries, end_time=end, seed=int(seed)).run()
    return world.observations()


def observe_config(config: RunConfig, out: str | Path, *, source: str = "<config>",
                   roles: Sequence[str] | None = None) -> dict[str, Any]:
    """Run ``config`` with its observation log written to ``out``; returns the summary."""
    data = config.model_dump(exclude_unset=True)
    world = {**data.get("world", {}), "observation_log": str(Path(out).absolute())}
    if roles is not None:
        world["observe_roles"] = list(roles)
    data["world"] = world
    return run(parse_config(data, source), None, source=source)
