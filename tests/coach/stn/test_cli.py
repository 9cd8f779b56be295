"""``mpades stn minimal`` through the installed console script, in a real subprocess."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

MPADES = Path(sys.executable).parent / "mpades"

JOHN_AND_FRED = {
    "points": ["7:00", "John leaves", "John arrives", "Fred leaves", "Fred arrives"],
    "constraints": [[0, 1, 10, 20], [1, 2, 30, 40], [3, 2, 10, 20], [3, 4, 40, 50], [0, 4, 60, 70]],
}


def stn(tmp_path: Path, content: str | dict, *args: str) -> subprocess.CompletedProcess:
    path = tmp_path / "net.json"
    path.write_text(content if isinstance(content, str) else json.dumps(content))
    return subprocess.run([str(MPADES), "stn", "minimal", str(path), *args], capture_output=True,
                          text=True, timeout=60)


def test_json_output_is_the_minimal_network(tmp_path):
    for method in ("johnson", "floyd-warshall"):
        proc = stn(tmp_path, JOHN_AND_FRED, "--json", "--method", method)
        assert proc.returncode == 0, proc.stderr
        out = json.loads(proc.stdout)
        assert out["consistent"] is True and out["points"] == JOHN_AND_FRED["points"]
        assert out["distance"][0] == [0, 20, 50, 30, 70]
        assert out["distance"][4] == [-60, -50, -20, -40, 0]


def test_unbounded_distances_are_null(tmp_path):
    net = {"points": ["a", "b", "c"], "constraints": [[0, 1, 2.5, None], [1, 2, None, 3]]}
    out = json.loads(stn(tmp_path, net, "--json").stdout)
    assert out["distance"] == [[0, None, None], [-2.5, 0, 3], [None, None, 0]]


def test_readable_table(tmp_path):
    proc = stn(tmp_path, JOHN_AND_FRED)
    assert proc.returncode == 0
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("consistent: 5 points")
    assert lines[2].split()[-5:] == ["0", "20", "50", "30", "70"]
    assert lines[2].strip().startswith("7:00")


def test_inconsistent_network_names_its_cycle(tmp_path):
    net = {"points": ["a", "b", "c"], "constraints": [[0, 1, 5, 10], [1, 2, 5, 10], [0, 2, 0, 8]]}
    proc = stn(tmp_path, net, "--json")
    assert proc.returncode == 1
    out = json.loads(proc.stdout)
    assert out["consistent"] is False and out["weight"] == -2
    assert sorted(e["constraint"] for e in out["conflict"]) == [0, 1, 2]
    assert {(e["constraint"], e["bound"]) for e in out["conflict"]} == {
        (0, "lower"), (1, "lower"), (2, "upper")}
    text = stn(tmp_path, net)
    assert text.returncode == 1
    assert text.stdout.startswith("inconsistent: these constraints form a negative cycle (total -2)")
    assert "constraints[2] 0 <= c - a <= 8" in text.stdout


@pytest.mark.parametrize("content, message", [
    ('{"points": ["a"],\n "constraints": [[0, 0, 0 0]]}', "net.json:2:27: bad JSON: Expecting ','"),
    ('[1, 2]', 'expected an object with "points" and "constraints", got a list'),
    ('{"points": ["a"]}', 'missing "constraints"'),
    ('{"points": ["a"], "constraints": [], "constraint": []}', 'unknown key "constraint"'),
    ('{"points": "a", "constraints": []}', 'points: expected a list of names, got the string "a"'),
    ('{"points": ["a", 3], "constraints": []}', "points[1]: expected a name (string), got a number"),
    ('{"points": ["a", "a"], "constraints": []}', 'points[1]: "a" repeats points[0]'),
    ('{"points": ["a", "b"], "constraints": [[0, 1, 0]]}',
     "constraints[0]: expected [i, j, lo, hi], got a list of 3"),
    ('{"points": ["a", "b"], "constraints": [[0, 2, 0, 1]]}',
     "constraints[0]: j=2 is out of range (points 0..1)"),
    ('{"points": ["a", "b"], "constraints": [[0, 1, 0, 1], [1.5, 0, 0, 1]]}',
     "constraints[1]: i must be a point index (integer), got a number"),
    ('{"points": ["a", "b"], "constraints": [[0, 1, 5, 2]]}', "constraints[0]: lo 5 > hi 2"),
    ('{"points": ["a", "b"], "constraints": [[0, 1, "0", 2]]}',
     'constraints[0]: lo must be a number or null, got the string "0"'),
    ('{"points": ["a", "b"], "constraints": [[0, 1, 0, true]]}',
     "constraints[0]: hi must be a number or null, got a boolean"),
    ('{"points": ["a", "b"], "constraints": [[0, 1, NaN, 1]]}', "constraints[0]: lo is NaN"),
])
def test_malformed_files_get_one_line_naming_the_mistake(tmp_path, content, message):
    proc = stn(tmp_path, content)
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("mpades stn: error: ") and str(tmp_path / "net.json") in lines[0]
    assert message in lines[0]


def test_missing_file(tmp_path):
    proc = subprocess.run([str(MPADES), "stn", "minimal", str(tmp_path / "none.json")],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "cannot read" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


ROOT = Path(__file__).resolve().parents[3]


def test_readme_shows_the_real_output_of_the_examples():
    readme = (ROOT / "README.md").read_text().splitlines()
    checked = 0
    for k, line in enumerate(readme):
        if not line.startswith("$ mpades stn minimal "):
            continue
        args = line[2:].split("#")[0].split()
        shown = []
        for follow in readme[k + 1:]:
            if follow.startswith("$ ") or follow.startswith("```"):
                break
            shown.append(follow)
        proc = subprocess.run([str(MPADES), *args[1:]], cwd=ROOT, capture_output=True, text=True,
                              timeout=60)
        assert proc.stdout.splitlines() == shown
        checked += 1
    assert checked == 2
