"""Running a configured simulation and writing its results.

:func:`build` turns a validated :class:`~mpades.config.RunConfig` into an
:class:`~mpades.engine.Engine`; :func:`run` runs it and returns the summary
(the content of ``summary.json``); with an output directory it writes
``summary.json`` and, if the config asks for it, ``trace.jsonl``.  All
validation happens before anything is written, and files are written into a
private staging folder and moved into place (see :class:`_Staging`).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mpades
from mpades.canonical import Recorder, to_json
from mpades.config import (
    ConfigError,
    RunConfig,
    ThinkSpec,
    agent_params,
    resolve_agent_type,
    resolve_world,
)
from mpades.engine import AgentEntry, Engine
from mpades.hosts import Host, HostOptions
from mpades.think import DeclaredClock, MeasuredClock, ReplayClock, ThinkClock
from mpades.trace import TRACE_FILE, TraceError, TraceWriter, read_think_records, resolve_trace_path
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
            params = (dict(spec.params) if agent_cls is None
                      else agent_params(agent_cls, spec.params, where))
            think = spec.think or config.think
            for name in spec.names():
                agent = None
                if host == "inprocess":
                    if agent_cls is None:
                        raise ConfigError(f"{where}.command: a command agent needs host = "
                                          "'subprocess'")
                    try:
                        agent = agent_cls(**params)
                    except (TypeError, ValueError) as exc:  # bad or unknown params
                        raise ConfigError(f"{where}.params: {exc}") from None
                group = spec.group
                if host != "inprocess" and group is None and not spec.command:
                    group = f"worker-{dealt % config.hosts.workers}"
                    dealt += 1
                clock = _clock(think, name, world.tick_seconds, where, replays)
                entries.append(AgentEntry(
                    name, agent, clock, spec.role or spec.name, params, spec.pending,
                    host=host, group=group,
                    agent_class=(f"{agent_cls.__module__}:{agent_cls.__qualname__}"
                                 if agent_cls is not None else None),
                    command=list(spec.command) if spec.command else None,
                ))
        except ConfigError as exc:
            raise ConfigError(f"config error: {source}: {exc}", exc.errors) from None
    return Prepared(config, world, entries)


_INTERRUPTS = {signal.SIGINT, signal.SIGTERM}


class _TraceRecorder(Recorder):
    """A recorder whose flushes an interrupt cannot split.

    Ctrl-C or SIGTERM raise in the main thread between any two bytecodes; one
    arriving inside a flush would leave the digest, the trace file and the
    buffer disagreeing.  Here the signals wait (blocked) until the flush is
    done, and ``lines`` counts what was flushed, for the footer.
    """

    def __init__(self) -> None:
        super().__init__()
        self.lines = 0

    def flush(self) -> None:
        if not self.buffer:
            return
        old = signal.pthread_sigmask(signal.SIG_BLOCK, _INTERRUPTS)
        try:
            self.lines += len(self.buffer)
            super().flush()
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)


class _Staging:
    """A private folder beside ``out`` that a run writes into; its files are moved
    into ``out`` when the run ends, so a run stopped by a config error leaves the
    previous run's files untouched, and no file is ever written through a
    symlink planted in ``out``."""

    def __init__(self, out: Path) -> None:
        self.out = out
        out.parent.mkdir(parents=True, exist_ok=True)
        # mkdtemp makes a new folder only this user can enter: nothing in it can be
        # a symlink someone else planted.
        self.path = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".partial",
                                          dir=out.parent))

    def commit(self) -> None:
        """Move every file written into place in ``out`` (replacing, never following,
        what is there), then remove the staging folder."""
        self.out.mkdir(parents=True, exist_ok=True)
        for src in sorted(self.path.rglob("*")):
            if src.is_dir():
                continue
            dest = self.out / src.relative_to(self.path)
            dest.parent.mkdir(parents=True, exist_ok=True)
            os.replace(src, dest)
        self.discard()

    def discard(self) -> None:
        """Remove the staging folder and whatever is in it."""
        shutil.rmtree(self.path, ignore_errors=True)


def _write_json(path: Path, data: Any) -> None:
    with path.open("x", encoding="utf-8") as f:  # a fresh name in the staging folder
        f.write(json.dumps(data, indent=2) + "\n")


def _replay_sources(config: RunConfig) -> list[tuple[str, Path]]:
    specs = [("think", config.think)] + [(f"agents[{i}].think", a.think)
                                          for i, a in enumerate(config.agents) if a.think]
    return [(where, resolve_trace_path(spec.trace)) for where, spec in specs
            if spec is not None and spec.mode == "replay" and spec.trace]


def _refuse_replay_source(config: RunConfig, out: Path, source: str) -> None:
    """A replay must not write into the folder of the trace it replays: the
    measured think times in that trace cannot be measured again."""
    target = out.resolve()
    for where, trace in _replay_sources(config):
        if trace.resolve().parent == target:
            raise ConfigError(
                f"config error: {source}: {where}.trace: the replayed trace {trace} is in the "
                f"output folder {out}; write the replay elsewhere (--out)")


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
    hosts: dict[str, Host] | None = None,
    prepare: Callable[[WorldModel], None] | None = None,
) -> dict[str, Any]:
    """Run ``config``; return the summary and write it (and the trace) to ``out_dir``.

    Every check of the config -- including the world's own in ``setup`` --
    happens before anything in ``out_dir`` is touched.  The run writes into a
    private folder beside ``out_dir``; its files replace the old ones when it
    ends.  If the world or the engine raises mid-run (or the run is
    interrupted), the trace so far with its footer and a summary with
    ``status = "error"`` are still written, then the exception propagates.

    ``hosts`` are hosts the program provides (see :class:`~mpades.engine.Engine`);
    ``prepare`` is called with the built world before anything is set up, so
    such a program can wire its own parts to the world.
    """
    out = Path(out_dir) if out_dir is not None else None
    if out is not None:
        if out.exists() and not out.is_dir():
            raise ConfigError(f"config error: {source}: the output folder {out} is a file")
        _refuse_replay_source(config, out, source)
    prepared = build(config, source)
    want_trace = config.trace and out is not None
    recorder = _TraceRecorder() if (digest or want_trace) else None
    h = config.hosts
    options = HostOptions(think_budget_s=h.think_budget_s, max_message_bytes=h.max_message_bytes,
                          startup_timeout_s=h.startup_timeout_s, ray_address=h.ray_address)
    try:
        engine = Engine(prepared.world, prepared.agents, end_time=config.end_time,
                        seed=config.seed, recorder=recorder, host_options=options,
                        realtime=config.realtime, hosts=hosts)
    except ValueError as exc:  # a world declaring impossible latencies
        raise ConfigError(f"config error: {source}: domain {config.domain!r}: {exc}") from None
    try:
        stage = _Staging(out) if out is not None else None
    except OSError as exc:
        raise ConfigError(f"config error: {source}: cannot write to {out}: {exc.strerror}"
                          ) from None
    try:
        if stage is not None:
            prepared.world.output_dir = stage.path
        if prepare is not None:
            prepare(prepared.world)
        engine.setup()  # hosts, agents, then the world's own checks
    except BaseException:
        try:
            engine.close()
        finally:
            if stage is not None:
                stage.discard()
        raise
    try:
        return _run_set_up(config, prepared, engine, recorder, stage, want_trace)
    except BaseException:
        if stage is not None:
            stage.discard()
        raise


def _run_set_up(config: RunConfig, prepared: Prepared, engine: Engine,
                recorder: _TraceRecorder | None, stage: _Staging | None,
                want_trace: bool) -> dict[str, Any]:
    writer = None
    if want_trace:
        assert stage is not None and recorder is not None
        writer = TraceWriter((stage.path / TRACE_FILE).open("xb"), {
            "mpades": mpades.__version__,
            "config": config.model_dump(mode="json"),
            "seed": config.seed,
            "tick_seconds": prepared.world.tick_seconds,
            "agents": [a.name for a in prepared.agents],
        })
        recorder.attach(writer.out)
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
        summary.update(status="error", error=f"{type(exc).__name__}: {exc}".splitlines()[0],
                       events=engine.events, sim_time=engine.now)
        if not isinstance(exc, (KeyboardInterrupt, SystemExit)):
            summary.update(error_at=user_frame(exc), traceback=short_traceback(exc))
        if writer is not None:
            assert recorder is not None
            digest = recorder.hexdigest()
            writer.footer({"status": "error", "error": summary["error"], "digest": digest,
                           "events": recorder.lines, "sim_time": engine.now})
        if stage is not None:
            _write_json(stage.path / SUMMARY_FILE, summary)
            stage.commit()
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
        agent_metrics=engine.agent_metrics(),
    )
    scales = {a.name: a.clock.cpu_scale for a in prepared.agents if a.clock.mode == "measured"}
    summary["notes"] = run_notes(summary, scales)
    if writer is not None:
        writer.footer({k: summary[k] for k in (
            "status", "digest", "events", "sim_time", "stopped_by", "metrics", "think", "lost",
            "agent_metrics", "notes")})
    if stage is not None:
        _write_json(stage.path / SUMMARY_FILE, summary)
        stage.commit()
    return summary
