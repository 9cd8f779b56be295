"""The conformance checker catches each violation it claims to, and passes good worlds."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from examples.coin_world import CoinWorld
from mpades.benchworld import BenchWorld
from mpades.testing import CheckWarning, WorldCheckError, check_world, run_checks
from mpades.world import NotSetUpError, WorldModel

PARAMS = {"cells": 12, "coins": 4}


def rules(world_cls, **kw):
    return {v.rule for v in check_world(world_cls, kw.pop("params", PARAMS), raise_errors=False,
                                        **kw)}


def test_good_worlds_pass():
    assert check_world(CoinWorld, PARAMS, agents=3) == []
    assert check_world(BenchWorld, agents=4) == []


class LowLatency(CoinWorld):
    act_latency = 0
    min_act_latency = 0


class SensesBeforeSetup(CoinWorld):
    def sense(self, agent, t):
        return {"cell": 0, "left": None, "right": None}


class MutatingParse(CoinWorld):
    def parse_action(self, agent, raw):
        self.intent[agent] = 1  # side effect: forbidden
        return super().parse_action(agent, raw)


class WrongErrorType(CoinWorld):
    def parse_action(self, agent, raw):
        return {"L": "L", "S": "S", "R": "R"}[raw]  # KeyError on garbage


class ShortActionLatency(CoinWorld):
    def action_latency(self, agent, action):
        return 0


class SchedulesInThePast(CoinWorld):
    def on_event(self, payload, t):
        super().on_event(payload, t)
        self.ctx.schedule(t - 5, "late")


class SensesUnknownAgent(CoinWorld):
    def setup(self, ctx):
        super().setup(ctx)
        ctx.sense_at(3, ["nobody"])


class NotJsonSensation(CoinWorld):
    def sense(self, agent, t):
        super().sense(agent, t)
        return object()


class DoneNotBool(CoinWorld):
    def done(self):
        return "no"


class Crashes(CoinWorld):
    def realize(self, agent, action, t):
        raise ZeroDivisionError("oops")


class GlobalRandom(CoinWorld):
    def setup(self, ctx):
        super().setup(ctx)
        self.coins = set(random.sample(range(self.cells), 3))  # not the world's stream


@pytest.mark.parametrize("world_cls, rule", [
    (LowLatency, "latency"),
    (SensesBeforeSetup, "sense-before-setup"),
    (MutatingParse, "parse-action-mutates"),
    (WrongErrorType, "parse-action-error"),
    (ShortActionLatency, "action-latency"),
    (SchedulesInThePast, "schedule-past"),
    (SensesUnknownAgent, "schedule-invalid"),
    (NotJsonSensation, "not-json"),
    (DoneNotBool, "done-not-bool"),
    (Crashes, "crash"),
    (GlobalRandom, "nondeterministic"),
])
def test_each_violation_is_caught(world_cls, rule):
    assert rule in rules(world_cls)


def test_error_lists_every_violation_with_its_rule():
    with pytest.raises(WorldCheckError) as info:
        check_world(MutatingParse, PARAMS)
    assert "MutatingParse broke" in str(info.value)
    assert "[parse-action-mutates] parse_action(" in str(info.value)


class NoSnapshot(CoinWorld):
    def snapshot(self):
        return None


class NoSampler(CoinWorld):
    def sample_action(self, agent, rng):
        return None


class Finishing(CoinWorld):
    finished = 0

    def finish(self):
        type(self).finished += 1


class Incomplete(WorldModel):
    """Forgets realize(): a required method."""

    def setup(self, ctx):
        self.ctx = ctx

    def sense(self, agent, t):
        raise NotSetUpError("no")


def test_checks_that_cannot_be_made_are_warnings_not_silence():
    report = run_checks(NoSnapshot, PARAMS)
    assert report.errors == [] and [w.rule for w in report.warnings] == ["no-snapshot"]
    assert "parse-action-mutates cannot be checked" in str(report.warnings[0])
    with pytest.warns(CheckWarning, match="no-sample-action"):
        assert check_world(NoSampler, PARAMS) == []


def test_a_missing_required_method_is_named():
    (v,) = check_world(Incomplete, raise_errors=False)
    assert (v.rule, v.message) == ("missing-method", "Incomplete.realize() is required")


def test_every_message_carries_its_fix_and_the_guide():
    (v,) = check_world(MutatingParse, PARAMS, raise_errors=False)
    assert str(v).endswith("; fix: only validate in parse_action(); change state in realize() "
                           "(docs/writing-a-domain.md)")
    assert v.severity == "error"


def test_finish_is_forwarded_to_the_world():
    Finishing.finished = 0
    check_world(Finishing, PARAMS)
    assert Finishing.finished == 2  # one per checking run


def test_scheduling_rules_come_from_the_exception_kind():
    from mpades.engine import SchedulingError

    assert SchedulingError("anything at all", "past").kind == "past"
    assert rules(SchedulesInThePast) == {"schedule-past"}
    assert rules(SensesUnknownAgent) == {"schedule-invalid"}


def test_mpades_check_groups_each_broken_rule_in_one_line_with_a_count(capsys, monkeypatch):
    from mpades.cli import main

    monkeypatch.syspath_prepend(str(Path(__file__).resolve().parents[2]))
    assert main(["check", "tests.mpades.test_checker:MutatingParse", "--param", "cells=12",
                 "--agents", "4"]) == 1
    out = capsys.readouterr().out.splitlines()
    assert out[0] == ("check MutatingParse (tests.mpades.test_checker:MutatingParse): "
                      "4 random agents, 500 ticks, seed 0, twice")
    assert len(out) == 3 and out[1].startswith("error: [parse-action-mutates] parse_action(")
    assert out[1].endswith(" times)")
    assert out[2] == "FAILED: 1 broken rule(s), 0 warning(s); see docs/writing-a-domain.md"
    assert main(["check", "examples.coin_world:CoinWorld", "--agents", "3"]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "OK: 0 broken rule(s), 0 warning(s)"
    assert main(["check", "examples.coin_world:CoinWorld", "--param", "cells=1"]) == 2
    assert "world.cells: Input should be greater than or equal to 2" in capsys.readouterr().err


def test_mpades_check_takes_agent_names_with_roles(capsys):
    from mpades.cli import main

    assert main(["check", "predator_prey", "--agents", "predator,coach:coach"]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "OK: 0 broken rule(s), 0 warning(s)"
