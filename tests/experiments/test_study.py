"""Study files: validation with one-line errors naming the field, bundled studies."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from experiments.study import (
    StudyError,
    load_study,
    parse_study,
    resolve_study_path,
    seed_list,
)

MINIMAL = """
name = "s"
domain = "bench"
seeds = 3
[base]
end_time = 100
[[base.agents]]
name = "echo"
type = "echo"
[factors.period.fast]
"world.period" = 5
[factors.period.slow]
"world.period" = 20
[metrics.realized]
[[claims]]
id = "C1"
metric = "realized"
a = "period=fast"
b = { period = "slow" }
"""


def _data(**edits: object) -> dict:
    data = tomllib.loads(MINIMAL)
    data.update(edits)
    return data


def _error(**edits: object) -> str:
    with pytest.raises(StudyError) as err:
        parse_study(_data(**edits), "s.toml")
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith("study error: s.toml: ")
    return msg


def test_a_valid_study_parses_with_defaults() -> None:
    study = parse_study(_data(), "s.toml")
    assert study.base["domain"] == "bench"
    assert list(study.factors) == ["period"]
    assert study.metrics["realized"].reduce == "value"
    claim = study.claims[0]
    assert (claim.test, claim.direction, claim.threshold) == ("welch", "greater", 0.05)
    assert seed_list(study.seeds) == [0, 1, 2]
    assert seed_list([5, 9]) == [5, 9]


@pytest.mark.parametrize(("edits", "needle"), [
    ({"seeds": 0}, "seeds: a seed count must be >= 1"),
    ({"seeds": [1, 1]}, "seeds: the seed list repeats a seed"),
    ({"seeds": []}, "the seed list is empty"),
    ({"metrics": {}}, "a study needs at least one metric"),
    ({"metrics": {"x": {"reduce": "median"}}}, "metrics.x.reduce"),
    ({"colour": "red"}, "colour: Extra inputs are not permitted"),
    ({"factors": {"period": {}}}, "factor 'period' has no levels"),
    ({"factors": {"a=b": {"x": {}}}}, "factor name 'a=b' may only use"),
    ({"name": "has space"}, "name: String should match pattern"),
])
def test_bad_fields_are_named(edits: dict, needle: str) -> None:
    assert needle in _error(**edits)


def _claim(**fields: object) -> list[dict]:
    return [{"id": "C1", "metric": "realized", "a": "period=fast", "b": "period=slow", **fields}]


@pytest.mark.parametrize(("claim", "needle"), [
    ({"metric": "nope"}, "claims[0] (C1).metric: unknown metric 'nope' (the study has: realized)"),
    ({"a": "speed=fast"}, "claims[0] (C1).a: unknown factor 'speed' (factors: period)"),
    ({"a": "period=medium"}, "factor 'period' has no level 'medium' (levels: fast, slow)"),
    ({"a": "period"}, "'period' should be 'factor=level'"),
    ({"a": ""}, "factor 'period' needs a level (or list it in for_each)"),
    ({"for_each": ["period"]}, "factor 'period' is also in for_each"),
    ({"for_each": ["speed"]}, "(C1).for_each: unknown factor 'speed' (factors: period)"),
    ({"test": "bootstrap", "alpha": 0.01}, "'alpha' applies to test = \"welch\""),
    ({"confidence": 0.9}, "'confidence' applies to test = \"bootstrap\""),
    ({"test": "anova"},
     "claims[0].test: Input should be 'welch', 'paired_t', 'wilcoxon', 'bootstrap' or 'binomial'"),
])
def test_bad_claims_are_named(claim: dict, needle: str) -> None:
    assert needle in _error(claims=_claim(**claim))


def test_two_factors_may_not_set_the_same_value() -> None:
    factors = {"period": {"fast": {"world.period": 5}},
               "speed": {"slow": {"end_time": 9}, "quick": {"world.period": 2}}}
    assert ("factors: 'period' and 'speed' both set 'world.period'; a value may belong to one "
            "factor only") in _error(factors=factors, claims=[])


def test_duplicate_claim_ids_are_rejected() -> None:
    assert _error(claims=_claim() + _claim()).endswith(": claims[1] (C1): the id is used twice")


def test_quick_levels_must_exist() -> None:
    assert "quick.levels: unknown factor 'speed'" in _error(quick={"levels": {"speed": ["x"]}})
    assert "quick.levels.period: unknown level 'x'" in _error(
        quick={"levels": {"period": ["x"]}})


def test_domain_of_base_and_study_must_agree(tmp_path: Path) -> None:
    data = _data()
    data["base"]["domain"] = "maze"
    with pytest.raises(StudyError, match="the study says 'bench' but the base config says"):
        parse_study(data, "s.toml")


def test_base_can_be_a_run_config_file_next_to_the_study(tmp_path: Path) -> None:
    (tmp_path / "run.toml").write_text(
        'domain = "bench"\nend_time = 50\n[[agents]]\nname = "e"\ntype = "echo"\n')
    text = MINIMAL.replace("[base]\nend_time = 100\n[[base.agents]]\nname = \"echo\"\n"
                           "type = \"echo\"\n", 'base = "run.toml"\n')
    (tmp_path / "s.toml").write_text(text)
    study = load_study(tmp_path / "s.toml")
    assert study.base["end_time"] == 50 and study.base["agents"][0]["name"] == "e"


def test_unreadable_and_invalid_files_are_one_line(tmp_path: Path) -> None:
    with pytest.raises(StudyError, match="cannot read the study"):
        load_study(tmp_path / "missing.toml")
    (tmp_path / "bad.toml").write_text("name = \n")
    with pytest.raises(StudyError, match="invalid TOML"):
        load_study(tmp_path / "bad.toml")


def test_a_study_that_is_not_utf8_or_nests_too_deeply_is_one_line(tmp_path: Path) -> None:
    (tmp_path / "latin.toml").write_bytes(MINIMAL.encode().replace(b"echo", b"\xe9cho", 1))
    with pytest.raises(StudyError, match=r"latin.toml: not UTF-8 text: byte 0xe9"):
        load_study(tmp_path / "latin.toml")
    (tmp_path / "deep.toml").write_text(MINIMAL + "x = " + "[" * 600 + "]" * 600 + "\n")
    with pytest.raises(StudyError, match="nested deeper than 64 levels"):
        load_study(tmp_path / "deep.toml")


def test_bundled_studies_are_found_by_name() -> None:
    path = resolve_study_path("bench_example")
    assert path.name == "bench_example.toml" and path.is_file()
    study = load_study("bench_example")
    assert study.name == "bench_example" and study.quick is not None
