"""One short real game (chasers vs statues, one goal), one headless Chromium per module."""

from __future__ import annotations

from pathlib import Path

import pytest

from domains.soccer.rcg_reader import RcgLog, read_rcg
from mpades.cli import main
from tests.domains.soccer.viewer.browser import chromium

#: 600 cycles, chasers score once (cycle 528) with seed 1
GAME_ARGS = ["soccer", "match", "--left", "chasers", "--right", "statues", "--seed", "1",
             "--set", "half_time=30", "--set", "extra_half_time=0"]


@pytest.fixture(scope="session")
def game_path(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("viewer-game")
    assert main([*GAME_ARGS, "--out", str(out), "--json"]) == 0
    (path,) = out.glob("*.rcg")
    return path


@pytest.fixture(scope="session")
def game_log(game_path) -> RcgLog:
    return read_rcg(game_path)


@pytest.fixture(scope="module")
def browser():
    with chromium() as driver:
        yield driver
