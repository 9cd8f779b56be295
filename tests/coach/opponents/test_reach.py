"""Player reach and ball paths from the server's parameters, checked against the soccer world."""

import json

import numpy as np
import pytest

from coach.opponents.reach import PlayerDynamics, ball_path, kick_velocity
from domains.soccer.params import ServerParams
from domains.soccer.rcg_reader import read_rcg
from domains.soccer.server.hetero import HeteroType
from mpades.cli import main


def test_steps_from_rest_follow_the_server_update():
    p = ServerParams()
    dyn = PlayerDynamics.from_params(p)
    accel = p.max_dash_power * p.dash_power_rate * p.effort_init
    assert dyn.accel == pytest.approx(accel)
    steps = dyn.steps(60)
    assert steps[0] == pytest.approx(accel)
    assert steps[1] == pytest.approx(accel + accel * p.player_decay)
    assert (np.diff(steps) >= 0).all()
    top = min(p.player_speed_max, accel / (1 - p.player_decay))
    assert steps[-1] == pytest.approx(top, rel=1e-6)
    assert dyn.reach(10) == pytest.approx(steps[:10].sum())


def test_carry_is_the_server_update_of_a_steady_runner_that_reacts_a_cycle_late():
    """A player running steadily keeps dashing for the cycle before it reacts, then coasts:
    the server's update (accelerate, move, decay) gives exactly what ``carry`` says."""
    p = ServerParams()
    dyn = PlayerDynamics.from_params(p)
    accel = 0.6 * dyn.accel * np.array([0.8, -0.6])  # a steady jog along (0.8, -0.6)
    vel = accel * p.player_decay / (1 - p.player_decay)  # its reported (decayed) velocity
    for delta in (1, 2, 10):
        pos, v = np.zeros(2), vel.copy()
        for k in range(delta):
            v = v + (accel if k == 0 else 0.0)  # one more dash as it was, then nothing
            pos, v = pos + v, v * p.player_decay
        assert dyn.carry(vel, delta) == pytest.approx(pos)
    assert dyn.carry(np.zeros(2), 10) == pytest.approx([0.0, 0.0])
    assert dyn.carry(vel, 10, reaction=0) == pytest.approx(
        vel * (1 - p.player_decay ** 10) / (1 - p.player_decay))  # coasting only
    with pytest.raises(ValueError, match="must be >= 0"):
        dyn.carry(vel, -1)


def test_reach_follows_the_parameters_not_constants():
    slow = PlayerDynamics.from_params(ServerParams().changed(player_speed_max=0.5))
    assert slow.steps(5).tolist() == pytest.approx([0.5] * 5)
    weak = PlayerDynamics.from_params(ServerParams().changed(dash_power_rate=0.003))
    assert weak.reach(20) < PlayerDynamics.from_params().reach(20)
    fast = HeteroType(1, 1.2, 45.0, 0.5, 5.0, 0.007, 0.3, 0.7, 0.1, 0.0, 1.0, 0.6, 0.027, 0.5, 1.0)
    assert PlayerDynamics.from_params(player_type=fast).reach(20) > PlayerDynamics.from_params(
    ).reach(20)


def test_dynamics_that_cannot_run_are_refused():
    with pytest.raises(ValueError, match="do not let a player run"):
        PlayerDynamics.from_params(ServerParams().changed(player_decay=1.0))


def test_ball_path_decays_and_kick_velocity_reaches_the_target():
    p = ServerParams()
    path = ball_path((0, 0), (2.0, 0.0), 3, p)
    assert path[:, 0].tolist() == pytest.approx([0, 2.0, 2.0 + 2 * p.ball_decay,
                                                 2.0 + 2 * p.ball_decay + 2 * p.ball_decay**2])
    assert ball_path((0, 0), (10.0, 0.0), 1, p)[1, 0] == pytest.approx(p.ball_speed_max)
    v = kick_velocity((0, 0), (15, 5), 12, p)
    assert ball_path((0, 0), v, 12, p)[-1] == pytest.approx([15, 5])


def test_reach_and_ball_path_match_the_soccer_world(tmp_path):
    """A player dashing at full power and a moving ball in the real world, noise off."""
    lines = [{"cycle": 0, "trainer": ["(change_mode play_on)", "(move (ball) 0 20 0 2.5 0)",
                                      "(move (player left 1) -20 0 0 0 0)"]}]
    lines += [{"cycle": c, "commands": [["l", 1, "(dash 100)"]]} for c in range(1, 16)]
    script = tmp_path / "dash.jsonl"
    script.write_text("\n".join(json.dumps(x) for x in lines) + "\n")
    out = tmp_path / "out"
    assert main(["soccer", "script", str(script), "--out", str(out), "--cycles", "17",
                 "--set", "player_rand=0", "--set", "ball_rand=0"]) == 0
    a = read_rcg(next(out.glob("*.rcg"))).arrays()
    x = a["pos"][:, 0, 0]
    start = int(np.flatnonzero(np.diff(x) > 0)[0])  # the show before the first dash moved it
    dyn = PlayerDynamics.from_params()
    for k in (1, 5, 10):
        assert x[start + k] - x[start] == pytest.approx(dyn.reach(k), abs=1e-3)
    ball = a["ball"][:, 0:2]
    expected = ball_path((0, 20), (2.5, 0), 10)
    assert ball[:10] == pytest.approx(expected[1:11], abs=1e-3)  # the first show is after a step
