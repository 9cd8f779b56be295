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


def _read_bytes(p: Path) -> bytes:
    """The log's bytes, gunzipped if gzipped; a one-line :class:`RcgError` naming the file."""
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise RcgError(f"{p}: cannot read: {exc.strerror}") from None
    if raw[:2] == b"\x1f\x8b":
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError) as exc:
            raise RcgError(f"{p}: corrupt gzip data: {exc}") from None
    return raw


def read_rcg(path: str | os.PathLike) -> RcgLog:
    """Read a text game log (``ULG4``-``ULG6``, plain or gzipped) into an :class:`RcgLog`."""
    p = Path(path)
    raw = _read_bytes(p)
    return read_lines(raw, str(p))


@dataclass(frozen=True, eq=False)
class RcgTracks:
    """What a coach learning from a game needs of its log, as arrays (one row per show line).

    ``time`` (N,) cycles; ``ball`` (N, 2) and ``pos`` (N, 22, 2) positions (players ``l 1``
    .. ``l 11``, ``r 1`` .. ``r 11``); ``play_mode`` (N,) the mode in force; ``score`` (N, 2)
    left and right goals in force; ``teams`` the left and right names of the last team line
    (``None`` before one); ``server_params`` the header's ``server_param`` values (empty if
    it has none).
    """

    path: str
    time: np.ndarray
    ball: np.ndarray
    pos: np.ndarray
    play_mode: np.ndarray
    score: np.ndarray
    teams: tuple[str | None, str | None]
    server_params: dict[str, bool | int | float | str] = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.time.size)


_WIDTH = 10  # longest number the scan reads ("-52.5" is 5; quantised to 0.0001 they stay short)
_SPACE, _NL, _PAREN, _DOT, _MINUS, _ZERO = 32, 10, 40, 46, 45, 48
_POW10 = 10.0 ** np.arange(_WIDTH)


#: place values of the digit columns of a right-aligned number, by column of its dot + 1
#: (row 0: no dot): a digit's weight is 10 ** (its distance from the right end), one less left
#: of the dot, and the dot's own column weighs nothing
_PLACES = np.array([[0.0 if col == dot else 10.0 ** (_WIDTH - 1 - col - (col < dot))
                     for col in range(_WIDTH)] for dot in range(-1, _WIDTH)])
_PLACES[0] = 10.0 ** (_WIDTH - 1 - np.arange(_WIDTH))


def _rows(buf: np.ndarray, at: np.ndarray, width: int) -> np.ndarray:
    """``buf[at[i] : at[i] + width]`` for each ``i``, as one (len(at), width) array."""
    return np.lib.stride_tricks.sliding_window_view(buf, width)[at]


def _decimals(buf: np.ndarray, start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """The decimal numbers ``buf[start:end]`` (optional ``-``, digits, optional ``.``), exactly
    as ``float`` reads them; ``ValueError`` for anything else."""
    length = end - start
    if length.size == 0:
        return np.zeros(0)
    if length.min() < 1 or length.max() > _WIDTH or end.min() < _WIDTH:
        raise ValueError("number width")
    # each number right-aligned in _WIDTH columns; digits 0-9, "." is -2, "-" is -3
    ch = _rows(buf, end - _WIDTH, _WIDTH).astype(np.int8) - _ZERO
    ch[np.arange(_WIDTH)[None, :] < (_WIDTH - length)[:, None]] = 0
    lead = _WIDTH - length
    rows = np.arange(ch.shape[0])
    neg = ch[rows, lead] == _MINUS - _ZERO
    ch[rows[neg], lead[neg]] = 0
    dot = ch == _DOT - _ZERO
    n_dots = dot.sum(axis=1)
    if (n_dots > 1).any() or ((ch < 0) & ~dot).any() or (ch > 9).any():
        raise ValueError("not a decimal")
    dot_col = np.where(n_dots == 1, np.argmax(dot, axis=1), -1)
    mantissa = np.einsum("ij,ij->i", np.where(dot, 0, ch).astype(np.float64), _PLACES[dot_col + 1])
    decimals = np.where(dot_col >= 0, _WIDTH - 1 - dot_col, 0)
    value = mantissa / _POW10[decimals]  # two exact numbers, one rounding: what float() gives
    return np.where(neg, -value, value)


def _window_fields(buf: np.ndarray, at: np.ndarray, fields: tuple[int, ...],
                   width: int = 40) -> list[np.ndarray]:
    """The numbers just after the ``k``-th space following each position ``at``, for each
    ``k`` in ``fields``, looked for in the ``width`` bytes from ``at``."""
    spaces = np.flatnonzero(_rows(buf, at, width) == _SPACE)  # row * width + col
    first = np.searchsorted(spaces, np.arange(at.size) * width)
    need = max(fields) + 1
    if at.size and (np.append(first[1:], spaces.size) - first).min() < need:
        raise ValueError("record too short")
    cols = spaces - np.repeat(np.arange(at.size) * width, np.diff(np.append(first, spaces.size)))
    return [_decimals(buf, at + cols[first + k - 1] + 1, at + cols[first + k]) for k in fields]


def _scan_shows(raw: bytes) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, list[int]]:
    """Line starts of the show lines, their times, the ball's and the players' positions, and
    the line starts of the playmode and team lines."""
    size = len(raw)
    buf = np.frombuffer(raw + b"\n" * 64, dtype=np.uint8)  # padded: look-aheads stay inside
    starts = np.flatnonzero(buf[:size] == _NL) + 1
    starts = starts[starts < size]
    # every line a whole record: "(" ... ")" (a cut or corrupted file fails here)
    ends = np.append(starts[1:] - 1, size - raw.endswith(b"\n"))
    lines = np.flatnonzero(ends > starts)
    last = ends[lines] - 1
    last = np.where(buf[last] == 13, last - 1, last)  # CRLF
    if (buf[starts[lines]] != _PAREN).any() or (buf[last] != ord(")")).any():
        raise ValueError("not a whole record")
    first = buf[starts + 1]
    others = starts[((first == ord("p")) & (buf[starts + 2] == ord("l"))
                     & (buf[starts + 5] == ord("m"))) | (first == ord("t"))].tolist()
    is_show = (first == ord("s")) & (buf[starts + 2] == ord("h")) & (buf[starts + 5] == _SPACE)
    show, show_end = starts[is_show], ends[is_show]
    # "(show T ((b) X Y ...": T after the 1st space, X after the 3rd, Y after the 4th
    times, bx, by = _window_fields(buf, show, (1, 3, 4))
    # a player's record opens with "((l " or "((r "; "((l U) TYPE STATE X Y ...": X, Y after
    # the 4th and 5th space
    parens = np.flatnonzero(buf[:size] == _PAREN)
    opens = parens[:-1][np.diff(parens) == 1]
    opens = opens[((buf[opens + 2] == ord("l")) | (buf[opens + 2] == ord("r")))
                  & (buf[opens + 3] == _SPACE)]
    owner = np.searchsorted(show, opens, side="right") - 1
    ok = owner >= 0
    ok[ok] = opens[ok] < show_end[owner[ok]]
    opens, owner = opens[ok], owner[ok]
    if opens.size != 22 * show.size or (np.bincount(owner, minlength=show.size) != 22).any():
        raise ValueError("not 22 players per show line")
    px, py = _window_fields(buf, opens, (4, 5))
    if (times != np.rint(times)).any():
        raise ValueError("time")
    return (show, times.astype(np.int64), np.stack([bx, by], axis=1),
            np.stack([px, py], axis=1).reshape(-1, 22, 2), others)


def read_rcg_tracks(path: str | os.PathLike) -> RcgTracks:
    """The ball and player tracks of a text game log (``ULG4``-``ULG6``, plain or gzipped).

    A fast path for learning from many games: the show lines are scanned with numpy for
    the ball's and the players' positions only (a full game in a tenth of :func:`read_rcg`'s
    time); play modes and team lines are read as :func:`read_rcg` reads them.  Whenever the
    scan does not account for every show line exactly -- 22 players each, every number a
    plain decimal -- the log is read by :func:`read_rcg`'s strict parser instead, so a
    malformed log's :class:`RcgError` names the file and line just as it would there.
    """
    p = Path(path)
    raw = _read_bytes(p)
    check_header(raw, str(p))
    try:
        show, times, ball, pos, others = _scan_shows(raw)
        modes: list[str] = [""]
        scores: list[tuple[int, int]] = [(0, 0)]
        mode_marks: list[int] = [-1]
        score_marks: list[int] = [-1]
        teams: tuple[str | None, str | None] = (None, None)
        for at in others:
            end = raw.find(b"\n", at)
            line = raw[at:end if end >= 0 else len(raw)].decode("latin-1")
            if line.startswith("(playmode "):
                pm = _PLAYMODE.match(line)
                if pm is None or pm.group(2) not in PLAYMODE_BY_NAME:
                    raise ValueError("playmode")
                modes.append(pm.group(2))
                mode_marks.append(at)
            else:
                tm = _TEAM.match(line)
                if tm is None:
                    raise ValueError("team")
                teams = (tm.group(2), tm.group(3))
                scores.append((int(tm.group(4)), int(tm.group(5))))
                score_marks.append(at)
        mode_at = np.searchsorted(np.array(mode_marks), show, side="right") - 1
        score_at = np.searchsorted(np.array(score_marks), show, side="right") - 1
        params: dict[str, bool | int | float | str] = {}
        at = raw.find(b"\n(server_param ")
        if at >= 0:
            end = raw.find(b"\n", at + 1)
            params = _params(raw[at + 1:end if end >= 0 else len(raw)].decode("latin-1"),
                             "(server_param ")
    except ValueError:
        read_rcg(p)  # raises the error with its line; a log it accepts is scanned wrongly here
        raise RcgError(f"{p}: show lines this reader's scan cannot follow") from None
    return RcgTracks(str(p), times, ball, pos, np.array(modes, dtype=object)[mode_at],
                     np.array(scores, dtype=np.int64).reshape(-1, 2)[score_at], teams, params)
