"""The kernel's own sub-commands: ``run``, ``domains``, ``bench``, ``profile``, ``trace``."""

from __future__ import annotations

import argparse
import json
import sys
import traceback
from pathlib import Path
from typing import Any

from mpades.cli import UserError
from mpades.tracebacks import user_frame


def register(sub: argparse._SubParsersAction) -> None:
    """Add the kernel's sub-commands to ``sub``."""
    p = sub.add_parser("run", help="run a simulation from a TOML config")
    p.add_argument("config", help="run config (TOML)")
    p.add_argument("--seed", type=int, help="root seed (overrides the config)")
    p.add_argument("--out", help="output directory (default runs/<config name>)")
    p.add_argument("--trace", action="store_true", default=None, help="write trace.jsonl")
    p.add_argument("--end-time", type=int, help="end time in ticks (overrides the config)")
    p.add_argument("--realtime", type=float, metavar="FACTOR",
                   help="pace simulated time to the wall clock times FACTOR (overrides the "
                        "config; 0: as fast as possible)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--debug", action="store_true",
                   help="on a failure, print the full traceback (kernel frames too)")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("domains", help="list installed domains")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_domains)

    p = sub.add_parser("bench", help="kernel benchmarks")
    bsub = p.add_subparsers(dest="bench", metavar="BENCH", parser_class=type(p))
    bsub.required = True
    k = bsub.add_parser("kernel", help="the sense-think-act workload of the benchmark world")
    k.add_argument("--agents", type=int, default=100)
    k.add_argument("--ticks", type=int, default=100_000)
    k.add_argument("--no-digest", action="store_true", help="do not digest the events")
    k.add_argument("--json", action="store_true")
    k.set_defaults(func=cmd_bench_kernel)
    b = bsub.add_parser("parallel", help="a CPU-heavy population: serial vs agent processes")
    b.add_argument("--agents", type=int, default=8)
    b.add_argument("--think-ms", type=float, default=20.0, help="CPU burnt per think cycle")
    b.add_argument("--workers", type=int, default=2, help="agent processes")
    b.add_argument("--periods", type=int, default=25, help="sensing periods to run")
    b.add_argument("--json", action="store_true")
    b.set_defaults(func=cmd_bench_parallel)
    _register_bench_plugins(bsub)

    p = sub.add_parser("profile", help="think-time profile of a finished run")
    p.add_argument("run_dir", help="a run's output directory (or its summary.json)")
    p.add_argument("--json", action="store_true")
    p.add_argument("--plot", metavar="FILE.png",
                   help="write think-time histograms, one panel per agent")
    p.add_argument("--log", action="store_true", help="with --plot: counts on a log axis")
    p.set_defaults(func=cmd_profile)

    p = sub.add_parser("check", help="conformance check of a domain (the world's contract)")
    p.add_argument("domain", help="a domain name from `mpades domains`, or module:Class")
    p.add_argument("--agents", default="2",
                   help="how many random agents, or their names, each NAME or NAME:ROLE "
                        "(comma-separated)")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                   help="a world parameter (VALUE in TOML syntax; repeatable)")
    p.add_argument("--end-time", type=int, default=500, help="ticks per checking run")
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("trace", help="inspect traces")
    tsub = p.add_subparsers(dest="trace_cmd", metavar="ACTION", parser_class=type(p))
    tsub.required = True
    v = tsub.add_parser("verify", help="rehash a trace's events and compare with its footer")
    v.add_argument("path", help="trace.jsonl or a run directory")
    v.set_defaults(func=cmd_trace_verify)


def _print_json(data: Any) -> None:
    print(json.dumps(data, indent=2, sort_keys=True))


def cmd_run(args: argparse.Namespace) -> int:
    from mpades.config import ConfigError, load_config, parse_config
    from mpades.hosts import HostError
    from mpades.profile_view import render_think_table
    from mpades.runner import run
    from mpades.think import ReplayError

    if args.seed is not None and args.seed < 0:
        raise UserError(f"--seed must be >= 0, got {args.seed}")
    if args.end_time is not None and args.end_time < 0:
        raise UserError(f"--end-time must be >= 0, got {args.end_time}")
    out = Path(args.out) if args.out else Path("runs") / Path(args.config).stem
    try:
        config = load_config(args.config)
        overrides: dict[str, Any] = {}
        if args.seed is not None:
            overrides["seed"] = args.seed
        if args.end_time is not None:
            overrides["end_time"] = args.end_time
        if args.trace:
            overrides["trace"] = True
        if args.realtime is not None:
            overrides["realtime"] = args.realtime
        if overrides:
            config = parse_config({**config.model_dump(exclude_unset=True), **overrides},
                                  args.config)
        summary = run(config, out, source=args.config)
    except ConfigError as exc:
        if args.json:  # every error, machine-readable, on stdout; the lines on stderr
            _print_json({"status": "config error", "error": str(exc), "errors": exc.errors})
        raise UserError(str(exc)) from None
    except (ReplayError, HostError) as exc:
        raise UserError(str(exc)) from None
    except Exception as exc:  # a bug in a world or agent: show it, keep what was written
        if args.debug:
            traceback.print_exc()
        print(f"mpades run: failed: {type(exc).__name__}: {exc}"[:2000], file=sys.stderr)
        at = user_frame(exc)
        if at:
            print(f"  at {at}", file=sys.stderr)
        hint = "" if args.debug else "; --debug shows the full traceback"
        if (out / "summary.json").exists():
            print(f"  summary and trace so far in {out}{hint}", file=sys.stderr)
        return 1
    for line in summary["notes"]:
        print(line, file=sys.stderr)
    if args.json:
        _print_json(summary)
        return 0
    print(f"run      {args.config}  seed {summary['seed']}  -> {out}")
    print(f"digest   {summary['digest']}")
    print(f"events   {summary['events']}  sim_time {summary['sim_time']} ticks "
          f"({summary['sim_time'] * summary['tick_seconds']:.2f} s simulated)  "
          f"wall {summary['wall_s']:.3f} s  stopped by {summary['stopped_by']}")
    print(f"metrics  {json.dumps(_abbreviated(summary['metrics']), sort_keys=True)}")
    reported = {a: m for a, m in summary["agent_metrics"].items() if m}
    if reported:
        print(f"agents   {json.dumps(_abbreviated(reported), sort_keys=True)}")
    if summary["lost"]:
        for agent, reason in summary["lost"].items():
            print(f"lost     {agent}: {reason}")
            tb = summary["think"][agent].get("traceback")
            if tb:
                print("         " + tb.replace("\n", "\n         "))
    render_think_table(summary)
    return 0


def _abbreviated(data: Any, limit: int = 8) -> Any:
    """Metrics for the terminal: long series shown as their length and mean."""
    if isinstance(data, dict):
        return {k: _abbreviated(v, limit) for k, v in data.items()}
    if isinstance(data, list) and len(data) > limit:
        nums = [x for x in data if isinstance(x, (int, float)) and not isinstance(x, bool)]
        mean = f", mean {sum(nums) / len(nums):.4g}" if len(nums) == len(data) else ""
        return f"[{len(data)} values{mean}]"
    return data


def cmd_domains(args: argparse.Namespace) -> int:
    from mpades.plugins import PluginError, domain_entry_points, load_domain

    rows = []
    for name, ep in domain_entry_points().items():
        try:
            cls = load_domain(name)
            doc = (cls.__doc__ or "").strip().splitlines()
            rows.append({"name": name, "target": ep.value, "summary": doc[0] if doc else "",
                         "tick_seconds": cls.tick_seconds})
        except PluginError as exc:
            rows.append({"name": name, "target": ep.value, "error": str(exc)})
    if args.json:
        _print_json(rows)
        return 0
    for r in rows:
        info = r.get("summary") or f"BROKEN: {r.get('error')}"
        print(f"{r['name']:<16} {r['target']:<40} {info}")
    return 0


def _register_bench_plugins(bsub: argparse._SubParsersAction) -> None:
    """Benchmarks contributed by installed packages (entry-point group ``mpades.benches``)."""
    from mpades.plugins import bench_entry_points

    for name, ep in bench_entry_points().items():
        try:
            ep.load()(bsub)
        except Exception as exc:  # a broken plugin must not take the kernel's benches down
            print(f"mpades: warning: bench plugin {name!r} failed to load: {exc}", file=sys.stderr)


def cmd_bench_kernel(args: argparse.Namespace) -> int:
    from mpades.bench import bench_kernel

    if args.agents < 1 or args.ticks < 1:
        raise UserError("--agents and --ticks must be >= 1")
    _print_bench(bench_kernel(args.agents, args.ticks, digest=not args.no_digest), args.json)
    return 0


def cmd_bench_parallel(args: argparse.Namespace) -> int:
    from mpades.bench import bench_parallel

    if min(args.agents, args.workers, args.periods) < 1 or args.think_ms < 0:
        raise UserError("--agents, --workers and --periods must be >= 1, --think-ms >= 0")
    _print_bench(bench_parallel(args.agents, args.think_ms, args.workers, args.periods),
                 args.json)
    return 0


def _print_bench(result: dict[str, Any], as_json: bool) -> None:
    """A benchmark's figures: one JSON line, or a ``name  value`` row each."""
    if as_json:
        print(json.dumps(result, sort_keys=True))
        return
    width = max(map(len, result)) + 2
    for k, v in result.items():
        print(f"{k:<{width}}{v}")


def _load_summary(path: str) -> dict[str, Any]:
    from mpades.canonical import JSONTextError, decode_json
    from mpades.profile_view import summary_problem

    p = Path(path)
    if p.is_dir():
        p = p / "summary.json"
    try:
        data = decode_json(p.read_bytes().decode("utf-8"))
    except OSError as exc:
        raise UserError(f"{p}: cannot read: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise UserError(f"{p}: not UTF-8 text (at byte {exc.start})") from None
    except JSONTextError as exc:
        if exc.nested:
            raise UserError(f"{p}: not an mpades run summary ({exc})") from None
        at = "" if exc.line is None else f" at line {exc.line}"
        raise UserError(f"{p}: {exc}{at}") from None
    if isinstance(data, dict) and data.get("status") == "error" and "think" not in data:
        raise RunFailed(f"FAILED run {str(data.get('error'))[:300]}; {data.get('events', 0)} "
                        f"events to t={data.get('sim_time', 0)}, no think-time profile ({p})")
    problem = summary_problem(data)
    if problem is not None:
        raise UserError(f"{p}: {problem}")
    return data


class RunFailed(Exception):
    """The run asked about failed: it has no results to show (exit code 1)."""


def cmd_profile(args: argparse.Namespace) -> int:
    from mpades.profile_view import plot_histograms, profile_rows, render_think_table

    try:
        summary = _load_summary(args.run_dir)
    except RunFailed as exc:
        print(exc, file=sys.stderr)
        return 1
    if args.plot:
        try:
            plot_histograms(summary, args.plot, log=args.log)
        except (OSError, ValueError) as exc:  # an unwritable path or an unknown extension
            raise UserError(f"--plot {args.plot}: {exc}") from None
    if args.json:
        _print_json(profile_rows(summary))
    else:
        render_think_table(summary)
        if args.plot:
            print(f"histogram written to {args.plot}")
    return 0


def _toml_value(text: str) -> Any:
    import tomllib

    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text  # a bare word: a string


def cmd_check(args: argparse.Namespace) -> int:
    from mpades.config import ConfigError, RunConfig, resolve_world
    from mpades.testing import GUIDE, run_checks

    params: dict[str, Any] = {}
    for item in args.param:
        key, eq, value = item.partition("=")
        if not eq or not key.strip():
            raise UserError(f"--param needs KEY=VALUE, got {item!r}")
        params[key.strip()] = _toml_value(value.strip())
    agents: int | list[tuple[str, str]]
    if args.agents.isdigit():
        agents = int(args.agents)
        if agents < 1:
            raise UserError("--agents must be >= 1")
    else:
        agents = []
        for item in filter(None, (a.strip() for a in args.agents.split(","))):
            name, _, role = item.partition(":")
            agents.append((name, role or name))
    if args.end_time < 1 or args.seed < 0:
        raise UserError("--end-time must be >= 1 and --seed >= 0")
    config = RunConfig.model_construct(domain=args.domain, world=params)
    try:
        world_cls, params = resolve_world(config, "check")
    except ConfigError as exc:
        raise UserError(str(exc)) from None
    try:
        report = run_checks(world_cls, params, agents=agents, end_time=args.end_time,
                            seed=args.seed)
    except (TypeError, ValueError) as exc:  # the world could not be built from the params
        raise UserError(f"{args.domain}: cannot build the world: {exc}") from None
    n = agents if isinstance(agents, int) else len(agents)
    print(f"check {report.world} ({args.domain}): {n} random agents, {args.end_time} ticks, "
          f"seed {args.seed}, twice")
    for line in report.lines():
        print(line)
    errors, warns = len(report.errors), len(report.warnings)
    verdict = "FAILED" if errors else "OK"
    print(f"{verdict}: {errors} broken rule(s), {warns} warning(s)"
          + (f"; see {GUIDE}" if errors or warns else ""))
    return 1 if errors else 0


def cmd_trace_verify(args: argparse.Namespace) -> int:
    from mpades.trace import TraceError, verify_trace

    try:
        info = verify_trace(args.path)
    except TraceError as exc:
        raise UserError(str(exc)) from None
    problem = info.problem()
    if problem is None:
        print(f"OK {info.events} events, digest {info.digest}")
    elif problem.startswith("incomplete"):
        print(f"INCOMPLETE {info.events} events, no footer (digest so far {info.digest})",
              file=sys.stderr)
    elif problem.startswith("failed"):
        print(f"FAILED run {info.footer.get('error') if info.footer else ''}; {info.events} "
              f"events recorded (digest {info.digest})", file=sys.stderr)
    else:
        print(f"CORRUPT {problem.removeprefix('corrupt: ')}", file=sys.stderr)
    return 0 if problem is None else 1
