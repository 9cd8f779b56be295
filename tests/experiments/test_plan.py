"""Expanding studies into runs: the grid, seeds, run keys, validation before running."""

from __future__ import annotations

import pytest

from experiments.plan import run_key
from experiments.study import StudyError
from mpades.config import ConfigError
from mpades.runner import build

from .helpers import study_plan

GRID = """
name = "grid"
domain = "bench"
seeds = 3
[base]
end_time = 200
[[base.agents]]
name = "thinker"
type = "echo"
count = 2
[factors.period.p5]
"world.period" = 5
[factors.period.p10]
"world.period" = 10
[factors.cost.cheap]
"agents[thinker].think.ticks" = 1
[factors.cost.dear]
"agents[0].think.ticks" = 4
[metrics.realized]
[quick]
seeds = [7]
set = { end_time = 50 }
levels = { cost = ["dear"] }
"""


def test_the_grid_is_the_product_of_factors_in_file_order() -> None:
    plan = study_plan(GRID)
    assert [c.name for c in plan.conditions] == [
        "period=p5,cost=cheap", "period=p5,cost=dear",
        "period=p10,cost=cheap", "period=p10,cost=dear",
    ]
    assert plan.condition("period=p10,cost=dear").overrides == {
        "world.period": 10, "agents[0].think.ticks": 4}
    assert len(plan.runs) == 12 and plan.to_json()["runs"] == 12


def test_runs_go_seed_by_seed_and_carry_their_seed_and_overrides() -> None:
    plan = study_plan(GRID)
    assert [r.seed for r in plan.runs] == [0] * 4 + [1] * 4 + [2] * 4
    run = next(r for r in plan.runs if r.condition == "period=p10,cost=dear" and r.seed == 2)
    assert run.config["seed"] == 2
    assert run.config["world"] == {"period": 10}
    assert run.config["agents"][0]["think"]["ticks"] == 4
    assert run.config["end_time"] == 200


def test_run_keys_are_unique_stable_and_follow_the_config() -> None:
    a, b = study_plan(GRID), study_plan(GRID)
    keys = [r.run_key for r in a.runs]
    assert len(set(keys)) == len(keys) and keys == [r.run_key for r in b.runs]
    changed = study_plan(GRID.replace("end_time = 200", "end_time = 201"))
    assert not set(keys) & {r.run_key for r in changed.runs}
    renamed = study_plan(GRID, name="grid2")
    assert not set(keys) & {r.run_key for r in renamed.runs}
    run = a.runs[0]
    assert run.run_key == run_key("grid", run.condition, run.seed, run.config)


def test_world_defaults_are_part_of_the_canonical_config() -> None:
    # Writing a domain default explicitly does not change what runs, so not the key.
    implicit = study_plan(GRID, factors={"cost": {"cheap": {}}}, quick=None)
    explicit = study_plan(GRID, factors={"cost": {"cheap": {"world.period": 10}}}, quick=None)
    assert implicit.runs[0].config["world"] == {"period": 10}
    assert [r.run_key for r in implicit.runs] == [r.run_key for r in explicit.runs]


def test_the_quick_variant_applies_seeds_set_and_levels() -> None:
    plan = study_plan(GRID, use_quick=True)
    assert plan.quick and plan.seeds == [7]
    assert [c.name for c in plan.conditions] == ["period=p5,cost=dear", "period=p10,cost=dear"]
    assert all(r.config["end_time"] == 50 and r.seed == 7 for r in plan.runs)
    full_keys = {r.run_key for r in study_plan(GRID).runs}
    assert not full_keys & {r.run_key for r in plan.runs}


def test_no_factors_gives_one_base_condition() -> None:
    plan = study_plan(GRID, factors={}, quick=None)
    assert [c.name for c in plan.conditions] == ["base"] and len(plan.runs) == 3


def test_every_planned_config_builds() -> None:
    for run in study_plan(GRID).runs:
        from mpades.config import parse_config

        prepared = build(parse_config(run.config))
        assert len(prepared.agents) == 2


@pytest.mark.parametrize(("factors", "needle"), [
    ({"period": {"p5": {"world.perod": 5}}},
     "[period=p5]: world.perod: Extra inputs are not permitted (did you mean 'period'?)"),
    ({"period": {"p5": {"world.period": 0}}},
     "[period=p5]: world.period: Input should be greater than or equal to 1"),
    ({"period": {"p5": {"world.period": "often"}}}, "[period=p5]: world.period: Input should be"),
    ({"x": {"y": {"agents[3].count": 2}}}, "[x=y]: agents[3].count: index 3 is out of range"),
    ({"x": {"y": {"agents[coach].count": 2}}}, "[x=y]: agents[coach].count: no entry named"),
    ({"x": {"y": {"agents[0].type": "nonesuch"}}},
     "[x=y]: agents[0].type: unknown agent type 'nonesuch'"),
    ({"x": {"y": {"agents[0].think.mode": "psychic"}}}, "[x=y]: agents[0].think.mode"),
    ({"x": {"y": {"colour": "red"}}}, "[x=y]: colour: Extra inputs are not permitted"),
    ({"x": {"y": {"world..period": 1}}}, "[x=y]: bad override path 'world..period'"),
    ({"x": {"y": {"agents[0].params.cpu_ms": 1}}}, "[x=y]: agents[0].params:"),
])
def test_bad_factor_paths_and_values_are_rejected_in_one_line(factors: dict, needle: str) -> None:
    with pytest.raises((StudyError, ConfigError)) as err:
        study_plan(GRID, factors=factors, quick=None)
    msg = str(err.value)
    assert "\n" not in msg and "test-study" in msg
    assert needle in msg


def test_quick_without_a_quick_table_is_an_error() -> None:
    with pytest.raises(StudyError, match="the study has no \\[quick\\] table"):
        study_plan(GRID.split("[quick]")[0], use_quick=True)


def test_quick_set_paths_are_checked() -> None:
    with pytest.raises(StudyError, match="quick.set: .*index 9 is out of range"):
        study_plan(GRID, use_quick=True, quick={"set": {"agents[9].count": 1}})


def test_an_unknown_domain_is_named() -> None:
    with pytest.raises(ConfigError, match="unknown domain 'nonesuch'"):
        study_plan(GRID, domain="nonesuch", base={"end_time": 10}, factors={}, quick=None)
