"""Dash (v19 bipedal legs) and stamina, against hand-computed values with noise off."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domains.soccer.server.commands_effects import dash_dir_rate
from domains.soccer.server.state import C_DASH

from .physics_setup import make, step


def dash_accel(dir_deg: float, power: float = 100.0, **params: float) -> np.ndarray:
    """The acceleration one (dash power dir) of a resting default player facing 0 gets."""
    ph, s, _ = make(**params)
    ph.dash(0, power, dir_deg)
    ph.apply_legs()
    return s.acc[0].copy()


@pytest.mark.parametrize(
    ("dir_deg", "rate"),
    [(0, 1.0), (45, 0.7), (90, 0.4), (-90, 0.4), (135, 0.55), (180, 0.7), (-180, 0.7)],
)
def test_dash_direction_rates(dir_deg: float, rate: float) -> None:
    # side_dash_rate 0.4 at 90, back_dash_rate 0.7 at 180, linear in between
    assert float(dash_dir_rate(make()[0].params, dir_deg)) == pytest.approx(rate)
    a = dash_accel(dir_deg)
    mag = 100 * rate * 0.006  # effort 1 * power * dir_rate * dash_power_rate
    d = math.radians(dir_deg)
    assert a == pytest.approx((mag * math.cos(d), mag * math.sin(d)), abs=1e-12)


def test_dash_ahead_moves_decays_and_costs_stamina() -> None:
    ph, s, _ = make()
    s.pos[0] = (0.0, 10.0)
    ph.dash(0, 100.0)
    assert s.dash_cycles[0] == 1 and s.command_done[0]
    step(ph)
    assert s.pos[0] == pytest.approx((0.6, 10.0))
    assert s.vel[0] == pytest.approx((0.24, 0.0))
    assert s.stamina[0] == 8000.0 - 100.0 + 45.0
    assert s.counts[0, C_DASH] == 1


def test_dash_power_and_dir_are_clamped_and_stepped() -> None:
    assert dash_accel(0, power=150.0) == pytest.approx((0.6, 0.0))  # max_dash_power 100
    assert dash_accel(200.0) == pytest.approx((-0.42, 0.0), abs=1e-12)  # dir -> 180
    # dir rounded to dash_angle_step: 44.6 -> 45, and with a 45 degree step 30 -> 45
    assert dash_accel(44.6) == pytest.approx(dash_accel(45.0))
    assert dash_accel(30.0, dash_angle_step=45.0) == pytest.approx(dash_accel(45.0))


def test_negative_dash_power_is_clamped_to_zero_and_does_nothing_but_count() -> None:
    ph, s, _ = make()
    ph.dash(0, -50.0)  # min_dash_power 0: backwards is dir 180 in v19
    ph.apply_legs()
    assert s.acc[0].tolist() == [0.0, 0.0]
    assert s.stamina[0] == 8000.0
    assert s.counts[0, C_DASH] == 1


def test_dash_scales_with_effort_and_is_limited_by_stamina_plus_extra() -> None:
    ph, s, _ = make()
    s.effort[0] = 0.8
    ph.dash(0, 100.0)
    ph.apply_legs()
    assert s.acc[0] == pytest.approx((0.48, 0.0))
    ph, s, _ = make()
    s.stamina[0] = 30.0  # consumed = min(100, 30 + extra_stamina 50) = 80: each leg 40 -> power 80
    ph.dash(0, 100.0)
    ph.apply_legs()
    assert s.acc[0] == pytest.approx((0.48, 0.0))
    assert s.stamina[0] == 0.0


def test_left_leg_alone_pushes_half_and_turns_the_body() -> None:
    ph, s, _ = make()
    assert ph.dash_leg(0, 0, 100.0, 0.0)
    ph.apply_legs()
    # left leg: 50 stamina -> power 100 -> 0.6; right leg 0: mean velocity 0.3
    assert s.acc[0] == pytest.approx((0.3, 0.0))
    # omega = (v_l.e - v_r.e) / (2 * player_size) = (0.6 - 0) / 0.6
    assert s.body[0] == pytest.approx(1.0)
    assert s.stamina[0] == 8000.0 - 50.0


def test_unequal_legs_turn_by_the_difference() -> None:
    ph, s, _ = make()
    s.body_committed[0] = s.body[0] = 0.5
    ph.dash_leg(0, 0, 100.0, 0.0)
    ph.dash_leg(0, 1, 50.0, 0.0)
    ph.apply_legs()
    assert s.acc[0] == pytest.approx((0.45 * math.cos(0.5), 0.45 * math.sin(0.5)))
    assert s.body[0] == pytest.approx(0.5 + (0.6 - 0.3) / 0.6)
    assert s.stamina[0] == 8000.0 - 75.0


def test_right_leg_alone_does_not_turn_the_body() -> None:
    # the server tests the left leg twice (player.cpp applyDashEffect)
    ph, s, _ = make()
    ph.dash_leg(0, 1, 100.0, 0.0)
    ph.apply_legs()
    assert s.acc[0] == pytest.approx((0.3, 0.0))
    assert s.body[0] == 0.0


def test_a_leg_dashes_once_per_cycle_and_the_leg_form_follows_a_kick() -> None:
    ph, s, _ = make()
    s.command_done[0] = True  # e.g. after a kick this cycle: legs are not marked by a kick
    assert ph.dash_leg(0, 0, 100.0, 0.0)
    assert not ph.dash_leg(0, 0, 50.0, 0.0)
    assert s.leg_power[0, 0] == 100.0
    ph.turn(0, 10.0)  # a turn marks both legs
    assert not ph.dash_leg(0, 1, 100.0, 0.0)
    ph.reset_command_flags()
    assert ph.dash_leg(0, 1, 100.0, 0.0)


def test_bipedal_turn_has_player_rand_noise() -> None:
    ph, s, _ = make(noise=True, seed=5)
    bodies = []
    for _ in range(400):
        s.body[0] = s.body_committed[0] = 0.0
        s.vel[0] = 0.0
        s.acc[0] = 0.0
        ph.dash_leg(0, 0, 100.0, 0.0)
        ph.apply_legs()
        ph.reset_command_flags()
        bodies.append(s.body[0])
    bodies = np.array(bodies)  # 1 rad * (1 + U(-0.1, 0.1))
    assert bodies.min() >= 0.9 and bodies.max() <= 1.1
    assert bodies.mean() == pytest.approx(1.0, abs=0.01)  # se 0.058/sqrt(400) = 0.003
    assert bodies.std() > 0.04


def hand_loop(cycles: int) -> tuple[list[float], list[float], list[float], float, float]:
    """Stamina, effort, recovery and motion of a player dashing 100 ahead each cycle, by the formulas."""
    stamina, effort, recovery, capacity = 8000.0, 1.0, 1.0, 130600.0
    x, v = 0.0, 0.0
    out_s, out_e, out_r = [], [], []
    for _ in range(cycles):
        # dash at the step: both legs 100 -> 50 each; total limited by stamina + extra 50
        consumed = min(100.0, stamina + 50.0)
        accel = effort * consumed * 1.0 * 0.006  # power' = 2 * (consumed / 2) per leg
        stamina = max(0.0, stamina - consumed)
        # motion: accel cap 1.0, speed cap 1.05, decay 0.4
        v = min(v + min(accel, 1.0), 1.05)
        x += v
        v *= 0.4
        # updateStamina
        if stamina <= 0.3 * 8000:
            recovery = max(0.5, recovery - 0.002)
            effort = max(0.6, effort - 0.005)
        if stamina >= 0.6 * 8000:
            effort = min(1.0, effort + 0.01)
        inc = min(recovery * 45.0, 8000.0 - stamina, capacity)
        stamina = min(8000.0, stamina + inc)
        capacity = max(0.0, capacity - inc)
        out_s.append(stamina)
        out_e.append(effort)
        out_r.append(recovery)
    return out_s, out_e, out_r, x, capacity


def test_stamina_effort_recovery_over_400_cycles_of_dashing() -> None:
    ph, s, _ = make()
    s.pos[0] = (-50.0, 10.0)
    got_s, got_e, got_r = [], [], []
    for _ in range(400):
        ph.dash(0, 100.0)
        step(ph)
        got_s.append(s.stamina[0])
        got_e.append(s.effort[0])
        got_r.append(s.recovery[0])
    want_s, want_e, want_r, want_x, want_cap = hand_loop(400)
    assert got_s == pytest.approx(want_s, abs=1e-9)
    assert got_e == pytest.approx(want_e, abs=1e-12)
    assert got_r == pytest.approx(want_r, abs=1e-12)
    assert s.pos[0, 0] == pytest.approx(-50.0 + want_x, abs=1e-9)
    assert s.capacity[0] == pytest.approx(want_cap)
    # milestones by hand: 55 a cycle net (100 dashed, 45 recovered) for 100 cycles (2500 left);
    # cycle 101's dash leaves 2400 <= recover_dec_thr * 8000, so recovery drops to 0.998 and only
    # 0.998 * 45 comes back; effort falls from then on too
    assert got_s[0] == 7945.0 and got_s[99] == 8000.0 - 55 * 100
    assert got_r[99] == 1.0 and got_r[100] == pytest.approx(0.998)
    assert got_s[100] == pytest.approx(2400.0 + 0.998 * 45.0)
    assert got_e[100] == pytest.approx(0.995)
    assert got_e[-1] < 1.0 and got_r[-1] < 1.0
    assert min(got_s) < 100.0  # exhausted: dashing on extra stamina


def test_recover_all_restores_stamina_recovery_effort_capacity() -> None:
    ph, s, _ = make()
    s.stamina[0], s.recovery[0], s.effort[0], s.capacity[0] = 10.0, 0.6, 0.7, 5.0
    s.ptype[0, 9] = 0.95  # effort_max of this player's type
    ph.recover_all(0)
    assert (s.stamina[0], s.recovery[0], s.effort[0], s.capacity[0]) == (8000.0, 1.0, 0.95, 130600.0)


def test_stamina_capacity_limits_recovery() -> None:
    ph, s, _ = make()
    s.stamina[0], s.capacity[0] = 7000.0, 20.0
    ph.update_stamina()
    assert s.stamina[0] == 7020.0 and s.capacity[0] == 0.0
    ph.update_stamina()
    assert s.stamina[0] == 7020.0
