"""The game log: rcg version 6 exactly as rcssserver 19 writes it, and a reader for it.

Writing (``Logger`` in ``src/logger.cpp``, ``InitSenderLoggerV6``,
``DispSenderLoggerV4`` and ``SerializerMonitorStdv5``):

* header ``ULG6``, ``(server_param ...)`` with all 204 parameters,
  ``(player_param ...)``, one ``(player_type ...)`` per type;
* per cycle, nothing in ``before_kick_off`` and one last cycle at
  ``time_over``; before a show line ``(playmode T NAME)`` when the mode
  changed and ``(team T L R SL SR[ PSL PML PSR PMR])`` when names, scores or
  penalties changed; the show line with positions and velocities quantised to
  0.0001, angles (degrees) to 0.001, stamina unquantised, the state in hex
  (``0x1``, but ``0``), the arm's point only while pointing, ``(f SIDE UNUM)``
  only with an attention target, 12 command counts;
* ``(msg T BOARD "TEXT")`` lines (:meth:`RcgWriter.write_msg`), and at the end
  the ``(result ...)`` message and a final team line.

The file is written as ``incomplete.rcg`` in the log directory and renamed
when closed to ``strftime(log_date_format)`` + ``LEFT_SCORE-vs-RIGHT_SCORE.rcg``
(``null`` for a missing team), as the server does; with ``fixed`` (the
server's ``game_log_fixed``) it is ``game_log_fixed_name.rcg`` from the start
and never renamed.  mpades worlds use the fixed name and pass ``start_time``
so that runs are deterministic; the server takes the wall clock.

:func:`read_rcg` reads our files and the reference server's (v4-v6 text logs,
optionally gzipped) into :class:`RcgLog`; a malformed line raises
:class:`RcgError` naming the line.
"""

from __future__ import annotations

import gzip
import io
import math
import os
from collections.abc import Sequence
from datetime import datetime
from pathlib import Path
from typing import IO

import numpy as np

from domains.soccer.params import PlayerParams, ServerParams
from domains.soccer.protocol.init_msgs import player_param_msg, player_type_msg, server_param_msg
from domains.soccer.protocol.numbers import deg2rad, quantize, rad2deg
from domains.soccer.rcg_reader import RcgError, RcgLog, RcgPlayer, RcgShow, RcgTeam, read_rcg
from domains.soccer.server.body import arm_state
from domains.soccer.server.field import PlayMode
from domains.soccer.server.hetero import HeteroType
from domains.soccer.server.state import (
    BALL,
    N_PLAYERS,
    N_TEAM,
    QUALITY_HIGH,
    SIDES,
    STAND,
    UNUMS,
    VIEW_NARROW,
    VIEW_NORMAL,
    VIEW_WIDE,
    GameState,
)

MSG_BOARD, LOG_BOARD = 1, 2
PREC, DPREC = 0.0001, 0.001
DEF_NAME = "incomplete"

_PLAYER_FMT = [
    f"(({'l' if i < N_TEAM else 'r'} {i % N_TEAM + 1}) %d %s %g %g %g %g %g %g%s (v %s) (fp %g %g) "
    "(s %g %g %g %g)%s (c %d %d %d %d %d %d %d %d %d %d %d %d))"
    for i in range(N_PLAYERS)
]
_SHOW_FMT = "(show %d ((b) %g %g %g %g) " + " ".join(_PLAYER_FMT) + ")\n"
_FOCUS_STR = [f" (f {'l' if j < N_TEAM else 'r'} {j % N_TEAM + 1})" for j in range(N_PLAYERS)] + [""]
#: off-pitch spot of every disabled player (Player::Player, Player::disable): x = -3*unum*side, y = -37
UNCONNECTED_POS = np.stack([-3.0 * UNUMS * SIDES, np.full(N_PLAYERS, -37.0)], axis=1)


_SYNCH_FACTOR = {VIEW_NARROW: 2.0 / 3.0, VIEW_NORMAL: 4.0 / 3.0, VIEW_WIDE: 6.0 / 3.0}


def visible_angle_text(visible_angle_param: float, width: int, synch: bool) -> str:
    """``Quantize(Rad2Deg(visible_angle), 0.001)`` for a view width as ``Player::synch_see`` /
    ``change_view`` set it: in synch-see mode (v18+ clients) 2/3, 4/3, 6/3 of the
    ``visible_angle`` parameter for narrow, normal, wide; otherwise 1/2, 1, 2."""
    base = deg2rad(visible_angle_param)
    if synch:
        angle = base * _SYNCH_FACTOR[width]
    else:
        angle = base / 2.0 if width == VIEW_NARROW else base if width == VIEW_NORMAL else base * 2.0
    return f"{quantize(rad2deg(angle), DPREC):g}"


def team_name_score(names: tuple[str, str], scores: tuple[int, int],
                    coach_names: tuple[str, str] = ("", ""),
                    penalties: tuple[int, int, int, int] = (0, 0, 0, 0)) -> str:
    """``LEFT[_COACH]_SCORE[_PEN[w]]-vs-RIGHT...`` (``Logger::renameLogs``; ``null`` for no team).

    ``penalties`` is (score_l, miss_l, score_r, miss_r); the penalty part appears when the
    scores are level and both teams took penalties."""
    taken_l, taken_r = penalties[0] + penalties[1], penalties[2] + penalties[3]
    add_pen = scores[0] == scores[1] and taken_l > 0 and taken_r > 0
    parts = []
    for k in (0, 1):
        if not names[k]:
            parts.append("null")
            continue
        text = names[k] + "_" + (coach_names[k] + "_" if coach_names[k] else "") + str(scores[k])
        if add_pen:
            pen, other = penalties[2 * k], penalties[2 - 2 * k]
            text += f"_{pen}" + ("w" if pen > other else "")
        parts.append(text)
    return "-vs-".join(parts)


def state_name_score(state: GameState, coach_names: tuple[str, str] = ("", "")) -> str:
    """:func:`team_name_score` of a game state."""
    names = (state.team_names[0] or "", state.team_names[1] or "")
    score = (int(state.score[0]), int(state.score[1]))
    pens = tuple(int(v) for v in state.penalties)
    return team_name_score(names, score, coach_names, pens)  # type: ignore[arg-type]


def open_log_file(directory: str | os.PathLike, stem: str, suffix: str,
                  compression: int) -> tuple[Path, IO[str]]:
    """Create ``directory/stem+suffix`` (``.gz`` added and gzip used when ``compression > 0``)."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / (stem + suffix)
    if compression > 0:
        path = path.with_name(path.name + ".gz")
        raw = gzip.open(path, "wb", compresslevel=compression)
        return path, io.TextIOWrapper(raw, encoding="utf-8", newline="\n")
    return path, open(path, "w", encoding="utf-8", newline="\n")  # noqa: SIM115


def rename_log_file(path: Path, state: GameState, coach_names: tuple[str, str], suffix: str,
                    start_time: datetime, date_format: str | None) -> Path:
    """Rename a closed ``incomplete`` log to ``[DATE]LEFT_S-vs-RIGHT_S`` + suffix (``renameLogs``)."""
    tns = state_name_score(state, coach_names)
    dated = start_time.strftime(date_format) if date_format is not None else ""
    new = path.with_name(dated + tns + suffix + (".gz" if path.suffix == ".gz" else ""))
    os.replace(path, new)
    return new


def _cpp_quoted(text: str) -> str:
    """``std::quoted`` output: in double quotes, with ``\\`` and ``"`` escaped."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def team_graphic_text(side: str, x: int, y: int, xpm: Sequence[str]) -> str:
    """``(team_graphic_l (X Y "W H C CPP" "colour" ... "row" ...)`` (``serializeTeamGraphic``):
    the XPM header normalised to four integers, tabs turned into spaces, each line quoted.
    The server opens two parentheses and closes one; so does this text."""
    head = " ".join(str(int(v)) for v in xpm[0].split()[:4])
    lines = [head, *xpm[1:]]
    body = " ".join(_cpp_quoted(line.replace("\t", " ")) for line in lines)
    return f"(team_graphic_{side} ({x} {y} {body})"


def team_line(state: GameState) -> str:
    """``(team T L R SL SR[ PSL PML PSR PMR])`` (``SerializerMonitorStdv3::serializeTeam``)."""
    left, right = (n or "null" for n in state.team_names)
    s = state.score
    text = f"(team {state.time} {left} {right} {int(s[0])} {int(s[1])}"
    p = state.penalties
    if p[0] + p[1] > 0 or p[2] + p[3] > 0:
        text += f" {int(p[0])} {int(p[1])} {int(p[2])} {int(p[3])}"
    return text + ")"


class RcgWriter:
    """Writes one game's ``.rcg`` (v6); see the module docstring.

    ``target`` is the log directory (the server's ``game_log_dir``) or an open text
    stream (then nothing is renamed).  ``fixed`` overrides ``game_log_fixed``;
    ``start_time`` (default: now) dates the file name and the result message.
    ``synch`` says per player whether it is in synch-see mode (protocol 18+, the
    default), which sets the visible angle shown for its view width.
    """

    def __init__(
        self,
        target: str | os.PathLike | IO[str],
        server_params: ServerParams,
        player_params: PlayerParams,
        types: list[HeteroType],
        *,
        fixed: bool | None = None,
        start_time: datetime | None = None,
        synch: bool | np.ndarray = True,
    ) -> None:
        self.sp = server_params
        self.start_time = start_time or datetime.now()
        self.synch = np.broadcast_to(np.asarray(synch, dtype=bool), (N_PLAYERS,)).copy()
        self.fixed = server_params.game_log_fixed if fixed is None else fixed
        self.path: Path | None = None
        self._owns = isinstance(target, str | os.PathLike)
        if self._owns:
            stem = server_params.game_log_fixed_name if self.fixed else DEF_NAME
            self.path, self._out = open_log_file(target, stem, ".rcg",  # type: ignore[arg-type]
                                                 server_params.game_log_compression)
        else:
            self._out = target  # type: ignore[assignment]
        self._last_mode: PlayMode = PlayMode.null
        self._last_team: tuple = ("", "", 0, 0, 0, 0)  # the server starts from empty names
        self._wrote_final = False
        self._closed = False
        va = server_params.visible_angle
        self._view_text = {(q, w, s): ("h " if q == QUALITY_HIGH else "l ") + visible_angle_text(va, w, s)
                           for q in (0, 1) for w in (0, 1, 2) for s in (False, True)}
        self._unconnected_view = "h " + visible_angle_text(va, VIEW_NORMAL, False)
        # per player: x y vx vy body neck, focus dist dir, 4 stamina values
        self._matrix = np.empty((N_PLAYERS, 12))
        out = self._out
        out.write("ULG6\n")
        out.write(server_param_msg(server_params) + "\n")
        out.write(player_param_msg(player_params) + "\n")
        for t in types:
            out.write(player_type_msg(t) + "\n")
        out.flush()

    # --- per cycle -------------------------------------------------------------------------------

    def write_cycle(self, state: GameState) -> bool:
        """The cycle's records (``Logger::writeGameLog``); returns whether anything was written."""
        mode = state.play_mode
        if mode == PlayMode.before_kick_off:
            return False
        if mode == PlayMode.time_over:
            if self._wrote_final:
                return False
            self._wrote_final = True
        out = self._out
        if mode != self._last_mode:
            self._last_mode = mode
            out.write(f"(playmode {state.time} {mode.text})\n")
        p = state.penalties
        team_key = (state.team_names[0] or "", state.team_names[1] or "", int(state.score[0]),
                    int(state.score[1]), int(p[0] + p[1]), int(p[2] + p[3]))
        if team_key != self._last_team:
            self._last_team = team_key
            out.write(team_line(state) + "\n")
        out.write(self.show_line(state))
        out.flush()
        return True

    def show_line(self, state: GameState) -> str:
        """The ``(show ...)`` line of ``state`` (with its newline)."""
        enabled = state.enabled
        m = self._matrix
        type_ids = state.type_id.tolist()
        en_col = enabled[:, None]
        m[:, 0:2] = np.rint(np.where(en_col, state.pos[:N_PLAYERS], UNCONNECTED_POS) / PREC) * PREC
        m[:, 2:4] = np.rint(np.where(en_col, state.vel[:N_PLAYERS], 0.0) / PREC) * PREC
        m[:, 4] = np.rint(state.body_committed * 180.0 / math.pi / DPREC) * DPREC
        m[:, 5] = np.rint(state.neck_committed * 180.0 / math.pi / DPREC) * DPREC
        m[:, 6] = np.rint(state.focus_dist / PREC) * PREC
        m[:, 7] = np.rint(state.focus_dir * 180.0 / math.pi / PREC) * PREC
        m[:, 8] = state.stamina
        m[:, 9] = state.effort
        m[:, 10] = state.recovery
        m[:, 11] = state.capacity
        rows = m.tolist()
        counts = state.counts.tolist()  # ints: %d prints them faster than floats
        flags = state.flags.tolist()
        att = np.where(enabled & (state.attention >= 0), state.attention, N_PLAYERS).tolist()
        quality, width, synch = state.view_quality.tolist(), state.view_width.tolist(), self.synch.tolist()
        en = enabled.tolist()
        pointing = arm_state(self.sp, state)[0].tolist()
        ball = np.rint(np.concatenate([state.pos[BALL], state.vel[BALL]]) / PREC) * PREC
        values: list = [state.time, *ball.tolist()]
        view_text, focus_text = self._view_text, _FOCUS_STR
        for i in range(N_PLAYERS):
            r = rows[i]
            arm = ""
            if pointing[i]:
                ax, ay = state.arm_target[i].tolist()
                arm = f" {quantize(ax, PREC):g} {quantize(ay, PREC):g}"
            view = view_text[(quality[i], width[i], synch[i])] if en[i] else self._unconnected_view
            f = flags[i]
            values += (type_ids[i], hex(f) if f else "0", *r[0:6], arm, view, *r[6:12],
                       focus_text[att[i]], *counts[i])
        return _SHOW_FMT % tuple(values)

    def write_msg(self, time: int, text: str, board: int = MSG_BOARD) -> None:
        """``(msg T BOARD "TEXT")`` with newlines turned into spaces (``DispSenderLoggerV4::sendMsg``)."""
        self._out.write(f'(msg {time} {board} "{text.replace(chr(10), " ")}")\n')

    def write_team_graphic(self, time: int, side: str, x: int, y: int, xpm: Sequence[str]) -> None:
        """A team-graphic tile as the forced message the server logs for it (see
        :func:`team_graphic_text`)."""
        self.write_msg(time, team_graphic_text(side, x, y, xpm))

    # --- the end ---------------------------------------------------------------------------------

    def close(self, state: GameState, coach_names: tuple[str, str] = ("", "")) -> Path | None:
        """The result message, the tail team line, and the rename (``Logger::close``).

        Returns the final path (``None`` for a stream).  Closing twice does nothing."""
        if self._closed:
            return self.path
        self._closed = True
        tns = state_name_score(state, coach_names)
        self.write_msg(state.time, f"(result {self.start_time.strftime('%Y%m%d%H%M')} {tns})")
        self._out.write(team_line(state) + "\n")
        self._out.flush()
        if not self._owns:
            return None
        self._out.close()
        if not self.fixed and self.path is not None:
            date_format = self.sp.log_date_format if self.sp.game_log_dated else None
            self.path = rename_log_file(self.path, state, coach_names, ".rcg", self.start_time,
                                        date_format)
        return self.path


def state_from_show(show: RcgShow, play_mode: PlayMode = PlayMode.play_on) -> GameState:
    """A :class:`GameState` whose show line is ``show``: angles back in radians, players with
    the STAND bit enabled (the server sets it on every connected player), view widths from
    the synch-see visible angles 60/120/180."""
    widths = {60.0: VIEW_NARROW, 120.0: VIEW_NORMAL, 180.0: VIEW_WIDE}
    s = GameState(time=show.time, play_mode=play_mode)
    s.pos[BALL], s.vel[BALL] = show.ball[:2], show.ball[2:]
    for i, p in enumerate(show.players):
        s.enabled[i] = bool(p.state & STAND)
        s.type_id[i], s.flags[i] = p.type_id, p.state
        s.pos[i], s.vel[i] = (p.x, p.y), (p.vx, p.vy)
        s.body_committed[i] = s.body[i] = deg2rad(p.body)
        s.neck_committed[i] = s.neck[i] = deg2rad(p.neck)
        s.view_width[i] = widths.get(p.view_width, VIEW_NORMAL)
        s.view_quality[i] = QUALITY_HIGH if p.view_quality == "h" else 0
        s.focus_dist[i], s.focus_dir[i] = p.focus_dist, deg2rad(p.focus_dir)
        s.stamina[i], s.effort[i], s.recovery[i] = p.stamina, p.effort, p.recovery
        if p.capacity is not None:
            s.capacity[i] = p.capacity
        if p.focus is not None:
            s.attention[i] = (0 if p.focus[0] == "l" else N_TEAM) + p.focus[1] - 1
        s.counts[i, : len(p.counts)] = p.counts
        if p.point is not None:
            s.arm_timer[i], s.arm_target[i] = 0, p.point  # pointed this cycle
    return s


__all__ = ["state_from_show", "RcgWriter", "RcgError", "RcgLog", "RcgPlayer", "RcgShow", "RcgTeam", "read_rcg",
           "team_line", "team_name_score", "team_graphic_text", "visible_angle_text", "MSG_BOARD", "LOG_BOARD"]
