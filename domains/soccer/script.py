"""Scripted scenarios: trainer commands and player commands by cycle, as JSON lines.

One JSON object per line::

    {"cycle": 0, "trainer": ["(change_mode play_on)", "(move (ball) 0 0 0 0 0)"],
     "commands": [["l", 1, "(dash 100)"], ["r", 2, "(turn 30)"]]}

``cycle`` counts simulation steps: the commands of cycle ``N`` are received
after ``N`` steps and before step ``N + 1`` (trainer commands first, then the
players' in the order given).  ``l``/``r`` (or the team names ``left`` and
``right``) name a side; only the players a scenario names take part -- the
others are absent, as unconnected players are on the server.  Blank lines and
lines starting with ``#`` are skipped.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

SCRIPT_TEAMS = {"l": "left", "r": "right", "left": "left", "right": "right"}


class ScriptError(ValueError):
    """A malformed scenario; the message names the file and line."""


@dataclass
class ScriptLine:
    cycle: int
    trainer: list[str] = field(default_factory=list)
    commands: list[tuple[str, int, str]] = field(default_factory=list)


def _fail(where: str, msg: str) -> ScriptError:
    return ScriptError(f"{where}: {msg}")


def parse_script(text: str, source: str = "<script>") -> list[ScriptLine]:
    """Parse a scenario; raises :class:`ScriptError` naming ``source:line``."""
    out: list[ScriptLine] = []
    for n, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        where = f"{source}:{n}"
        try:
            obj = json.loads(line)
        except json.JSONDecodeError as exc:
            raise _fail(where, f"not JSON: {exc.msg} (column {exc.colno})") from None
        if not isinstance(obj, dict):
            raise _fail(where, "expected a JSON object with 'cycle'")
        unknown = sorted(set(obj) - {"cycle", "trainer", "commands"})
        if unknown:
            raise _fail(where, f"unknown key {unknown[0]!r} (keys: cycle, trainer, commands)")
        cycle = obj.get("cycle")
        if not isinstance(cycle, int) or isinstance(cycle, bool) or not 0 <= cycle <= 10**6:
            raise _fail(where, f"'cycle' must be an integer 0..1000000, got {cycle!r}")
        trainer = obj.get("trainer", [])
        if not isinstance(trainer, list) or not all(isinstance(t, str) for t in trainer):
            raise _fail(where, "'trainer' must be a list of command strings")
        commands = obj.get("commands", [])
        if not isinstance(commands, list):
            raise _fail(where, "'commands' must be a list of [side, unum, command]")
        parsed = []
        for k, item in enumerate(commands):
            ok = (isinstance(item, list) and len(item) == 3 and item[0] in SCRIPT_TEAMS
                  and isinstance(item[1], int) and not isinstance(item[1], bool)
                  and 1 <= item[1] <= 11 and isinstance(item[2], str))
            if not ok:
                raise _fail(where, f"commands[{k}] must be [\"l\"|\"r\", unum 1..11, "
                                   f"\"(command)\"], got {json.dumps(item)}")
            parsed.append((SCRIPT_TEAMS[item[0]], item[1], item[2]))
        if out and cycle < out[-1].cycle:
            raise _fail(where, f"cycle {cycle} comes after cycle {out[-1].cycle}: keep lines in "
                               "cycle order")
        out.append(ScriptLine(cycle, list(trainer), parsed))
    return out


def load_script(path: str | Path) -> list[ScriptLine]:
    """Read and parse a scenario file."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScriptError(f"{p}: cannot read: {exc}") from None
    return parse_script(text, str(p))


def players_named(script: list[ScriptLine]) -> list[tuple[str, int]]:
    """The (team, unum) pairs a scenario names, in unum order per team (left first)."""
    named = {(team, unum) for line in script for team, unum, _ in line.commands}
    for line in script:
        for text in line.trainer:
            for team in ("l", "r", "left", "right"):
                for unum in range(1, 12):
                    if f"(player {team} {unum})" in text:
                        named.add((SCRIPT_TEAMS[team], unum))
    return sorted(named, key=lambda p: (p[0] != "left", p[1]))
