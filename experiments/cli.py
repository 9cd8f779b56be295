"""``mpades experiment plan|run|report``: the command-line face of the harness.

Registered through the ``mpades.commands`` entry point
(``experiment = "experiments.cli:register"``).  A study is a TOML file or
the name of a bundled study (``bench_example``).  Results go to
``runs/<study>/results.sqlite`` and reports to ``runs/<study>/report``
(``report-quick`` for ``--quick``) unless ``--db`` / ``--out`` say otherwise.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from mpades.cli import UserError


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``experiment`` and its actions to the ``mpades`` command line."""
    p = sub.add_parser("experiment", help="declarative, seeded, resumable experiment sweeps")
    actions = p.add_subparsers(dest="experiment_cmd", metavar="ACTION", parser_class=type(p))
    actions.required = True

    a = actions.add_parser("plan", help="validate a study and list its runs")
    _study_args(a)
    a.add_argument("--json", action="store_true", help="print the plan as JSON")
    a.set_defaults(func=cmd_plan)

    a = actions.add_parser("run", help="run the study's missing runs, recording each one")
    _study_args(a)
    a.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="local process pool (default) or Ray tasks")
    a.add_argument("--workers", type=int, help="parallel runs (default: CPUs)")
    a.add_argument("--db", help="results database (default runs/<study>/results.sqlite)")
    a.add_argument("--ray-address", help="connect to this Ray cluster (default: start one)")
    a.add_argument("--timeout", type=float, help="wall-clock limit of one run, seconds")
    a.add_argument("--skip-failed", action="store_true",
                   help="do not retry runs recorded as failed")
    a.add_argument("--no-progress", action="store_true", help="no progress bar")
    a.add_argument("--json", action="store_true", help="print the outcome as JSON")
    a.set_defaults(func=cmd_run)

    a = actions.add_parser("report", help="tables, plots and claim verdicts from the results")
    _study_args(a)
    a.add_argument("--db", help="results database (default runs/<study>/results.sqlite)")
    a.add_argument("--out", help="report directory (default runs/<study>/report)")
    a.add_argument("--json", action="store_true", help="print the claim verdicts as JSON")
    a.add_argument("--check", action="store_true",
                   help="exit 0 if every claim is reproduced, 1 if one is not reproduced, "
                        "3 if none fails but one is inconclusive (e.g. no data)")
    a.set_defaults(func=cmd_report)


def _study_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("study", help="study file (TOML) or the name of a bundled study")
    p.add_argument("--quick", action="store_true", help="the study's small [quick] variant")
    p.add_argument("--seeds", type=int, metavar="N",
                   help="run seeds 0..N-1 instead of the study's (give the same to report)")
    p.add_argument("--set", action="append", default=[], metavar="PATH=VALUE",
                   help="override a value of the base config, e.g. world.half_time=50 (a TOML "
                   "value; give the same to report)")


def _rescaled(study: Any, args: argparse.Namespace) -> Any:
    """``study`` with ``--seeds`` and ``--set`` applied (run keys follow the configs)."""
    import tomllib

    from experiments.overrides import OverrideError, apply_overrides

    update: dict[str, Any] = {}
    if getattr(args, "seeds", None) is not None:
        if args.seeds < 1:
            raise UserError(f"--seeds must be >= 1, got {args.seeds}")
        update["seeds"] = args.seeds
    sets: dict[str, Any] = {}
    for item in getattr(args, "set", None) or []:
        path, eq, text = item.partition("=")
        if not eq or not path.strip():
            raise UserError(f"--set {item!r}: expected PATH=VALUE")
        try:
            sets[path.strip()] = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError:
            sets[path.strip()] = text  # a bare word is a string
    if sets:
        try:
            update["base"] = apply_overrides(study.base, sets)
        except OverrideError as exc:
            raise UserError(f"--set: {exc}") from None
    return study.model_copy(update=update) if update else study


#: ``report --check`` exit code when no claim fails but one is inconclusive.
EXIT_INCONCLUSIVE = 3


def _plan(args: argparse.Namespace, quick: bool | None = None) -> Any:
    from experiments.plan import expand
    from experiments.study import StudyError, load_study, resolve_study_path
    from mpades.config import ConfigError

    source = str(resolve_study_path(args.study))
    try:
        return expand(_rescaled(load_study(source), args),
                      quick=args.quick if quick is None else quick, source=source)
    except (StudyError, ConfigError) as exc:
        raise UserError(str(exc)) from None


def _other_variant_hint(args: argparse.Namespace, plan: Any, store: Any) -> str | None:
    """A hint when the database holds runs of the other variant (quick or full) instead."""
    if plan.study.quick is None:
        return None
    other = _plan(args, quick=not plan.quick)
    mine = {r.run_key for r in plan.runs}
    n = len(store.rows(r.run_key for r in other.runs if r.run_key not in mine))
    if not n:
        return None
    flag = "drop --quick" if plan.quick else "add --quick"
    variant = "full study" if other.quick is False else "--quick variant"
    return (f"hint: the database holds {n} runs of the {variant} of {plan.study.name}; "
            f"{flag} to report on them")


def _default_dir(plan: Any) -> Path:
    return Path("runs") / plan.study.name


def cmd_plan(args: argparse.Namespace) -> int:
    plan = _plan(args)
    if args.json:
        print(json.dumps(plan.to_json(), indent=2, sort_keys=True))
        return 0
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    console = Console()
    console.print(f"study [bold]{plan.study.name}[/bold]{' (quick)' if plan.quick else ''}: "
                  f"{len(plan.conditions)} conditions x {len(plan.seeds)} seeds = "
                  f"{len(plan.runs)} runs")
    table = Table("condition", "overrides")
    for cond in plan.conditions:
        table.add_row(escape(cond.name),
                      escape(", ".join(f"{k} = {v!r}" for k, v in cond.overrides.items())))
    console.print(table)
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from experiments.pool import PoolError
    from experiments.ray_backend import RayUnavailable
    from experiments.store import StoreError
    from experiments.sweep import MetricNamesError, run_sweep

    if args.workers is not None and args.workers < 1:
        raise UserError(f"--workers must be >= 1, got {args.workers}")
    if args.timeout is not None and args.timeout <= 0:
        raise UserError(f"--timeout must be > 0 seconds, got {args.timeout}")
    if args.ray_address and args.backend != "ray":
        raise UserError("--ray-address needs --backend ray")
    plan = _plan(args)
    db = args.db or str(_default_dir(plan) / "results.sqlite")
    try:
        outcome = run_sweep(plan, db, backend=args.backend, workers=args.workers,
                            ray_address=args.ray_address, timeout_s=args.timeout,
                            retry_failed=not args.skip_failed,
                            progress=not args.no_progress and not args.json)
    except (StoreError, RayUnavailable, PoolError, MetricNamesError) as exc:
        raise UserError(str(exc)) from None
    if args.json:
        print(json.dumps(outcome.to_json(), indent=2, sort_keys=True))
    else:
        print(f"{plan.study.name}: {outcome.planned} runs: {outcome.skipped} already recorded, "
              f"{outcome.done} done now, {outcome.failed} failed now -> {db}")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from experiments.store import StoreError, open_existing

    plan = _plan(args)
    db = args.db or str(_default_dir(plan) / "results.sqlite")
    out = args.out or str(_default_dir(plan) / ("report-quick" if plan.quick else "report"))
    hint = None
    try:
        with open_existing(db) as store:
            rows = store.rows(r.run_key for r in plan.runs)
            if len(rows) < len(plan.runs):
                hint = _other_variant_hint(args, plan, store)
    except StoreError as exc:
        raise UserError(str(exc)) from None
    from experiments.report import build_report, write_report  # SciPy, Matplotlib: only now

    report = build_report(plan, rows)
    md = write_report(report, out, db)
    if args.json:
        print(json.dumps({"claims": report.claims_json(), "runs": report.counts,
                          "report": str(md), "hint": hint}, indent=2, sort_keys=True))
    else:
        n = report.counts
        print(f"{plan.study.name}: {n['done']} done, {n['failed']} failed, "
              f"{n['missing']} missing of {n['planned']} runs -> {md}")
        for c in report.claims:
            verdict = "NOT reproduced" if c.verdict == "not reproduced" else c.label
            value = "–" if c.value is None else f"{c.value:.4g}"
            print(f"  {c.spec.id}: {verdict}  ({c.statistic} = {value}, "
                  f"threshold {c.threshold:g})" + (f"  {c.note}" if c.note else ""))
    if n_missing := report.counts["missing"]:
        print(f"note: {n_missing} planned runs are not in {db} yet", file=sys.stderr)
    if hint:
        print(hint, file=sys.stderr)
    if args.check:
        verdicts = {c.verdict for c in report.claims}
        if "not reproduced" in verdicts:
            return 1
        if "inconclusive" in verdicts:
            return EXIT_INCONCLUSIVE
    return 0
