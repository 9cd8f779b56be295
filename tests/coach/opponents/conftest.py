"""A real game log for the opponent-model tests: chasers (left) against statues, short halves."""

from pathlib import Path

import pytest

from domains.soccer.rcg_reader import RcgLog, read_rcg
from mpades.cli import main


@pytest.fixture(scope="session")
def chasers_vs_statues_path(tmp_path_factory) -> Path:
    """The .rcg of 500 cycles of ``mpades soccer match --left chasers --right statues --seed 1``."""
    out = tmp_path_factory.mktemp("match")
    assert main(["soccer", "match", "--left", "chasers", "--right", "statues", "--seed", "1",
                 "--out", str(out), "--set", "half_time=25", "--set", "extra_half_time=0",
                 "--set", "kick_off_wait=2"]) == 0
    return next(out.glob("*.rcg"))


@pytest.fixture(scope="session")
def chasers_vs_statues(chasers_vs_statues_path) -> RcgLog:
    return read_rcg(chasers_vs_statues_path)
