"""Conformance checking for domain plugins, in the spirit of Gymnasium's env checker.

``check_world(MyWorld, params={...})`` builds the world, drives it with
random agents (valid sampled actions mixed with garbage, timers, idle
cycles) and reports every contract violation it finds.  Each check has a
name, a severity and a fix (:data:`CHECKS`); every message ends with the
fix and a pointer to ``docs/writing-a-domain.md``.

Errors (the world breaks its contract):

``missing-method``         a required method (``setup``, ``sense``, ``realize``) is not overridden
``latency``                declared latencies missing, negative, or under their minimum
``sense-before-setup``     ``sense`` answered before ``setup`` instead of raising
``parse-action-mutates``   ``parse_action`` changed the world's snapshot
``parse-action-error``     ``parse_action`` raised something other than ``ActionError``
``action-latency``         ``action_latency`` returned less than ``min_act_latency``
``schedule-past``          the world scheduled an event or sensation in the past
``schedule-invalid``       the world scheduled for an unknown agent or a non-int time
``not-json``               a sensation, snapshot, metric or world event is not JSON data
``done-not-bool``          ``done()`` returned something other than a bool
``crash``                  a world method raised during the run
``nondeterministic``       two runs with the same seed gave different digests

Warnings (a check that could not be made, or a likely mistake):

``no-snapshot``            ``snapshot()`` returns ``None``: ``parse-action-mutates`` can never fire
``no-sample-action``       ``sample_action()`` returns ``None``: only garbage actions were sent
``no-sensations``          no agent sensed anything: ``sense`` and the agents were never exercised
``all-rejected``           every action was rejected, the sampled valid ones too

:func:`check_world` raises :class:`WorldCheckError` listing the errors (or
returns them with ``raise_errors=False``) and issues each warning as a
:class:`CheckWarning`; :func:`run_checks` returns both, grouped by check with
a count, as ``mpades check DOMAIN`` prints them.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mpades.agent import Agent, ThinkContext
from mpades.canonical import NotJSONError, Recorder, encode, to_json
from mpades.engine import AgentEntry, Engine, LatencyError, SchedulingError
from mpades.think import DeclaredClock
from mpades.tracebacks import user_frame
from mpades.world import REQUIRED_METHODS, ActionError, WorldModel, validate_latencies

GARBAGE: tuple[Any, ...] = (None, "garbage", -1, 1e300, {"x": [1, 2]}, [None], "")
GUIDE = "docs/writing-a-domain.md"

#: Every check: its severity and how to fix what it found.
CHECKS: dict[str, tuple[str, str]] = {
    "missing-method": ("error", "override it in the world class (see the contract table)"),
    "latency": ("error", "declare int latencies >= their minimums and min_act_latency >= 1"),
    "sense-before-setup": ("error", "raise NotSetUpError when sense() is called before setup()"),
    "parse-action-mutates": ("error", "only validate in parse_action(); change state in "
                                      "realize()"),
    "parse-action-error": ("error", "raise ActionError for every invalid action"),
    "action-latency": ("error", "return at least min_act_latency from action_latency()"),
    "schedule-past": ("error", "schedule at ctx.now or later"),
    "schedule-invalid": ("error", "schedule int ticks for agents in ctx.agents"),
    "not-json": ("error", "return dicts (str keys), lists, str, int, float, bool or None; "
                          "numpy is converted"),
    "done-not-bool": ("error", "return True or False from done()"),
    "crash": ("error", "fix the exception at the frame shown"),
    "nondeterministic": ("error", "use ctx.rng (never global random state) and stable "
                                  "iteration orders"),
    "no-snapshot": ("warning", "return the world's state as JSON data from snapshot()"),
    "no-sample-action": ("warning", "return a random valid raw action from sample_action()"),
    "no-sensations": ("warning", "schedule sensing in setup() (ctx.sense_every / ctx.sense_at)"),
    "all-rejected": ("warning", "make sample_action() return actions parse_action() accepts"),
}


@dataclass(frozen=True)
class Violation:
    """One broken rule (or a warning): the check's name and what happened."""

    rule: str
    message: str

    @property
    def severity(self) -> str:
        """``error`` or ``warning``."""
        return CHECKS[self.rule][0]

    @property
    def fix(self) -> str:
        """How to fix it."""
        return CHECKS[self.rule][1]

    def __str__(self) -> str:
        return f"[{self.rule}] {self.message}; fix: {self.fix} ({GUIDE})"


@dataclass
class CheckReport:
    """What :func:`run_checks` found: each check's first message and how often it fired."""

    world: str
    found: dict[str, Violation] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)

    def add(self, rule: str, message: str) -> None:
        """Record one finding of ``rule`` (the first message is kept; the rest counted)."""
        self.found.setdefault(rule, Violation(rule, message))
        self.counts[rule] = self.counts.get(rule, 0) + 1

    @property
    def errors(self) -> list[Violation]:
        """The errors, one per broken rule, in the order first found."""
        return [v for v in self.found.values() if v.severity == "error"]

    @property
    def warnings(self) -> list[Violation]:
        """The warnings, one per check, in the order first found."""
        return [v for v in self.found.values() if v.severity == "warning"]

    def lines(self) -> list[str]:
        """One line per error, then per warning, with its count."""
        out = []
        for v in self.errors + self.warnings:
            n = self.counts[v.rule]
            times = f" ({n} times)" if n > 1 else ""
            out.append(f"{v.severity}: {v}{times}")
        return out


class CheckWarning(UserWarning):
    """A check :func:`check_world` could not make, or a likely mistake."""


class WorldCheckError(AssertionError):
    """Raised by :func:`check_world` when a world breaks its contract."""

    def __init__(self, world_name: str, violations: Sequence[Violation]) -> None:
        self.violations = list(violations)
        lines = "\n".join(f"  - {v}" for v in self.violations)
        super().__init__(f"world {world_name} broke {len(self.violations)} rule(s):\n{lines}")


class RandomAgent(Agent):
    """Sends sampled valid actions, garbage, or nothing; sometimes sets a timer."""

    def __init__(self, sample: Callable[[str, np.random.Generator], Any],
                 counts: dict[str, int]) -> None:
        self._sample = sample
        self._counts = counts

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        rng = ctx.rng
        if not ctx.woken:
            self._counts["sensed"] += 1
        for _ in range(int(rng.integers(0, 3))):
            if rng.random() < 0.7:
                raw = self._sample(ctx.agent, rng)
                if raw is None:
                    self._counts["unsampled"] += 1
                    raw = GARBAGE[int(rng.integers(len(GARBAGE)))]
                else:
                    self._counts["sampled"] += 1
                ctx.act(raw)
            else:
                ctx.act(GARBAGE[int(rng.integers(len(GARBAGE)))])
            ctx.spend(int(rng.integers(0, 3)))
        if rng.random() < 0.1:
            ctx.wake_at(ctx.now + int(rng.integers(1, 20)))


def _json_problem(value: Any, what: str) -> str | None:
    try:
        to_json(value, what)
    except NotJSONError as exc:
        return str(exc)
    return None


class _Checked(WorldModel):
    """Forwards to the world under test and records the violations it sees."""

    def __init__(self, inner: WorldModel, report: Callable[[str, str], None]) -> None:
        self._inner = inner
        self._report = report
        self.tick_seconds = inner.tick_seconds  # type: ignore[misc]
        for attr in ("sense_latency", "act_latency", "min_sense_latency", "min_act_latency"):
            setattr(self, attr, getattr(inner, attr))

    def setup(self, ctx: Any) -> None:
        self._inner.setup(ctx)

    def advance(self, to_time: int) -> None:
        self._inner.advance(to_time)

    def sense(self, agent: str, t: int) -> Any:
        s = self._inner.sense(agent, t)
        problem = _json_problem(s, f"sense({agent!r}, {t})")
        if problem:
            self._report("not-json", problem)
            return None
        return s

    def parse_action(self, agent: str, raw: Any) -> Any:
        before = encode(self._inner.snapshot())
        try:
            return self._inner.parse_action(agent, raw)
        except ActionError:
            raise
        except Exception as exc:
            self._report("parse-action-error",
                         f"parse_action({agent!r}, {raw!r}) raised {type(exc).__name__}: {exc}")
            raise ActionError(str(exc)) from None
        finally:
            if encode(self._inner.snapshot()) != before:
                self._report("parse-action-mutates",
                             f"parse_action({agent!r}, {raw!r}) changed the world's snapshot")

    def action_latency(self, agent: str, action: Any) -> int:
        return self._inner.action_latency(agent, action)

    def realize(self, agent: str, action: Any, t: int) -> None:
        self._inner.realize(agent, action, t)

    def on_event(self, payload: Any, t: int) -> None:
        self._inner.on_event(payload, t)

    def agent_lost(self, agent: str, reason: str) -> None:
        self._inner.agent_lost(agent, reason)

    def done(self) -> bool:
        d = self._inner.done()
        if not isinstance(d, (bool, np.bool_)):
            self._report("done-not-bool", f"done() returned {d!r}")
        return bool(d)

    def finish(self) -> None:
        self._inner.finish()

    def snapshot(self) -> Any:
        return self._inner.snapshot()

    def metrics(self) -> dict[str, Any]:
        return self._inner.metrics()


def _agent_names(agents: int | Sequence[str | tuple[str, str]]) -> list[tuple[str, str]]:
    if isinstance(agents, int):
        return [(f"agent-{i}", "agent") for i in range(agents)]
    return [(a, a) if isinstance(a, str) else (a[0], a[1]) for a in agents]


_SCHEDULING_RULES = {"past": "schedule-past"}


def run_checks(
    world: type[WorldModel] | Callable[[], WorldModel],
    params: dict[str, Any] | None = None,
    *,
    agents: int | Sequence[str | tuple[str, str]] = 2,
    end_time: int = 500,
    seed: int = 0,
) -> CheckReport:
    """Drive a world with random agents; every finding, grouped by check with a count.

    ``world`` is a world class (built as ``world(**params)``) or a factory.
    ``agents`` is a count or a list of names (or ``(name, role)`` pairs) the
    domain needs.
    """
    params = params or {}

    def make() -> WorldModel:
        return world(**params) if isinstance(world, type) else world()

    probe = make()
    report = CheckReport(type(probe).__name__)
    for method in REQUIRED_METHODS:
        if getattr(type(probe), method) is getattr(WorldModel, method):
            report.add("missing-method", f"{report.world}.{method}() is required")
    try:
        validate_latencies(probe)
    except ValueError as exc:
        report.add("latency", str(exc))
    if report.found:
        return report

    names = _agent_names(agents)
    try:
        answer = probe.sense(names[0][0] if names else "agent-0", 0)
    except Exception:
        pass  # raising is the contract
    else:
        report.add("sense-before-setup", f"sense() before setup() returned {answer!r} "
                                         "instead of raising")

    digests = []
    counts = {"sensed": 0, "sampled": 0, "unsampled": 0}
    inner = probe
    for _ in range(2):
        inner = make()
        checked = _Checked(inner, report.add)
        entries = [
            AgentEntry(n, RandomAgent(inner.sample_action, counts), DeclaredClock(1), role=r,
                       pending="latest" if i % 2 else "queue")
            for i, (n, r) in enumerate(names)
        ]
        engine: Engine | None = None
        try:
            engine = Engine(checked, entries, end_time=end_time, seed=seed, recorder=Recorder())
            stats = engine.run()
        except SchedulingError as exc:
            report.add(_SCHEDULING_RULES.get(exc.kind, "schedule-invalid"), str(exc))
            break
        except LatencyError as exc:
            report.add("action-latency", str(exc))
            break
        except NotJSONError as exc:
            report.add("not-json", str(exc))
            break
        except Exception as exc:
            at = user_frame(exc)
            report.add("crash", f"{type(exc).__name__}: {exc}" + (f" at {at}" if at else ""))
            break
        digests.append(stats.digest)
        for what, value in (("snapshot()", inner.snapshot()), ("metrics()", inner.metrics())):
            problem = _json_problem(value, what)
            if problem:
                report.add("not-json", problem)
        if not isinstance(inner.metrics(), dict):
            report.add("not-json", "metrics() must return a dict")
        rejected = sum(st["rejected"] for st in engine.think_stats().values())
        acted = sum(st["actions"] for st in engine.think_stats().values())
        if counts["sampled"] and acted and rejected == acted:
            report.add("all-rejected", f"all {acted} actions were rejected, "
                                       f"{counts['sampled']} sampled valid ones too")
    if len(digests) == 2 and digests[0] != digests[1]:
        report.add("nondeterministic",
                   f"two runs with seed {seed} gave digests {digests[0][:12]} and "
                   f"{digests[1][:12]}")
    if inner.snapshot() is None:
        report.add("no-snapshot", "snapshot() returns None, so parse-action-mutates "
                                  "cannot be checked")
    if counts["unsampled"] and not counts["sampled"]:
        report.add("no-sample-action", "sample_action() returns None, so only garbage actions "
                                       "were sent and realize() was not exercised")
    if digests and not counts["sensed"] and not report.errors:
        report.add("no-sensations", f"no agent sensed anything in {end_time} ticks")
    return report


def check_world(
    world: type[WorldModel] | Callable[[], WorldModel],
    params: dict[str, Any] | None = None,
    *,
    agents: int | Sequence[str | tuple[str, str]] = 2,
    end_time: int = 500,
    seed: int = 0,
    raise_errors: bool = True,
) -> list[Violation]:
    """Drive a world with random agents and report each contract violation.

    Returns the errors (empty when the world conforms), or raises
    :class:`WorldCheckError` listing them when ``raise_errors``.  Warnings
    (checks that could not be made) are issued as :class:`CheckWarning`.
    See :func:`run_checks` for the arguments.
    """
    report = run_checks(world, params, agents=agents, end_time=end_time, seed=seed)
    for w in report.warnings:
        warnings.warn(f"world {report.world}: {w}", CheckWarning, stacklevel=2)
    if report.errors and raise_errors:
        raise WorldCheckError(report.world, report.errors)
    return report.errors
