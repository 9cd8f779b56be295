"""Bundled files (maze layouts, studies) are found by a bare name, and only by one."""

from __future__ import annotations

from pathlib import Path

import pytest

from domains.maze.layout import LAYOUTS
from experiments.study import STUDIES
from mpades.bundled import BundledFiles


@pytest.fixture
def shipped(tmp_path: Path) -> BundledFiles:
    (tmp_path / "pkg").mkdir()
    for name in ("b", "a"):
        (tmp_path / "pkg" / f"{name}.txt").write_text(name)
    (tmp_path / "pkg" / "other.toml").write_text("")
    return BundledFiles(tmp_path / "pkg", ".txt")


def test_a_bare_name_finds_the_bundled_file(shipped: BundledFiles, tmp_path: Path,
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert shipped.resolve("a") == tmp_path / "pkg" / "a.txt"
    assert shipped.names() == ["a", "b"]


def test_paths_and_local_files_are_never_replaced(shipped: BundledFiles, tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "b").write_text("mine")
    assert shipped.resolve("b") == Path("b")            # a local file wins
    assert shipped.resolve("a.txt") == Path("a.txt")    # a suffix makes it a path
    assert shipped.resolve("sub/a") == Path("sub/a")    # so does a directory part
    assert shipped.resolve("nothing") == Path("nothing")  # unknown: as typed, for the error


def test_layouts_and_studies_use_the_same_lookup(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert LAYOUTS.resolve("rooms9").name == "rooms9.txt"
    assert STUDIES.resolve("limitations").name == "limitations.toml"
    assert STUDIES.resolve("sub/limitations") == Path("sub/limitations")
    assert {"rooms9", "moving15"} <= set(LAYOUTS.names())
    assert {"limitations", "amdp_maze", "bench_example"} <= set(STUDIES.names())
