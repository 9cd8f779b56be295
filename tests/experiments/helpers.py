"""Shared helpers of the experiment tests: study files, the test domain, CLI runs, quick studies."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from experiments.plan import Plan, expand
from experiments.study import parse_study

ROOT = Path(__file__).resolve().parents[2]
MPADES = Path(sys.executable).parent / "mpades"

EPISODES_STUDY = """
name = "episodes"
domain = "tests.experiments.episodes_world:EpisodesWorld"
seeds = 6

[base]
end_time = 1000
world = { episode_ticks = 50, noise = 5.0 }

[[base.agents]]
name = "walker"
type = "walker"

[factors.learner.fast]
"world.learn" = 0.5

[factors.learner.slow]
"world.learn" = 0.05

[metrics.steps_auc]
source = "steps"
reduce = "auc"

[metrics.final]
source = "steps"
reduce = "last"
n = 5
window = 3

[metrics.episodes]
source = "score.episodes"

[[claims]]
id = "faster"
metric = "steps_auc"
a = "learner=fast"
b = "learner=slow"
direction = "less"
test = "welch"

[quick]
seeds = 3
"""


def install_test_domain(monkeypatch: pytest.MonkeyPatch) -> dict[str, str]:
    """Make the test domain importable here and in subprocesses; returns their env.

    The study names the domain by import path (``module:Class``), as a run
    config may; spawned workers inherit ``sys.path``, subprocesses (and the
    Ray workers they start) get it through ``PYTHONPATH``.
    """
    monkeypatch.syspath_prepend(str(ROOT))
    return cli_env(ROOT)


def cli_env(*paths: Path) -> dict[str, str]:
    """The environment for a ``mpades`` subprocess with ``paths`` importable."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([*(str(p) for p in paths), env.get("PYTHONPATH", "")])
    return env


def study_plan(text: str, use_quick: bool = False, **edits: Any) -> Plan:
    """Parse study TOML ``text`` (top-level keys replaced by ``edits``) and expand it."""
    data = tomllib.loads(text)
    data.update(edits)
    return expand(parse_study(data, "test-study"), quick=use_quick, source="test-study")


def write_study(tmp_path: Path, text: str, name: str = "study.toml") -> Path:
    """Write study ``text`` into ``tmp_path``; returns the file."""
    path = tmp_path / name
    path.write_text(text)
    return path


def mpades(*args: str, env: dict[str, str] | None = None, cwd: Path | None = None,
           timeout: float = 300) -> subprocess.CompletedProcess[str]:
    """Run the ``mpades`` console script; returns the completed process."""
    return subprocess.run([str(MPADES), *args], capture_output=True, text=True, env=env,
                          cwd=cwd or ROOT, timeout=timeout)


@dataclass(frozen=True)
class QuickStudy:
    """A study's quick variant, run and reported: the report's JSON, its database and folder."""

    report: dict[str, Any]
    db: Path
    out: Path


def run_quick_study(study: str | Path, tmp_path: Path, env: dict[str, str] | None = None
                    ) -> QuickStudy:
    """Run ``study`` (a bundled study's name or a file) in its ``--quick`` variant with two
    workers into ``tmp_path/NAME.sqlite``, then report it into ``tmp_path/NAME``; both
    commands must succeed."""
    name = Path(study).stem
    db, out = tmp_path / f"{name}.sqlite", tmp_path / name
    run = mpades("experiment", "run", str(study), "--quick", "--db", str(db), "--workers", "2",
                 "--no-progress", env=env, timeout=600)
    assert run.returncode == 0, run.stderr
    rep = mpades("experiment", "report", str(study), "--quick", "--db", str(db), "--out",
                 str(out), "--json", env=env)
    assert rep.returncode == 0, rep.stderr
    return QuickStudy(json.loads(rep.stdout), db, out)
