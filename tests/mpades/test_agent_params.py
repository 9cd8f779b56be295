"""Agents declare Params (validated before anything runs) and report metrics, on every host."""

from __future__ import annotations

import json

import pytest

from mpades.cli import main
from mpades.config import ConfigError, load_config, parse_config
from mpades.runner import run

WORLD = "tests.mpades.surprise_world:SurpriseWorld"
COUNTER = "tests.mpades.surprise_world:Counter"


def config(params=None, host="inprocess", **extra):
    return parse_config({
        "domain": WORLD, "end_time": 100, "seed": 3, **extra,
        "agents": [{"name": "a", "type": COUNTER, "host": host, "params": params or {}}],
    })


@pytest.mark.parametrize("host", ["inprocess", "subprocess", "ray"])
def test_agent_metrics_land_in_the_summary_per_agent_on_every_host(host):
    summary = run(config({"step": 2}, host))
    assert summary["lost"] == {}
    assert summary["agent_metrics"] == {"a": {
        "cycles": 40, "label": "counter", "notes_chars": 0,
        "given": {"step": 2, "label": "counter", "notes": None}}}  # validated, defaults in


def test_bad_agent_params_are_refused_before_anything_runs(tmp_path):
    with pytest.raises(ConfigError) as err:
        run(config({"step": 0, "lable": "x"}), tmp_path / "out")
    assert str(err.value).splitlines() == [
        "config error: <config>: 2 errors:",
        "  agents[0].params.lable: Extra inputs are not permitted (did you mean 'label'?)",
        "  agents[0].params.step: Input should be greater than or equal to 1",
    ]
    assert not (tmp_path / "out").exists()


def test_file_params_resolve_relative_to_the_config_file(tmp_path, monkeypatch):
    (tmp_path / "conf").mkdir()
    (tmp_path / "conf" / "notes.txt").write_text("twelve chars")
    cfg = tmp_path / "conf" / "run.toml"
    cfg.write_text(f'domain = "{WORLD}"\nend_time = 20\n[[agents]]\nname = "a"\n'
                   f'type = "{COUNTER}"\nparams = {{ notes = "notes.txt" }}\n')
    monkeypatch.chdir(tmp_path)  # not the config's directory
    assert load_config(cfg).agents[0].params["notes"] == str(tmp_path / "conf" / "notes.txt")
    assert main(["run", str(cfg), "--out", str(tmp_path / "o")]) == 0
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["agent_metrics"]["a"]["notes_chars"] == 12


def test_a_study_reads_agent_metrics(tmp_path):
    from experiments.execute import execute, make_task

    task = make_task("k", config().model_dump(), ["agents.a.cycles"])
    result = json.loads(execute(task))
    assert result["status"] == "done", result["error"]
    assert result["metrics"]["agents"]["a"]["cycles"] == 20


def test_agent_metrics_that_are_not_json_crash_the_agent_in_one_line():
    from mpades.agent import ThinkContext

    ctx = ThinkContext("a", None, None)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"^ctx.metric\('seen'\): set is not JSON data"):
        ctx.metric("seen", {1})




def test_file_params_of_a_study_base_resolve_relative_to_the_study(tmp_path, monkeypatch):
    from experiments.study import load_study

    (tmp_path / "s").mkdir()
    (tmp_path / "s" / "notes.txt").write_text("abc")
    (tmp_path / "s" / "study.toml").write_text(
        f'name = "n"\ndomain = "{WORLD}"\nseeds = 1\n[base]\nend_time = 20\n'
        f'[[base.agents]]\nname = "a"\ntype = "{COUNTER}"\nparams = {{ notes = "notes.txt" }}\n'
        '[metrics.moves]\n')
    monkeypatch.chdir(tmp_path)
    study = load_study(tmp_path / "s" / "study.toml")
    assert study.base["agents"][0]["params"]["notes"] == str(tmp_path / "s" / "notes.txt")
