"""``sense_body``: what a player feels of itself every cycle (``BodySenderPlayerV18``).

:func:`sense_body` returns the structured message (layout in
:mod:`domains.soccer.protocol.parse`); :func:`~domains.soccer.protocol.render.render`
prints it byte-identical to the server's::

    (sense_body 0 (view_mode high normal) (stamina 8000 1 130600) (speed 0 0) (head_angle 0)
     (kick 0) (dash 0) (turn 0) (say 0) (turn_neck 0) (catch 0) (move 0) (change_view 0)
     (change_focus 0) (arm (movable 0) (expires 0) (target 0 0) (count 0))
     (focus (target none) (count 0)) (tackle (expires 0) (count 0)) (collision none)
     (foul (charged 0) (card none)) (focus_point 0 0))

Values as the server computes them: speed ``Quantize(|v|, 0.01)`` and its
direction ``(int)deg(normalize(vel.th - body - neck))`` (truncated, printed
even at speed 0), ``head_angle (int)deg(neck)``, the arm's target relative to
the face rounded to 0.1 (direction then truncated), the focus point's distance
and direction in degrees.  Every float is rounded to the 6 significant digits
the text shows, so ``parse(render(x)) == x``.
"""

from __future__ import annotations

import math
import operator
from typing import Any

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.protocol.render import SENSE_BODY_COUNTS, as_shown
from domains.soccer.server.angles import RAD2DEG, normalize
from domains.soccer.server.state import (
    BALL_COLLIDE,
    C_ATTENTIONTO,
    C_POINTTO,
    C_TACKLE,
    COUNT_NAMES,
    N_PLAYERS,
    PLAYER_COLLIDE,
    POST_COLLIDE,
    QUALITY_HIGH,
    VIEW_WIDTH_NAMES,
    GameState,
    side_char,
    side_of,
    unum_of,
)

__all__ = ["sense_body", "sense_bodies", "arm_state", "arm_rel_dir"]

_BODY_COUNT_COLUMNS = tuple((name, COUNT_NAMES.index(name)) for name in SENSE_BODY_COUNTS)
#: the command counts' part of the text, and the counts it prints in order
_COUNTS_TEXT = "".join(f" ({name} %d)" for name in SENSE_BODY_COUNTS)
_counts_in_order = operator.itemgetter(*(k for _, k in _BODY_COUNT_COLUMNS))
_COLLISIONS = ((BALL_COLLIDE, "ball"), (PLAYER_COLLIDE, "player"), (POST_COLLIDE, "post"))


_COLLISION_BITS = BALL_COLLIDE | PLAYER_COLLIDE | POST_COLLIDE
#: texts of the part after the counts (arm, focus, tackle, collision, foul, focus point) by
#: their values; cleared when it grows past _TAILS_MAX
_TAILS: dict[tuple, str] = {}
_TAILS_MAX = 4096


def _tail_text(movable: int, expires: int, arm_dist: float, arm_dir: int, point_count: int,
               target: int, attention_count: int, tackle: int, tackle_count: int, flags: int,
               foul: int, card: str, fdist: float, fdir: float) -> str:
    focus = "none" if target < 0 else f"{side_char(side_of(target))} {unum_of(target)}"
    collided = "".join([f" ({name})" for bit, name in _COLLISIONS if flags & bit]) or " none"
    return (f" (arm (movable {movable}) (expires {expires})"
            f" (target {arm_dist:g} {arm_dir}) (count {point_count}))"
            f" (focus (target {focus}) (count {attention_count}))"
            f" (tackle (expires {tackle}) (count {tackle_count}))"
            f" (collision{collided})"
            f" (foul (charged {foul}) (card {card}))"
            f" (focus_point {fdist:g} {fdir * RAD2DEG:g}))")


def _head(x: float, y: float) -> float:
    return 0.0 if x == 0.0 and y == 0.0 else math.atan2(y, x)


def arm_state(params: ServerParams, state: GameState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per player: (pointing, cycles till movable, cycles till expiry), as ``Arm`` reports them.

    The arm's age is ``state.arm_timer`` (``Arm::M_timer``: 0 at a pointto, aged at every
    step): pointing while ``< point_to_duration``, movable once ``>= point_to_ban``.
    """
    timer = state.arm_timer
    pointing = timer < params.point_to_duration
    movable = np.maximum(0, params.point_to_ban - timer)
    expires = np.where(pointing, params.point_to_duration - timer, 0)
    return pointing, movable, expires


def arm_rel_dir(state: GameState) -> np.ndarray:
    """``Arm::getRelDir`` of every player: the head of its arm target seen from its own face (radians)."""
    s = state
    tx = s.arm_target[:, 0] - s.pos[:N_PLAYERS, 0]
    ty = s.arm_target[:, 1] - s.pos[:N_PLAYERS, 1]
    rot = -(s.body_committed + s.neck_committed)
    c, sn = np.cos(rot), np.sin(rot)
    rx, ry = tx * c - ty * sn, tx * sn + ty * c  # Vector2D::rotate(-orientation)
    return np.where((rx == 0.0) & (ry == 0.0), 0.0, np.arctan2(ry, rx))


def sense_body(params: ServerParams, state: GameState, i: int) -> dict[str, Any]:
    """Player ``i``'s ``sense_body`` now (sent every cycle right after the step)."""
    return sense_bodies(params, state, [i])[0]


def sense_bodies(params: ServerParams, state: GameState, players: list[int],
                 collisions: np.ndarray | None = None, text: list[bool] | None = None
                 ) -> list[dict[str, Any] | str]:
    """The ``sense_body`` of each of ``players`` now (one pass over the state's arrays).

    ``collisions`` (per player, state bits) replaces ``state.flags`` for the collision
    report: the server keeps its collision flags until after ``sense_body``, while the
    step's ``resetState`` clears the rcg state bits before it is sent.  Players
    whose ``text`` entry (indexed by player) is true get the message's text, as
    :func:`~domains.soccer.protocol.render.render` prints the dict; the others the dict.
    """
    s = state
    t = s.time
    pointing, movable, expires = (a.tolist() for a in arm_state(params, s))
    body_l, neck_l = s.body_committed.tolist(), s.neck_committed.tolist()
    vel_l, counts_l = s.vel.tolist(), s.counts.tolist()
    stamina_l, effort_l, capacity_l = s.stamina.tolist(), s.effort.tolist(), s.capacity.tolist()
    quality_l, width_l = s.view_quality.tolist(), s.view_width.tolist()
    attention_l = s.attention.tolist()
    flags_l = (s.flags if collisions is None else collisions).tolist()
    tackle_l, foul_l = s.tackle_cycles.tolist(), s.foul_cycles.tolist()
    red_l, yellow_l = s.red.tolist(), s.yellow.tolist()
    fdist_l, fdir_l = s.focus_dist.tolist(), s.focus_dir.tolist()
    out: list[dict[str, Any] | str] = []
    for i in players:
        body, neck = body_l[i], neck_l[i]
        vx, vy = vel_l[i]
        counts = counts_l[i]
        arm_dist, arm_dir = 0.0, 0
        if pointing[i]:
            tx = float(s.arm_target[i, 0] - s.pos[i, 0])
            ty = float(s.arm_target[i, 1] - s.pos[i, 1])
            c, sn = math.cos(-(body + neck)), math.sin(-(body + neck))
            rx, ry = tx * c - ty * sn, tx * sn + ty * c  # Vector2D::rotate(-orientation)
            arm_dist = round(math.sqrt(rx * rx + ry * ry) * 10.0) * 0.1
            arm_dir = int(round(_head(rx, ry) * RAD2DEG * 10.0) * 0.1)
        target = attention_l[i]
        flags = flags_l[i]
        quality = "high" if quality_l[i] == QUALITY_HIGH else "low"
        width = VIEW_WIDTH_NAMES[width_l[i]]
        speed = round(math.sqrt(vx * vx + vy * vy) / 0.01) * 0.01
        speed_dir = int(normalize(_head(vx, vy) - body - neck) * RAD2DEG)
        head_angle = int(neck * RAD2DEG)
        card = "red" if red_l[i] else "yellow" if yellow_l[i] > 0 else "none"
        if text is not None and text[i]:
            # the tail after the counts rarely changes from one cycle to the next: cached
            # (zeros keyed by their repr: -0.0 == 0.0 but prints differently)
            fdist, fdir = fdist_l[i], fdir_l[i]
            tail_values = (movable[i], expires[i], arm_dist, arm_dir, counts[C_POINTTO], target,
                           counts[C_ATTENTIONTO], tackle_l[i], counts[C_TACKLE],
                           flags & _COLLISION_BITS, foul_l[i], card, fdist, fdir)
            tail_key = (*tail_values, arm_dist or repr(arm_dist), fdist or repr(fdist),
                        fdir or repr(fdir))
            tail = _TAILS.get(tail_key)
            if tail is None:
                tail = _TAILS[tail_key] = _tail_text(*tail_values)
                if len(_TAILS) > _TAILS_MAX:
                    _TAILS.clear()
            out.append(
                f"(sense_body {t} (view_mode {quality} {width})"
                f" (stamina {stamina_l[i]:g} {effort_l[i]:g} {capacity_l[i]:g})"
                f" (speed {speed:g} {speed_dir}) (head_angle {head_angle})"
                + _COUNTS_TEXT % _counts_in_order(counts) + tail)
            continue
        out.append({
            "type": "sense_body",
            "time": t,
            "view_quality": quality,
            "view_width": width,
            "stamina": as_shown(stamina_l[i]),
            "effort": as_shown(effort_l[i]),
            "capacity": as_shown(capacity_l[i]),
            "speed": as_shown(speed),
            "speed_dir": speed_dir,
            "head_angle": head_angle,
            "counts": {name: counts[k] for name, k in _BODY_COUNT_COLUMNS},
            "arm": {"movable": int(movable[i]), "expires": int(expires[i]),
                    "dist": as_shown(arm_dist), "dir": arm_dir, "count": counts[C_POINTTO]},
            "focus": {"side": None if target < 0 else side_char(side_of(target)),
                      "unum": None if target < 0 else unum_of(target),
                      "count": counts[C_ATTENTIONTO]},
            "tackle": {"expires": tackle_l[i], "count": counts[C_TACKLE]},
            "collision": [name for bit, name in _COLLISIONS if flags & bit],
            "foul": {"charged": foul_l[i], "card": card},
            "focus_point": {"dist": as_shown(fdist_l[i]), "dir": as_shown(fdir_l[i] * RAD2DEG)},
        })
    return out
