"""Running a configured simulation and writing its results.

:func:`build` turns a validated :class:`~mpades.config.RunConfig` into an
:class:`~mpades.engine.Engine`; :func:`run` runs it and returns the summary
(the content of ``summary.json``); with an output directory it writes
``summary.json`` and, if the config asks for it, ``trace.jsonl``.  All
validation happens before anything is written.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mpades
from mpades.canonical import Recorder, to_json
from mpades.config import ConfigError, RunConfig, ThinkSpec, resolve_agent_type, resolve_world
from mpades.engine import AgentEntry, Engine
from mpades.hosts import HostOptions
from mpades.think import DeclaredClock, MeasuredClock, ReplayClock, ThinkClock
from mpades.trace import (
    TRACE_FILE,
    TraceError,
    read_think_records,
    resolve_trace_path,
    write_footer,
    write_header,
)
from mpades.tracebacks import short_traceback, user_frame
from mpades.world import WorldModel

SUMMARY_FILE = "summary.json"


@dataclass
class Prepared:
    """A world and its agents, built from a config but not yet set up."""

    config: RunConfig
    world: WorldModel
    agents: list[AgentEntry]


def _clock(spec: ThinkSpec, agent: str, tick_seconds: float, where: str,
           replays: dict[str, Any]) -> ThinkClock:
    if spec.mode == "declared":
        return DeclaredClock(spec.ticks)
    if spec.mode == "measured":
        return MeasuredClock(tick_seconds, spec.cpu_scale)
    path = resolve_trace_path(spec.trace or "")
    if path not in replays:
        try:
            replays[path] = read_think_records(path)
        except TraceError as exc:
            raise ConfigError(f"{where}.think.trace: {exc}") from None
    records = replays[path]
    if agent not in records:
        raise ConfigError(f"{where}.think.trace: {path} has no think cycles of agent {agent!r}")
    return ReplayClock(agent, records[agent])


def build(config: RunConfig, source: str = "<config>") -> Prepared:
    """Build the world and agents of ``config``; raises :class:`ConfigError`."""
    world_cls, params = resolve_world(config, source)
    try:
        world = world_cls(**params)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"config error: {source}: world: {exc}") from None
    entries: list[AgentEntry] = []
    replays: dict[Any, Any] = {}
    dealt = 0  # agents dealt round-robin to the [hosts] workers
    for i, spec in enumerate(config.agents):
        where = f"agents[{i}]"
        try:
            host = spec.host or config.hosts.kind
            agent_cls = None if spec.command else resolve_agent_type(world_cls, spec, where)
            think = spec.think or config.think
            for name in spec.names():
                agent = None
                if host == "inprocess":
                    if agent_cls is None:
                        raise ConfigError(f"{where}.command: a command agent needs host = "
                                          "'subprocess'")
                    try:
                        agent = agent_cls(**spec.params)
                    except (TypeError, ValueError) as exc:  # bad or unknown params
                        raise ConfigError(f"{where}.params: {exc}") from None
                group = spec.group
                if host != "inprocess" and group is None and not spec.command:
                    group = f"worker-{dealt % config.hosts.workers}"
                    dealt += 1
                clock = _clock(think, name, world.tick_seconds, where, replays)
                entries.append(AgentEntry(
                    name, agent, clock, spec.role or spec.name, spec.params, spec.pending,
                    host=host, group=group,
                    agent_class=(f"{agent_cls.__module__}:{agent_cls.__qualname__}"
                                 if agent_cls is not None else None),
                    command=list(spec.command) if spec.command else None,
                ))
        except ConfigError as exc:
            raise ConfigError(f"config error: {source}: {exc}") from None
    return Prepared(config, world, entries)


def _atomic_write_json(path: Path, data: Any) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    os.replace(tmp, path)


#: A measured agent whose cycles mostly round to one tick gets a note in the summary.
SUB_TICK_SHARE = 0.5


def run_notes(summary: dict[str, Any], cpu_scales: dict[str, float]) -> list[str]:
    """Warnings and notes about a finished run, one line each, for the summary and the CLI.

    Agents whose every action was rejected (count and first reason), agents
    whose ``think`` returned a value (actions go through ``ctx.act``), and
    measured agents whose think time is below one tick in most cycles (it is
    then counted as one tick whatever it was: see docs/think-time.md).
    """
    tick = summary["tick_seconds"]
    out = []
    for name, st in summary["think"].items():
        if st["rejected"]:
            first = st["first_reject"]
            share = ("all " if st["rejected"] == st["actions"] else "") + str(st["rejected"])
            out.append(f"warning: agent {name!r}: {share} of {st['actions']} actions rejected; "
                       f"first at t={first['t']}: {first['reason']}")
        if st["think_returned"]:
            out.append(f"warning: agent {name!r}: think() returned a {st['think_returned']}; "
                       "the return value is ignored: send actions with ctx.act(action)")
        cycles = st["cycles"]
        if st["mode"] == "measured" and cycles:
            hist = st["histogram"]
            short = hist.get("0", 0) + hist.get("1", 0)
            if short > SUB_TICK_SHARE * cycles:
                scale = cpu_scales.get(name, 1.0)
                mean_us = st["cpu_s"] / cycles * 1e6
                out.append(
                    f"note: agent {name!r}: measured think time is at most one tick in "
                    f"{100 * short / cycles:.0f} % of cycles (mean {mean_us:.3g} us CPU x "
                    f"cpu_scale {scale:g}, tick {tick * 1000:g} ms), so it barely varies; "
                    "raise cpu_scale or shorten tick_seconds (docs/think-time.md)")
    return out


def run(
    config: RunConfig,
    out_dir: str | Path | None = None,
    *,
    source: str = "<config>",
    digest: bool = True,
) -> dict[str, Any]:
    """Run ``config``; return the summary and write it (and the trace) to ``out_dir``.

    If the world or the engine raises mid-run, the trace so far and a summary
    with ``status = "error"`` are still written, then the exception propagates.
    """
    prepared = build(config, source)
    want_trace = config.trace and out_dir is not None
    recorder = Recorder() if (digest or want_trace) else None
    h = config.hosts
    options = HostOptions(think_budget_s=h.think_budget_s, max_message_bytes=h.max_message_bytes,
                          startup_timeout_s=h.startup_timeout_s, ray_address=h.ray_address)
    try:
        engine = Engine(prepared.world, prepared.agents, end_time=config.end_time,
                        seed=config.seed, recorder=recorder, host_options=options)
    except ValueError as exc:  # a world declaring impossible latencies
        raise ConfigError(f"config error: {source}: domain {config.domain!r}: {exc}") from None
    # Everything is validated: only now is anything written.
    out = Path(out_dir) if out_dir is not None else None
    trace_file = None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    if want_trace:
        assert out is not None and recorder is not None
        trace_file = (out / TRACE_FILE).open("w", encoding="utf-8")
        write_header(trace_file, {
            "mpades": mpades.__version__,
            "config": config.model_dump(mode="json"),
            "seed": config.seed,
            "tick_seconds": prepared.world.tick_seconds,
            "agents": [a.name for a in prepared.agents],
        })
        recorder.attach(trace_file)
    summary: dict[str, Any] = {"mpades": mpades.__version__, "domain": config.domain,
                               "seed": config.seed, "end_time": config.end_time}
    try:
        try:
            stats = engine.run()
        finally:
            engine.close()
        world_name = type(prepared.world).__name__
        metrics = to_json(prepared.world.metrics(), f"world {world_name}: metrics()")
    except BaseException as exc:
        summary.update(status="error", error=f"{type(exc).__name__}: {exc}",
                       events=engine.events, sim_time=engine.now)
        if not isinstance(exc, (KeyboardInterrupt, SystemExit)):
            summary.update(error_at=user_frame(exc), traceback=short_traceback(exc))
        if trace_file is not None:
            assert recorder is not None
            recorder.flush()
            write_footer(trace_file, {"status": "error", "error": summary["error"]})
            trace_file.close()
        if out is not None:
            _atomic_write_json(out / SUMMARY_FILE, summary)
        raise
    think = engine.think_stats()
    for st in think.values():
        st["share"] = st["total_ticks"] / stats.sim_time if stats.sim_time else 0.0
    summary.update(
        status="ok",
        digest=stats.digest,
        events=stats.events,
        sim_time=stats.sim_time,
        stopped_by=stats.stopped_by,
        wall_s=stats.wall_s,
        tick_seconds=prepared.world.tick_seconds,
        metrics=metrics,
        think=think,
        lost=stats.lost,
    )
    scales = {a.name: a.clock.cpu_scale for a in prepared.agents if a.clock.mode == "measured"}
    summary["notes"] = run_notes(summary, scales)
    if trace_file is not None:
        write_footer(trace_file, {k: summary[k] for k in (
            "status", "digest", "events", "sim_time", "stopped_by", "metrics", "think", "lost",
            "notes")})
        trace_file.close()
    if out is not None:
        _atomic_write_json(out / SUMMARY_FILE, summary)
    return summary
