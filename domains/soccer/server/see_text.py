"""The ``see`` messages from vision's numbers: the structured dicts and the server's text.

:class:`~domains.soccer.server.vision.Vision` computes, for every viewer due a
see, the shown (viewer, object) pairs and their numbers (a :class:`Batch`);
this module builds each viewer's objects from them, as the structured dicts
(:func:`assemble`, layout in :mod:`domains.soccer.protocol.parse`) or straight
as the text :func:`~domains.soccer.protocol.render.render` would print for
those dicts (:func:`assemble_text`: text clients skip the dicts), and adds the
lines (:func:`see_messages`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from domains.soccer.server.field import LANDMARK_IS_GOAL, LANDMARK_NAMES
from domains.soccer.server.state import N_PLAYERS, N_TEAM

__all__ = ["Batch", "assemble", "assemble_text", "see_messages", "N_LAND", "I_BALL", "I_P0",
           "N_OBJ"]

N_LAND = len(LANDMARK_NAMES)
I_BALL = N_LAND  # object column of the ball
I_P0 = N_LAND + 1  # object column of player index 0
N_OBJ = N_LAND + 1 + N_PLAYERS

_BEHIND_NAMES = tuple("G" if g else "F" for g in LANDMARK_IS_GOAL) + ("B",) + ("P",) * N_PLAYERS

_NAMES = LANDMARK_NAMES + ("b",)


@dataclass
class Batch:
    """The shown (viewer, object) pairs of one batch as Python lists, for building the dicts."""

    viewer: list[int]
    obj: list[int]
    seen: list[bool]
    no_chg: list[bool]
    no_team: list[bool]
    dist: list[float]
    dist_k: list[int] | None  # dist as whole 0.1 m (None for Gaussian sees)
    deg: list[int]
    dchg: list[float]
    achg: list[float]
    body: list[int]
    head: list[int]
    point: list[int]
    point_of: list[bool]
    action: list[str | None]  # per player
    goalie: list[bool]  # per player
    teams: list[list[str | None]]  # per viewer, per player: the team name it sees


def assemble(b: Batch, nv: int) -> list[list[dict[str, Any]]]:
    """Each viewer's objects as dicts (flags, ball, players; :func:`see_messages` adds the lines)."""
    rows: list[list[dict[str, Any]]] = [[] for _ in range(nv)]
    action, goalie, teams = b.action, b.goalie, b.teams
    for j, o, seen, no_chg, no_team, dist, deg, dchg, achg, body, head, point, point_of in zip(
            b.viewer, b.obj, b.seen, b.no_chg, b.no_team, b.dist, b.deg, b.dchg, b.achg, b.body,
            b.head, b.point, b.point_of, strict=True):
        if not seen:
            rows[j].append({"name": _BEHIND_NAMES[o], "dist": dist, "dir": deg,
                            "dist_chg": None, "dir_chg": None})
        elif o < I_P0:
            if no_chg:
                rows[j].append({"name": _NAMES[o], "dist": dist, "dir": deg, "dist_chg": None, "dir_chg": None})
            else:
                rows[j].append({"name": _NAMES[o], "dist": dist, "dir": deg, "dist_chg": dchg, "dir_chg": achg})
        elif no_team:
            rows[j].append({"name": "p", "team": None, "unum": None, "goalie": False, "dist": dist,
                            "dir": deg, "dist_chg": None, "dir_chg": None, "body": None, "head": None,
                            "point": None, "action": None})
        else:
            p = o - I_P0
            if no_chg:
                rows[j].append({"name": "p", "team": teams[j][p], "unum": None, "goalie": False,
                                "dist": dist, "dir": deg, "dist_chg": None, "dir_chg": None,
                                "body": None, "head": None, "point": point if point_of else None,
                                "action": action[p]})
            else:
                rows[j].append({"name": "p", "team": teams[j][p], "unum": p % N_TEAM + 1,
                                "goalie": goalie[p], "dist": dist, "dir": deg, "dist_chg": dchg,
                                "dir_chg": achg, "body": body, "head": head,
                                "point": point if point_of else None, "action": action[p]})
    return rows


#: the text of each shown distance k * 0.1 m (k < 1300 covers every seen object) and direction
_DIST_TEXT = tuple(format(k / 10.0, "g") for k in range(1300))
_DEG_TEXT = tuple(str(d) for d in range(-180, 181))
_SEEN_HEAD = tuple(f"(({name}) " for name in _NAMES)
_BEHIND_HEAD = tuple(f"(({name}) " for name in _BEHIND_NAMES)


def _dist_texts(b: Batch) -> list[str]:
    """``%g`` of each shown distance; from the table when all are whole numbers of 0.1 m."""
    if b.dist_k is not None and (not b.dist_k or max(b.dist_k) < len(_DIST_TEXT)):
        return [_DIST_TEXT[k] for k in b.dist_k]
    return [format(x, "g") for x in b.dist]


def assemble_text(b: Batch, nv: int) -> list[list[str]]:
    """Each viewer's objects as the text :func:`~domains.soccer.protocol.render.render` prints
    for :func:`assemble`'s dicts, built straight from the batch (text clients skip the dicts)."""
    rows: list[list[str]] = [[] for _ in range(nv)]
    action, goalie, teams = b.action, b.goalie, b.teams
    dist_text = _dist_texts(b)
    deg_text = [_DEG_TEXT[d + 180] for d in b.deg]  # rint of a normalised angle: in [-180, 180]
    for j, o, seen, no_chg, no_team, dist, deg, dchg, achg, n in zip(
            b.viewer, b.obj, b.seen, b.no_chg, b.no_team, dist_text, deg_text, b.dchg, b.achg,
            range(len(dist_text)), strict=True):
        if not seen:
            rows[j].append(f"{_BEHIND_HEAD[o]}{dist} {deg})")
        elif o < I_P0:
            if no_chg:
                rows[j].append(f"{_SEEN_HEAD[o]}{dist} {deg})")
            else:
                rows[j].append(f"{_SEEN_HEAD[o]}{dist} {deg} {dchg:g} {achg:g})")
        elif no_team:
            rows[j].append(f"((p) {dist} {deg})")
        else:
            p = o - I_P0
            if no_chg:
                text = f'((p "{teams[j][p]}") {dist} {deg}'
            else:
                goalie_word = " goalie" if goalie[p] else ""
                text = (f'((p "{teams[j][p]}" {p % N_TEAM + 1}{goalie_word}) {dist} {deg}'
                        f" {dchg:g} {achg:g} {b.body[n]} {b.head[n]}")
            if b.point_of[n]:
                text += f" {b.point[n]}"
            if action[p] is not None:
                text += " " + action[p]
            rows[j].append(text + ")")
    return rows


def _line_dicts(lines: list[tuple[str, float, int]]) -> list[dict[str, Any]]:
    return [{"name": name, "dist": dist, "dir": deg, "dist_chg": None, "dir_chg": None}
            for name, dist, deg in lines]


def see_messages(b: Batch, nv: int, lines: list[list[tuple[str, float, int]]], time: int,
                 as_text: list[bool] | None) -> list[dict[str, Any] | str]:
    """Each viewer's see: its objects (``b``) and then its ``lines`` (name, dist, dir), as the
    structured dict, or as the text where ``as_text`` says so."""
    if not as_text or not any(as_text):
        return [{"type": "see", "time": time, "objects": row + _line_dicts(row_lines)}
                for row, row_lines in zip(assemble(b, nv), lines, strict=True)]
    texts = assemble_text(b, nv)
    dicts = assemble(b, nv) if not all(as_text) else None
    out: list[dict[str, Any] | str] = []
    for j, row_lines in enumerate(lines):
        if as_text[j]:
            parts = texts[j]
            parts.extend([f"(({name}) {dist:g} {deg})" for name, dist, deg in row_lines])
            out.append(" ".join([f"(see {time}", *parts]) + ")")
        else:
            assert dicts is not None
            out.append({"type": "see", "time": time,
                        "objects": dicts[j] + _line_dicts(row_lines)})
    return out
