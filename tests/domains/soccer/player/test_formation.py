"""Formations: homes follow the ball within each role's range; kick-off spots are legal."""

from __future__ import annotations

import math

import pytest

from domains.soccer.player.formation import FORMATIONS, Role, formation


@pytest.mark.parametrize("name", sorted(FORMATIONS))
def test_homes_move_with_the_ball_and_stay_in_range(name: str):
    f = formation(name)
    assert len(f.roles) == 11 and f.role(1).line == "goalie"
    for unum in range(2, 12):
        back = f.home(unum, -40.0, 0.0)
        up = f.home(unum, 40.0, 0.0)
        assert up[0] > back[0]  # the team moves up with the ball
        lo, hi = f.role(unum).x_range
        assert lo <= back[0] <= hi and lo <= up[0] <= hi


@pytest.mark.parametrize("name", sorted(FORMATIONS))
def test_kick_off_spots_are_in_the_own_half_and_outside_the_circle(name: str):
    f = formation(name)
    for ours in (True, False):
        spots = [f.kick_off(u, ours) for u in range(1, 12)]
        assert all(x < 0.0 for x, _ in spots)
        inside = [s for s in spots if math.hypot(*s) < 9.15]
        assert len(inside) == (1 if ours else 0)  # the kicker, when it is ours


def test_anchors_interpolate_and_are_exact_at_an_anchor():
    r = Role("M", (0.0, 0.0), anchors=((-30.0, 0.0, -35.0, 0.0), (30.0, 0.0, 10.0, 0.0)))
    assert r.position(-30.0, 0.0) == (-35.0, 0.0)
    x, _ = r.position(0.0, 0.0)
    assert x == pytest.approx(-12.5)


def test_a_formation_from_a_mapping_and_clear_errors():
    spec = {"name": "flat", "roles": [{"name": "G", "home": [-50, 0]}]
            + [{"name": "M", "home": [-20, -25 + 5 * k]} for k in range(10)]}
    f = formation(spec)
    assert f.name == "flat" and f.home(3, 0.0, 0.0) == (-20.0, -20.0)
    with pytest.raises(ValueError, match="needs 11 roles"):
        formation({"name": "short", "roles": []})
    with pytest.raises(ValueError, match="unknown formation '9-9'"):
        formation("9-9")
