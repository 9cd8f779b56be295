"""The online coach's view of the whole field: ``(see_global T ...)`` and ``(ok look T ...)``.

As ``VisualSenderCoachV13`` with the v14 coach serializer writes them: the goals
(``g r`` then ``g l``), the ball, then every enabled player (L1..11, R1..11) with
unquantised position and velocity (``%g``), body and neck as rounded degrees,
``POINTDIR`` (rounded, no noise) while the arm points, ``t`` (tackling), else ``k``
(kicked in the last step), else ``f`` (foul charged; never in the pointing form),
then ``y``/``r`` for a card.  ``look`` uses the v8 player form: ``t`` only, no cards.
The opponents' team name is ``fixed_teamname_l/r`` when set.  Layout of the dict:
:mod:`domains.soccer.protocol.parse`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.protocol.render import as_shown
from domains.soccer.server.angles import RAD2DEG, normalize_array
from domains.soccer.server.body import arm_rel_dir, arm_state
from domains.soccer.server.field import PITCH_HALF_LENGTH
from domains.soccer.server.state import BALL, LEFT, N_TEAM, RED_CARD, SIDES, YELLOW_CARD, GameState

__all__ = ["global_view"]


def global_view(params: ServerParams, state: GameState, kind: str = "see_global",
                t: int | None = None, side: int = 0) -> dict[str, Any]:
    """The coach's ``see_global`` (or ``look``) now; ``side`` is the coach's (0: neutral)."""
    s = state
    time = s.time if t is None else t
    objects: list[dict[str, Any]] = [
        {"name": "g r", "x": PITCH_HALF_LENGTH, "y": 0.0},
        {"name": "g l", "x": -PITCH_HALF_LENGTH, "y": 0.0},
    ]
    bx, by = s.pos[BALL].tolist()
    bvx, bvy = s.vel[BALL].tolist()
    objects.append({"name": "b", "x": as_shown(bx), "y": as_shown(by), "vx": as_shown(bvx), "vy": as_shown(bvy)})
    idx = np.flatnonzero(s.enabled).tolist()
    if not idx:
        return {"type": kind, "time": time, "objects": objects}
    pointing = arm_state(params, s)[0]
    kin = np.concatenate((s.pos[idx], s.vel[idx]), axis=1).tolist()
    body = np.rint(s.body_committed[idx] * RAD2DEG).astype(np.int64).tolist()
    neck = np.rint(s.neck_committed[idx] * RAD2DEG).astype(np.int64).tolist()
    arm = (arm_rel_dir(s) + s.neck_committed + s.body_committed)[idx]
    pdir = np.rint(normalize_array(arm) * RAD2DEG).astype(np.int64).tolist()
    names = s.team_names
    fixed = (params.fixed_teamname_l or names[0], params.fixed_teamname_r or names[1])
    for n, p in enumerate(idx):
        pside = int(SIDES[p])
        k_side = 0 if pside == LEFT else 1
        team = names[k_side] if side == 0 or pside == side else fixed[k_side]
        x, y, vx, vy = kin[n]
        tackling = s.tackle_cycles[p] > 0
        if kind == "look":
            action = "t" if tackling else None
            card = None
        else:
            action = ("t" if tackling else "k" if s.kick_cycles[p] >= 0
                      else "f" if s.foul_cycles[p] > 0 and not pointing[p] else None)
            flags = int(s.flags[p])
            card = ("r" if s.red[p] or flags & RED_CARD
                    else "y" if s.yellow[p] > 0 or flags & YELLOW_CARD else None)
        objects.append({
            "name": "p", "team": team, "unum": p % N_TEAM + 1, "goalie": bool(s.goalie[p]),
            "x": as_shown(x), "y": as_shown(y), "vx": as_shown(vx), "vy": as_shown(vy), "body": body[n], "neck": neck[n],
            "point": pdir[n] if pointing[p] else None, "action": action, "card": card,
        })
    return {"type": kind, "time": time, "objects": objects}
