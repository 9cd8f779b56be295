"""Motion (MPObject::_inc): decay, accel and speed caps, noise, angle commits, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domains.soccer.server.state import BALL, KICK, STAND, TACKLE, YELLOW_CARD

from .physics_setup import make, step


def test_ball_decays_by_ball_decay_each_cycle() -> None:
    ph, s, _ = make()
    s.pos[BALL] = (0.0, 0.0)
    s.vel[BALL] = (1.0, 0.0)
    ph.inc_movable_objects()
    assert s.pos[BALL] == pytest.approx((1.0, 0.0))
    assert s.vel[BALL] == pytest.approx((0.94, 0.0))
    ph.inc_movable_objects()
    assert s.pos[BALL] == pytest.approx((1.94, 0.0))
    assert s.vel[BALL] == pytest.approx((0.94**2, 0.0))


def test_ball_speed_is_capped_at_ball_speed_max_when_accelerated() -> None:
    ph, s, _ = make()
    s.pos[BALL] = (0.0, 0.0)
    s.vel[BALL] = (2.0, 0.0)
    s.acc[BALL] = (2.0, 0.0)  # 4.0 -> capped to 3.0
    ph.inc_movable_objects()
    assert s.pos[BALL] == pytest.approx((3.0, 0.0))
    assert s.vel[BALL] == pytest.approx((3.0 * 0.94, 0.0))
    assert s.acc[BALL] == pytest.approx((0.0, 0.0))


def test_ball_speed_is_not_capped_without_acceleration() -> None:
    # _inc caps the speed only inside "if accel != 0" (a trainer may set any velocity)
    ph, s, _ = make()
    s.pos[BALL] = (0.0, 0.0)
    s.vel[BALL] = (4.0, 0.0)
    ph.inc_movable_objects()
    assert s.pos[BALL] == pytest.approx((4.0, 0.0))


def test_ball_accel_is_capped_at_ball_accel_max() -> None:
    ph, s, _ = make()
    s.pos[BALL] = (0.0, 0.0)
    s.acc[BALL] = (3.0, 4.0)  # |a| = 5 -> 2.7 in the same direction
    ph.inc_movable_objects()
    assert s.pos[BALL] == pytest.approx((1.62, 2.16))
    assert s.vel[BALL] == pytest.approx((1.62 * 0.94, 2.16 * 0.94))


def test_player_accel_and_speed_caps_and_decay() -> None:
    ph, s, _ = make()
    s.pos[0] = (0.0, 10.0)
    s.acc[0] = (2.0, 0.0)  # capped to player_accel_max 1.0, then speed to 1.05? (1.0 < 1.05)
    ph.inc_movable_objects()
    assert s.pos[0] == pytest.approx((1.0, 10.0))
    assert s.vel[0] == pytest.approx((0.4, 0.0))
    s.acc[0] = (1.0, 0.0)  # 0.4 + 1.0 = 1.4 -> 1.05
    ph.inc_movable_objects()
    assert s.pos[0] == pytest.approx((2.05, 10.0))
    assert s.vel[0] == pytest.approx((0.42, 0.0))


def test_disabled_players_do_not_move() -> None:
    ph, s, _ = make(players=(0,))
    s.pos[5] = (3.0, 3.0)
    s.vel[5] = (1.0, 0.0)
    ph.inc_movable_objects()
    assert s.pos[5] == pytest.approx((3.0, 3.0))


def test_inc_commits_body_and_neck_angles() -> None:
    ph, s, _ = make()
    s.body[0], s.neck[0] = 1.0, -0.5
    ph.inc_movable_objects()
    assert (s.body_committed[0], s.neck_committed[0]) == (1.0, -0.5)


def test_before_kick_off_turn_commits_angles_and_stops_players() -> None:
    ph, s, _ = make(mode="before_kick_off")
    s.vel[0] = (0.5, 0.0)
    s.acc[0] = (0.3, 0.0)
    ph.dash(0, 100.0)
    ph.apply_legs()
    s.body[0] = 0.7  # as a turn would have set it
    ph.turn_movable_objects()
    ph.update_stamina()
    assert s.body_committed[0] == 0.7
    assert s.vel[0].tolist() == [0.0, 0.0] and s.acc[0].tolist() == [0.0, 0.0]
    assert s.pos[0] == pytest.approx((-40.0, 20.0))
    assert s.stamina[0] == 8000.0 - 100.0 + 45.0  # the dash still cost stamina


def test_motion_noise_radius_is_uniform_up_to_rand_times_speed() -> None:
    ph, s, _ = make(noise=True, seed=3)
    radii = []
    for _ in range(3000):
        s.pos[BALL] = (0.0, 0.0)
        s.vel[BALL] = (1.0, 0.0)
        ph.inc_movable_objects()
        noise = s.vel[BALL] / 0.94 - (1.0, 0.0)
        radii.append(math.hypot(*noise))
    radii = np.array(radii)
    assert radii.max() <= 0.05 + 1e-12  # ball_rand * |v|
    # U(0, 0.05): mean 0.025, sd 0.0144; se of the mean over 3000 draws 0.00026
    assert radii.mean() == pytest.approx(0.025, abs=0.0012)
    assert np.quantile(radii, 0.9) == pytest.approx(0.045, abs=0.002)


def test_same_seed_same_game_different_seed_different_game() -> None:
    def run(seed: int) -> np.ndarray:
        ph, s, _ = make(players=tuple(range(22)), noise=True, seed=seed)
        rng = np.random.default_rng(99)  # the same commands in every run
        s.pos[:22] = rng.uniform(-30, 30, (22, 2))
        s.pos[BALL] = (0.0, 0.0)
        for _ in range(200):
            for i in range(22):
                if i % 3 == 0:
                    ph.dash(i, 100.0, float(rng.uniform(-180, 180)))
                elif i % 3 == 1:
                    ph.turn(i, float(rng.uniform(-180, 180)))
                else:
                    s.command_done[i] = True
                    ph.kick(i, 100.0, float(rng.uniform(-180, 180)))
            step(ph)
        return np.concatenate([s.pos.ravel(), s.vel.ravel(), s.body, s.stamina])

    a, b, c = run(7), run(7), run(8)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_reset_state_flags_keeps_stand_cards_and_active_freezes() -> None:
    ph, s, _ = make(players=(0, 1))
    s.flags[0] = STAND | YELLOW_CARD | KICK | TACKLE | 0x400
    s.kick_cycles[0] = 0
    s.tackle_cycles[0] = 3
    s.flags[1] = STAND | KICK
    s.kick_cycles[1] = 1
    ph.reset_state_flags()
    assert s.flags[0] == STAND | YELLOW_CARD | TACKLE
    assert s.flags[1] == STAND | KICK


def test_command_flags_reset_at_step_start_except_when_frozen() -> None:
    ph, s, _ = make(players=(0, 1))
    s.command_done[:2] = True
    s.turn_neck_done[:2] = True
    s.tackle_cycles[1] = 2
    ph.reset_command_flags()
    assert not s.command_done[0] and s.command_done[1] and not s.turn_neck_done[1]
    ph.reset_command_flags()
    assert not s.command_done[1]



def test_a_long_scrimmage_stays_physical() -> None:
    """1000 cycles of 22 chasers with noise: finite, within speed limits, overlaps resolved."""
    ph, s, hooks = make(players=tuple(range(22)), noise=True, seed=12, kick_rand=0.1)
    s.ptype[:, 7] = 0.1
    rng = np.random.default_rng(5)
    s.pos[:22] = rng.uniform((-20, -15), (20, 15), (22, 2))
    s.pos[BALL] = (0.0, 0.0)
    kicks = 0
    for _ in range(1000):
        rel = s.pos[BALL] - s.pos[:22]
        dist = np.hypot(rel[:, 0], rel[:, 1]).tolist()
        ang = np.degrees(np.arctan2(rel[:, 1], rel[:, 0]) - s.body_committed)
        ang = ((ang + 180.0) % 360.0 - 180.0).tolist()
        for i in range(22):
            s.command_done[i] = True
            if dist[i] < 1.0:
                kicks += ph.kick(i, 60.0, float(rng.uniform(-180, 180)))
            elif abs(ang[i]) > 20.0:
                ph.turn(i, ang[i])
            else:
                ph.dash(i, 100.0)
        step(ph)
        assert np.isfinite(s.pos).all() and np.isfinite(s.vel).all()
        speed = np.hypot(s.vel[:, 0], s.vel[:, 1])
        # after decay: at most max speed (plus 10 % noise) times decay, or -0.1 times that
        assert (speed[:22] <= 1.05 * 1.1 * 0.4 + 1e-9).all() and speed[BALL] <= 3.0 * 1.05 * 0.94
        assert (s.stamina >= 0).all() and (s.stamina <= 8000).all()
    assert kicks > 20 and ("ball_touched" in hooks.names())
    gaps = np.hypot(*(s.pos[:22, None, :] - s.pos[None, :22, :]).transpose(2, 0, 1))
    gaps[np.diag_indices(22)] = np.inf
    assert gaps.min() > 0.5  # the chasers crowd the ball but do not sit inside each other


def test_wind_pushes_by_speed_times_wind_over_weight() -> None:
    # Weather: wind vector polar(wind_force, wind_dir); per object speed * (w + U(±wind_rand)) /
    # (weight * 10000); a tiny wind_rand switches it on without visible randomness
    ph, s, _ = make(wind_force=100.0, wind_dir=90.0, wind_rand=1e-9)
    s.pos[BALL] = (0.0, 0.0)
    s.vel[BALL] = (1.0, 0.0)
    s.pos[0] = (0.0, 10.0)
    s.vel[0] = (0.5, 0.0)
    ph.inc_movable_objects()
    assert s.pos[BALL] == pytest.approx((1.0, 100.0 / (0.2 * 10000)), abs=1e-8)
    assert s.pos[0] == pytest.approx((0.5, 10.0 + 0.5 * 100.0 / (60.0 * 10000)), abs=1e-8)


def test_slowness_on_top_slows_players_in_the_top_half() -> None:
    ph, s, _ = make(players=(0, 11), slowness_on_top_for_left_team=0.5)
    s.pos[0], s.pos[11] = (0.0, -10.0), (0.0, -20.0)
    ph.dash(0, 100.0)
    ph.dash(11, 100.0)
    ph.apply_legs()
    assert s.acc[0, 0] == pytest.approx(0.6 / 0.5)  # the dash is divided by the factor ...
    assert s.acc[11, 0] == pytest.approx(0.6)  # (the right team's factor is 1)
    ph.inc_movable_objects()
    assert s.pos[0, 0] == pytest.approx(0.5)  # ... and max accel 1.0, max speed 1.05 multiplied
