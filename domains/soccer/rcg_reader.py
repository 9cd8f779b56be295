"""Reading text game logs (rcg v4-v6) as rcssmonitor and soccerwindow2 do.

:func:`read_rcg` accepts our logs and the reference server's: the header
(``ULG4``/``ULG5``/``ULG6``), ``server_param``/``player_param`` (values typed
by the parameter tables), ``player_type``, ``playmode``, ``team``, ``msg`` and
``show`` lines.  Within a show line the optional parts are optional as in
rcssmonitor's ``ParserV4``: the arm's point, ``(fp ...)``, the stamina
capacity, ``(f ...)`` (with or without the space librcsc omits) and the 12th
count.  JSON (``[``) and binary (v2/v3) logs are refused.  A bad line raises
:class:`RcgError` with the file and line number; nothing is guessed.
"""

from __future__ import annotations

import gzip
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from domains.soccer.params import PLAYER_PARAM_SPECS, SERVER_PARAM_SPECS
from domains.soccer.server.field import PLAYMODE_BY_NAME
from domains.soccer.server.hetero import PRINTED_FIELDS, HeteroType


class RcgError(ValueError):
    """A game log that cannot be read; the message names the file and line."""


@dataclass(frozen=True, slots=True)
class RcgPlayer:
    """One player of a show line; angles in degrees as logged, ``capacity`` ``None`` before v5."""

    side: str
    unum: int
    type_id: int
    state: int
    x: float
    y: float
    vx: float
    vy: float
    body: float
    neck: float
    point: tuple[float, float] | None
    view_quality: str
    view_width: float
    focus_dist: float
    focus_dir: float
    stamina: float
    effort: float
    recovery: float
    capacity: float | None
    focus: tuple[str, int] | None
    counts: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class RcgTeam:
    """A team line; names as written (``null`` for a missing team)."""

    time: int
    left: str
    right: str
    score_l: int
    score_r: int
    penalties: tuple[int, int, int, int] | None = None


@dataclass(frozen=True, slots=True)
class RcgShow:
    """One show line, with the play mode and team line in force when it was written."""

    time: int
    ball: tuple[float, float, float, float]
    players: tuple[RcgPlayer, ...]
    play_mode: str
    team: RcgTeam | None


@dataclass
class RcgLog:
    """A whole game log, records in file order per kind."""

    version: int
    server_params: dict[str, bool | int | float | str] = field(default_factory=dict)
    player_params: dict[str, bool | int | float | str] = field(default_factory=dict)
    player_types: list[HeteroType] = field(default_factory=list)
    shows: list[RcgShow] = field(default_factory=list)
    play_modes: list[tuple[int, str]] = field(default_factory=list)
    teams: list[RcgTeam] = field(default_factory=list)
    messages: list[tuple[int, int, str]] = field(default_factory=list)

    def arrays(self) -> dict[str, np.ndarray]:
        """The shows as arrays for learning: ``time`` (N,), ``ball`` (N, 4), ``pos``/``vel``
        (N, 22, 2), ``body``/``neck``/``stamina`` (N, 22) in log units (degrees), ``state`` and
        ``type_id`` (N, 22) ints, ``play_mode`` (N,) names."""
        players = np.array([[(p.x, p.y, p.vx, p.vy, p.body, p.neck, p.stamina, p.state, p.type_id)
                             for p in show.players] for show in self.shows]).reshape(-1, 22, 9)
        return {
            "time": np.array([show.time for show in self.shows], dtype=np.int64),
            "ball": np.array([show.ball for show in self.shows]).reshape(-1, 4),
            "pos": players[:, :, 0:2], "vel": players[:, :, 2:4],
            "body": players[:, :, 4], "neck": players[:, :, 5], "stamina": players[:, :, 6],
            "state": players[:, :, 7].astype(np.int64), "type_id": players[:, :, 8].astype(np.int64),
            "play_mode": np.array([show.play_mode for show in self.shows]),
        }


_N = r"([^\s()]+)"
_BALL = re.compile(rf"\(show (-?\d+) \(\(b\) {_N} {_N} {_N} {_N}\)")
_PLAYER = re.compile(
    rf" \(\((l|r) (\d+)\) (-?\d+) (0x[0-9a-fA-F]+|-?\d+) {_N} {_N} {_N} {_N} {_N} {_N}"
    rf"(?: {_N} {_N})? \(v ([hl]) {_N}\)(?: \(fp {_N} {_N}\))? \(s {_N} {_N} {_N}(?: {_N})?\)"
    rf"(?: ?\(f (l|r) (\d+)\))? \(c ((?:-?\d+ ){{10,11}}-?\d+)\)\)"
)
_END = re.compile(r"\)\s*\Z")
_PLAYMODE = re.compile(r"\(playmode (-?\d+) ([a-z_]+)\)\s*\Z")
_TEAM = re.compile(r"\(team (-?\d+) (\S+) (\S+) (-?\d+) (-?\d+)(?: (-?\d+) (-?\d+) (-?\d+) (-?\d+))?\)\s*\Z")
_MSG = re.compile(r'\(msg (-?\d+) (\d+) "(.*)"\)\s*\Z', re.S)
_PARAM = re.compile(r'\(([A-Za-z_0-9]+) ("[^"]*"|[^()\s]+)\)')
_INT = re.compile(r"[+-]?\d+\Z")
_KINDS = {s.name: s.kind for s in SERVER_PARAM_SPECS + PLAYER_PARAM_SPECS}


def _value(name: str, text: str) -> bool | int | float | str:
    if text.startswith('"'):
        return text[1:-1]
    kind = _KINDS.get(name)
    if kind is bool:
        return text not in ("0", "false")
    if kind is int or (kind is None and _INT.match(text)):
        return int(text)
    return float(text)


def _params(line: str, head: str) -> dict[str, bool | int | float | str]:
    body = line[len(head):]
    pairs = _PARAM.findall(body)
    if not line.rstrip().endswith(")") or (not pairs and body.strip() != ")"):
        raise ValueError(f"malformed {head.strip()[1:]}")
    return {name: _value(name, text) for name, text in pairs}


_TYPE_DEFAULTS = {"kick_power_rate": 0.027, "foul_detect_probability": 0.5,
                  "catchable_area_l_stretch": 1.0}


def _player_type(line: str) -> HeteroType:
    values = _params(line, "(player_type ")
    if "id" not in values:
        raise ValueError("player_type without (id N)")
    kwargs = {}
    for name in PRINTED_FIELDS:  # fields a pre-v14 or pre-v18 log lacks take their defaults
        if name in values:
            kwargs[name] = float(values[name])
        elif name in _TYPE_DEFAULTS:
            kwargs[name] = _TYPE_DEFAULTS[name]
        elif name in PRINTED_FIELDS[:11]:
            raise ValueError(f"player_type without {name}")
    return HeteroType(int(values["id"]), **kwargs)


def parse_show(line: str, play_mode: str = "", team: RcgTeam | None = None) -> RcgShow:
    """One ``(show ...)`` line; raises ``ValueError`` (one line) if it is malformed."""
    m = _BALL.match(line)
    if m is None:
        raise ValueError("malformed show line (time or ball)")
    t = int(m.group(1))
    ball = (float(m.group(2)), float(m.group(3)), float(m.group(4)), float(m.group(5)))
    pos = m.end()
    players = []
    for k in range(22):
        pm = _PLAYER.match(line, pos)
        if pm is None:
            raise ValueError(f"malformed show line at player {k + 1} of 22 (column {pos + 1})")
        g = pm.groups()
        state_text = g[3]
        players.append(RcgPlayer(
            g[0], int(g[1]), int(g[2]),
            int(state_text, 16) if state_text.startswith("0x") else int(state_text),
            float(g[4]), float(g[5]), float(g[6]), float(g[7]), float(g[8]), float(g[9]),
            (float(g[10]), float(g[11])) if g[10] is not None else None,
            g[12], float(g[13]),
            float(g[14]) if g[14] is not None else 0.0, float(g[15]) if g[15] is not None else 0.0,
            float(g[16]), float(g[17]), float(g[18]), float(g[19]) if g[19] is not None else None,
            (g[20], int(g[21])) if g[20] is not None else None,
            tuple(int(c) for c in g[22].split()),
        ))
        pos = pm.end()
    if _END.match(line, pos) is None:
        raise ValueError(f"show line does not end after 22 players (column {pos + 1})")
    return RcgShow(t, ball, tuple(players), play_mode, team)


def check_header(raw: bytes, where: str) -> int:
    """The version (4-6) of a text game log whose (uncompressed) bytes start with ``raw``;
    raises :class:`RcgError` for JSON, binary and non-rcg data."""
    if raw[:1] == b"[":
        raise RcgError(f"{where}: JSON game logs (game_log_version -1) are not supported")
    if raw[:3] != b"ULG":
        raise RcgError(f"{where}:1: not a game log (no ULG header)")
    if raw[3:4] not in (b"4", b"5", b"6"):
        raise RcgError(f"{where}:1: binary or unknown rcg version {raw[3:4]!r}; text v4-v6 only")
    return int(raw[3:4])


def read_lines(raw: bytes, where: str) -> RcgLog:
    """Parse the bytes of a game log; ``where`` names it in errors."""
    version = check_header(raw, where)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    log = RcgLog(version=version)
    mode, team = "", None
    for number, line in enumerate(text.split("\n"), start=1):
        if number == 1 or not line.strip():
            continue
        try:
            if line.startswith("(show "):
                log.shows.append(parse_show(line, mode, team))
            elif line.startswith("(playmode "):
                m = _PLAYMODE.match(line)
                if m is None or m.group(2) not in PLAYMODE_BY_NAME:
                    raise ValueError("malformed playmode line or unknown play mode")
                mode = m.group(2)
                log.play_modes.append((int(m.group(1)), mode))
            elif line.startswith("(team "):
                m = _TEAM.match(line)
                if m is None:
                    raise ValueError("malformed team line (needs 5 or 9 fields)")
                g = m.groups()
                pens = tuple(int(v) for v in g[5:]) if g[5] is not None else None
                team = RcgTeam(int(g[0]), g[1], g[2], int(g[3]), int(g[4]), pens)  # type: ignore[arg-type]
                log.teams.append(team)
            elif line.startswith("(msg "):
                m = _MSG.match(line)
                if m is None:
                    raise ValueError('malformed msg line (needs (msg T BOARD "TEXT"))')
                log.messages.append((int(m.group(1)), int(m.group(2)), m.group(3)))
            elif line.startswith("(server_param "):
                log.server_params = _params(line, "(server_param ")
            elif line.startswith("(player_param "):
                log.player_params = _params(line, "(player_param ")
            elif line.startswith("(player_type "):
                log.player_types.append(_player_type(line))
            else:
                raise ValueError(f"unknown record {line[:20]!r}")
        except ValueError as exc:
            raise RcgError(f"{where}:{number}: {exc}") from None
    return log


def read_rcg(path: str | os.PathLike) -> RcgLog:
    """Read a text game log (``ULG4``-``ULG6``, plain or gzipped) into an :class:`RcgLog`."""
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise RcgError(f"{p}: cannot read: {exc.strerror}") from None
    if raw[:2] == b"\x1f\x8b":
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError) as exc:
            raise RcgError(f"{p}: corrupt gzip data: {exc}") from None
    return read_lines(raw, str(p))
