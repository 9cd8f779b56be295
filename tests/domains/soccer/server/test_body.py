"""sense_body: byte for byte against the real server's messages, and each field's rule."""

from __future__ import annotations

import math

from domains.soccer.params import ServerParams
from domains.soccer.protocol.parse import parse
from domains.soccer.protocol.render import render
from domains.soccer.server.body import sense_bodies, sense_body
from domains.soccer.server.state import (
    BALL_COLLIDE,
    C_ATTENTIONTO,
    C_MOVE,
    C_POINTTO,
    C_TURN_NECK,
    LEFT,
    POST_COLLIDE,
    RIGHT,
    VIEW_WIDE,
    GameState,
    player_index,
)
from tests.domains.soccer.sensor_messages import SENSE_BODY

ME = player_index(LEFT, 11)
PARAMS = ServerParams()


def fresh() -> GameState:
    s = GameState()
    s.enabled[ME] = True
    return s


def test_first_sense_body_is_the_servers_byte_for_byte():
    assert render(sense_body(PARAMS, fresh(), ME)) == SENSE_BODY[0]


def test_later_sense_bodies_are_the_servers_byte_for_byte():
    s = fresh()
    s.effort[ME] = 0.814668
    s.counts[ME, C_MOVE] = 1
    for line, (t, turn_necks) in zip(SENSE_BODY[1:], [(23, 100), (124, 201), (225, 302), (296, 403)],
                                     strict=True):
        s.time = t
        s.counts[ME, C_TURN_NECK] = turn_necks
        assert render(sense_body(PARAMS, s, ME)) == line


def test_speed_is_quantised_and_its_direction_truncated_relative_to_the_face():
    s = fresh()
    s.vel[ME] = (0.123, -0.2)
    s.body_committed[ME] = math.radians(30.0)
    s.neck_committed[ME] = math.radians(-45.7)  # head_angle truncates toward zero: -45
    d = sense_body(PARAMS, s, ME)
    assert d["speed"] == 0.23  # |v| = 0.2348 -> Quantize(., 0.01)
    # deg(atan2(-0.2, 0.123)) = -58.41; - 30 + 45.7 = -42.71 -> (int) -42
    assert d["speed_dir"] == -42
    assert d["head_angle"] == -45
    s.vel[ME] = (0.0, 0.0)
    s.body_committed[ME] = math.radians(101.0)
    s.neck_committed[ME] = 0.0
    assert "(speed 0 -101)" in render(sense_body(PARAMS, s, ME))  # printed even at speed 0


def test_view_focus_tackle_collision_foul_and_focus_point():
    s = fresh()
    s.view_width[ME] = VIEW_WIDE
    s.attention[ME] = player_index(RIGHT, 7)
    s.counts[ME, C_ATTENTIONTO] = 2
    s.tackle_cycles[ME] = 4
    s.flags[ME] |= BALL_COLLIDE | POST_COLLIDE
    s.foul_cycles[ME] = 3
    s.yellow[ME] = 1
    s.focus_dist[ME] = 12.5
    s.focus_dir[ME] = math.radians(-20.0)
    text = render(sense_body(PARAMS, s, ME))
    assert "(view_mode high wide)" in text
    assert "(focus (target r 7) (count 2))" in text
    assert "(tackle (expires 4) (count 0))" in text
    assert "(collision (ball) (post))" in text
    assert "(foul (charged 3) (card yellow))" in text
    assert text.endswith("(focus_point 12.5 -20))")
    s.red[ME] = True
    assert "(card red)" in render(sense_body(PARAMS, s, ME))


def test_collisions_kept_from_before_the_state_reset():
    s = fresh()
    kept = s.flags.copy()
    kept[ME] |= BALL_COLLIDE
    assert "(collision none)" in render(sense_body(PARAMS, s, ME))
    body = sense_bodies(PARAMS, s, [ME], collisions=kept)[0]
    assert "(collision (ball))" in render(body)


def test_arm_target_relative_to_the_face():
    s = fresh()
    s.pos[ME] = (10.0, 5.0)
    s.body_committed[ME] = math.radians(90.0)
    s.arm_target[ME] = (13.0, 9.0)  # (3, 4) away: 5 m at absolute 53.13 deg, relative -36.87
    s.counts[ME, C_POINTTO] = 1
    s.arm_timer[ME] = 3
    arm = sense_body(PARAMS, s, ME)["arm"]
    # movable after point_to_ban 5 cycles, expires after point_to_duration 20: 3 cycles ago
    assert arm == {"movable": 2, "expires": 17, "dist": 5.0, "dir": -36, "count": 1}


def test_parse_gives_back_the_structure():
    s = fresh()
    s.stamina[ME] = 7999.6
    s.vel[ME] = (0.3, 0.4)
    d = sense_body(PARAMS, s, ME)
    assert parse(render(d)) == d
