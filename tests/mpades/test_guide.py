"""The outputs docs/writing-a-domain.md shows are what the configs it shows produce."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
GUIDE = ROOT / "docs" / "writing-a-domain.md"
TEXT = GUIDE.read_text()

FILES = dict(re.findall(r"```toml\n# file: (\S+)\n(.*?)```", TEXT, re.S))
COMMANDS = re.findall(r"```\n\$ (mpades [^\n]*)\n(.*?)```", TEXT, re.S)


def _normalised(lines: list[str]) -> list[str]:
    return [re.sub(r"wall \d+\.\d+ s", "wall X s", ln.rstrip()) for ln in lines]


def test_the_guide_shows_the_example_config_as_it_is():
    assert FILES["examples/coin_world.toml"] == "".join(
        ln + "\n" for ln in (ROOT / "examples" / "coin_world.toml").read_text().splitlines()
        if not ln.startswith("#"))


@pytest.mark.parametrize("command, shown", COMMANDS, ids=[c for c, _ in COMMANDS])
def test_each_shown_command_prints_what_the_guide_shows(tmp_path, command, shown):
    for name, text in FILES.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    (tmp_path / "tests").symlink_to(ROOT / "tests")  # the crash example's world
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([sys.executable, "-m", "mpades.cli", *command.split()[1:]],
                          cwd=tmp_path, env=env, capture_output=True, text=True)
    actual = _normalised(proc.stderr.splitlines() + proc.stdout.splitlines())
    expected = _normalised(shown.splitlines())
    assert actual[:len(expected)] == expected


def test_the_checker_message_the_guide_shows():
    from examples.coin_world import CoinWorld
    from mpades.testing import WorldCheckError, check_world

    class MutatingParse(CoinWorld):
        def parse_action(self, agent, raw):
            self.intent[agent] = 1
            return super().parse_action(agent, raw)

    shown = re.search(r"```\n(world MutatingParse broke.*?)\n```", TEXT, re.S).group(1)
    with pytest.raises(WorldCheckError) as err:
        check_world(MutatingParse, {"cells": 12, "coins": 4})
    assert str(err.value) == shown
