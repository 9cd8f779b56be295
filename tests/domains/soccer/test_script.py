"""Scenario files: the JSON-lines format and its one-line errors."""

import pytest

from domains.soccer.script import ScriptError, parse_script, players_named

GOOD = """
# a kick-in drill
{"cycle": 0, "trainer": ["(change_mode play_on)", "(move (ball) 0 0 0 0 0)"]}
{"cycle": 3, "commands": [["l", 1, "(dash 100)"], ["r", 2, "(turn 30)"]]}
{"cycle": 3, "trainer": ["(move (player left 4) 0 0 0 0 0)"]}
"""


def test_lines_parse_in_cycle_order_with_sides_as_team_names():
    lines = parse_script(GOOD, "drill.jsonl")
    assert [line.cycle for line in lines] == [0, 3, 3]
    assert lines[0].trainer == ["(change_mode play_on)", "(move (ball) 0 0 0 0 0)"]
    assert lines[1].commands == [("left", 1, "(dash 100)"), ("right", 2, "(turn 30)")]
    assert players_named(lines) == [("left", 1), ("left", 4), ("right", 2)]


@pytest.mark.parametrize(
    ("line", "needle"),
    [
        ("{cycle: 1}", "drill.jsonl:1: not JSON"),
        ("[1, 2]", "drill.jsonl:1: expected a JSON object"),
        ('{"cycle": -1}', "'cycle' must be an integer 0..1000000, got -1"),
        ('{"cycle": true}', "'cycle' must be an integer"),
        ('{"cycle": 1, "trainr": []}', "unknown key 'trainr'"),
        ('{"cycle": 1, "trainer": "(recover)"}', "'trainer' must be a list of command strings"),
        ('{"cycle": 1, "commands": [["x", 1, "(dash 1)"]]}', 'commands[0] must be ["l"|"r"'),
        ('{"cycle": 1, "commands": [["l", 12, "(dash 1)"]]}', "unum 1..11"),
    ],
)
def test_malformed_lines_name_file_line_and_problem(line, needle):
    with pytest.raises(ScriptError) as err:
        parse_script(line, "drill.jsonl")
    assert needle in str(err.value)
    assert "\n" not in str(err.value)


def test_cycles_must_not_go_back():
    with pytest.raises(ScriptError, match="drill.jsonl:2: cycle 1 comes after cycle 5"):
        parse_script('{"cycle": 5}\n{"cycle": 1}\n', "drill.jsonl")
