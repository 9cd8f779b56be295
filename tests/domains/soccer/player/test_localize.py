"""Self-localisation against the server's own see: the error stays within what the
quantisation of distances and directions allows."""

from __future__ import annotations

import math

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.player.field import landmarks_for
from domains.soccer.player.localize import localize
from domains.soccer.server.state import LEFT, RIGHT, GameState, player_index
from domains.soccer.server.vision import Vision

_W_REL = (0.01 / math.sqrt(12.0)) ** 2 + (math.radians(1.0) / math.sqrt(12.0)) ** 2
_W_ABS = (0.1 / math.sqrt(12.0)) ** 2


def quantisation_bound(distances: list[float]) -> float:
    """The worst position error the flags allow: each flag at distance d is off by at most
    d (e^0.005 - 1) + 0.05 radially (log step 0.01, then 0.1 m) and d sin(1 degree)
    sideways (its direction and the face each rounded to a degree); the estimate is a
    weighted mean, so its error is at most the weighted mean of these."""
    ws = [1.0 / (d * d * _W_REL + _W_ABS) for d in distances]
    es = [d * (math.exp(0.005) - 1.0) + 0.05 + d * math.sin(math.radians(1.0)) for d in distances]
    return sum(w * e for w, e in zip(ws, es, strict=True)) / sum(ws)


def test_localisation_error_is_within_the_quantisation_bound_anywhere_on_and_off_the_pitch():
    rng = np.random.default_rng(7)
    checked = 0
    errors = []
    for n in range(600):
        side = LEFT if n % 2 == 0 else RIGHT
        s = GameState()
        s.team_names = ["A", "B"]
        i = player_index(side, 3)
        s.enabled[i] = True
        x, y = rng.uniform(-56.0, 56.0), rng.uniform(-38.0, 38.0)
        body, neck = rng.uniform(-math.pi, math.pi), math.radians(int(rng.integers(-90, 91)))
        s.pos[i], s.body_committed[i], s.neck_committed[i] = (x, y), body, neck
        see = Vision(ServerParams(), s, np.random.default_rng(n)).observe([i])[0]
        flags, lines = landmarks_for("l" if side == LEFT else "r")
        fix = localize(see["objects"], flags, lines)
        if fix is None:
            continue
        sign = 1.0 if side == LEFT else -1.0  # team coordinates: right is mirrored
        err = math.hypot(fix.x - sign * x, fix.y - sign * y)
        dists = [o["dist"] for o in see["objects"] if o["name"][0] in "fg" and o["dist"] is not None]
        assert err <= quantisation_bound(dists), (x, y, err)
        face = math.degrees(body + neck) + (0.0 if sign > 0 else 180.0)
        assert abs((fix.face - face + 180.0) % 360.0 - 180.0) < 1.0
        errors.append(err)
        checked += 1
    assert checked > 500
    assert np.mean(errors) < 0.15


def test_no_flags_no_fix():
    flags, lines = landmarks_for("l")
    assert localize([{"name": "b", "dist": 3.0, "dir": 0, "dist_chg": None, "dir_chg": None}],
                    flags, lines) is None
