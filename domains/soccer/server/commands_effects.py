"""Effects of the players' body commands, applied as each command arrives.

The methods of :class:`CommandEffects` are those of
:class:`~domains.soccer.server.physics.Physics` that a command calls (see
that module).  Each does what the server's ``Player::<command>`` does after
its ``M_command_done`` check — the caller has applied the
one-body-command-per-cycle rule and set ``state.command_done`` (except for
the leg form of dash, which only the legs limit, see :meth:`dash_leg`) —
with the server's physical preconditions, state bits and command counts.
Angles in commands are degrees, as in the protocol; the state holds radians.

:func:`tackle_fail_probability` and :func:`catch_success_probability` are
the two probability formulas on their own.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.server.angles import normalize
from domains.soccer.server.field import PlayMode
from domains.soccer.server.state import (
    BALL,
    C_CATCH,
    C_KICK,
    C_MOVE,
    C_POINTTO,
    C_TACKLE,
    C_TURN,
    C_TURN_NECK,
    CATCH,
    CATCH_FAULT,
    KICK,
    KICK_FAULT,
    SIDES,
    T_CATCH_STRETCH,
    T_INERTIA_MOMENT,
    T_KICK_POWER_RATE,
    T_KICK_RAND,
    T_KICKABLE_MARGIN,
    T_SIZE,
    TACKLE,
    TACKLE_FAULT,
    GameState,
)

if TYPE_CHECKING:
    from domains.soccer.server.physics import TouchHooks

M = PlayMode
#: modes in which a kick only sets KICK_FAULT (``Player::kick``)
KICK_REFUSED_MODES = frozenset({
    M.before_kick_off, M.goal_l, M.goal_r, M.offside_l, M.offside_r,
    M.illegal_defense_l, M.illegal_defense_r, M.foul_charge_l, M.foul_charge_r,
    M.foul_push_l, M.foul_push_r, M.back_pass_l, M.back_pass_r,
    M.free_kick_fault_l, M.free_kick_fault_r, M.catch_fault_l, M.catch_fault_r, M.time_over,
})
#: modes in which a successful tackle does not touch the ball (the kick list without catch_fault)
TACKLE_IDLE_MODES = KICK_REFUSED_MODES - {M.catch_fault_l, M.catch_fault_r}
#: the penalty shoot-out modes (``Referee::isPenaltyShootOut``), where a goalie may also catch
PENALTY_MODES = frozenset({
    M.penalty_setup_l, M.penalty_setup_r, M.penalty_ready_l, M.penalty_ready_r,
    M.penalty_taken_l, M.penalty_taken_r, M.penalty_miss_l, M.penalty_miss_r,
    M.penalty_score_l, M.penalty_score_r,
})
#: modes in which move_to also resolves collisions at once (``Player::move``'s first branch)
MOVE_COLLIDE_MODES = frozenset({M.before_kick_off, M.goal_l, M.goal_r})


def tackle_fail_probability(params: ServerParams, x: float, y: float, exponent: float) -> float:
    """``(|x|/tackle_dist)^e + (|y|/tackle_width)^e`` for the ball at (x, y) in the body frame.

    ``tackle_back_dist`` replaces ``tackle_dist`` behind the player (x <= 0);
    when that distance is 0 the tackle cannot succeed and this returns inf.
    A tackle succeeds with probability ``1 - fail`` when ``fail < 1``.
    """
    dist = params.tackle_dist if x > 0.0 else params.tackle_back_dist
    if abs(dist) <= 1.0e-5:
        return math.inf
    return (abs(x) / dist) ** exponent + (abs(y) / params.tackle_width) ** exponent


def catch_success_probability(params: ServerParams, stretch: float, x: float, y: float) -> float | None:
    """Probability that a catch succeeds with the ball at (x, y) in the catch frame.

    The frame points along ``body + catch dir``.  Outside the rectangle
    ``[0, l_max] x [-w/2, w/2]`` it is None (a catch fault without a draw);
    inside ``[0, l_min] x [-w/2, w/2]`` it is ``catch_probability``; in
    between it falls linearly from there to 0 at ``l_max``, where
    ``l_max/min = catchable_area_l ± catchable_area_l*(stretch-1)``.
    """
    length, half_w = params.catchable_area_l, params.catchable_area_w * 0.5
    delta = length * (stretch - 1.0)
    l_max, l_min = length + delta, length - delta
    if not (0.0 <= x <= l_max and -half_w <= y <= half_w):
        return None
    prob = params.catch_probability
    if x <= l_min:
        return prob
    return min(max(0.0, prob - prob * ((x - l_min) / (l_max - l_min))), 1.0)


def dash_dir_rate(params: ServerParams, dir_deg: float) -> float:
    """``Leg::calcDashAccel``'s direction rate: 1 ahead, side_dash_rate at ±90°, back_dash_rate at 180°."""
    d = abs(dir_deg)
    side, back = params.side_dash_rate, params.back_dash_rate
    if d > 90.0:
        rate = back - (back - side) * (1.0 - (d - 90.0) / 90.0)
    else:
        rate = side + (1.0 - side) * (1.0 - d / 90.0)
    return min(max(rate, 0.0), 1.0)


def _rotate(x: float, y: float, angle: float) -> tuple[float, float]:
    c, s = math.cos(angle), math.sin(angle)
    return x * c - y * s, x * s + y * c


class CommandEffects:
    """Command effects of :class:`~domains.soccer.server.physics.Physics` (see the module docstring)."""

    params: ServerParams
    state: GameState
    rng: np.random.Generator
    hooks: TouchHooks
    player_randp: list[float]
    kick_rand_factor: list[float]
    _leg_rate: np.ndarray
    _leg_unit: np.ndarray

    def kickable_area(self, i: int) -> float:
        """``player_size + ball_size + kickable_margin`` of player ``i``'s type."""
        t = self.state.ptype[i]
        return float(t[T_SIZE] + self.params.ball_size + t[T_KICKABLE_MARGIN])

    if TYPE_CHECKING:  # provided by Collisions

        def collisions(self) -> None: ...

    # ---- dash ---------------------------------------------------------------------------------

    def dash(self, i: int, power: float, dir: float = 0.0) -> None:
        """``(dash POWER [DIR])``: both legs dash with (power, dir); applied at the next step."""
        legs = self.state.leg_set[i]
        if legs[0] or legs[1]:
            self.dash_leg(i, 0, power, dir)
            self.dash_leg(i, 1, power, dir)
        else:  # both legs at once (the common case, one write per field)
            self._set_legs(i, slice(None), power, dir)

    def dash_leg(self, i: int, leg: int, power: float, dir: float) -> bool:
        """One leg of ``(dash (l P D) (r P D))`` (leg 0 left, 1 right); False if the leg already acted.

        Power is clamped to [min_dash_power, max_dash_power], dir to
        [min_dash_angle, max_dash_angle] and rounded to dash_angle_step.  Like
        ``Player::dashLeftLeg`` this checks only the leg (so it works after a
        kick and while tackle-frozen) and sets ``command_done`` and
        ``dash_cycles``; the dash is counted when the step applies it.
        """
        if self.state.leg_set[i, leg]:
            return False
        self._set_legs(i, leg, power, dir)
        return True

    def _set_legs(self, i: int, leg: int | slice, power: float, dir: float) -> None:
        s, p = self.state, self.params
        d = min(max(dir, p.min_dash_angle), p.max_dash_angle)
        if p.dash_angle_step >= 1.0e-10:
            d = p.dash_angle_step * round(d / p.dash_angle_step)
        s.leg_power[i, leg] = min(max(power, p.min_dash_power), p.max_dash_power)
        s.leg_dir[i, leg] = d
        s.leg_set[i, leg] = True
        s.leg_dash[i, leg] = True
        self._leg_rate[i, leg] = dash_dir_rate(p, d)
        rad = math.radians(d)
        self._leg_unit[i, leg] = complex(math.cos(rad), math.sin(rad))
        s.dash_cycles[i] = 1
        s.command_done[i] = True

    # ---- turn, neck ---------------------------------------------------------------------------

    def _uniform(self, lo: float, hi: float) -> float:
        """``drand(lo, hi)`` (one draw; ``lo + (hi - lo) * U[0, 1)`` as numpy's uniform does)."""
        return lo + (hi - lo) * self.rng.random()

    def turn(self, i: int, moment: float) -> None:
        """``(turn MOMENT)``: body = committed + (1 + U(±player_rand)) * moment / (1 + inertia*|v|)."""
        s, p = self.state, self.params
        s.leg_set[i] = True
        m = math.radians(min(max(moment, p.minmoment), p.maxmoment))
        randp = self.player_randp[i]
        noise = 1.0 + self._uniform(-randp, randp)
        vx, vy = s.vel[i].tolist()
        inertia = s.ptype[i, T_INERTIA_MOMENT]
        s.body[i] = normalize(s.body_committed[i] + noise * m / (1.0 + inertia * math.hypot(vx, vy)))
        s.counts[i, C_TURN] += 1

    def turn_neck(self, i: int, moment: float) -> None:
        """``(turn_neck MOMENT)``: neck = clamp(committed neck + moment, minneckang, maxneckang); no noise.

        The caller applies the once-per-cycle rule (``state.turn_neck_done``).
        """
        s, p = self.state, self.params
        m = math.radians(min(max(moment, p.minneckmoment), p.maxneckmoment))
        s.neck[i] = min(max(s.neck_committed[i] + m, math.radians(p.minneckang)),
                        math.radians(p.maxneckang))
        s.counts[i, C_TURN_NECK] += 1

    # ---- kick -----------------------------------------------------------------------------------

    def kick(self, i: int, power: float, dir: float) -> bool:
        """``(kick POWER DIR)``; True if the ball was kicked.

        Sets KICK and kick_cycles 1; in the refused modes only KICK_FAULT;
        outside the kickable area KICK_FAULT and ``failed_kick``.  Otherwise the
        ball gets ``polar(power*kick_power_rate*(1 - 0.25*dir_diff/pi -
        0.25*dist/kickable_margin), dir + body)`` plus the kick noise, the
        holding goalie lets go, and the referee hears ``kick_taken``.
        """

        s, p = self.state, self.params
        s.kick_cycles[i] = 1
        power = min(max(power, p.minpower), p.maxpower)
        d = math.radians(min(max(dir, p.minmoment), p.maxmoment))
        s.flags[i] |= KICK
        if s.play_mode in KICK_REFUSED_MODES:
            s.flags[i] |= KICK_FAULT
            return False
        (bx, by), (px, py) = s.pos[BALL].tolist(), s.pos[i].tolist()
        rx, ry = bx - px, by - py
        t = s.ptype[i].tolist()
        size, margin, kick_power_rate, kick_rand = (
            t[T_SIZE], t[T_KICKABLE_MARGIN], t[T_KICK_POWER_RATE], t[T_KICK_RAND])
        kickable = size + p.ball_size + margin
        if rx * rx + ry * ry > kickable * kickable:
            s.flags[i] |= KICK_FAULT
            self.hooks.failed_kick(i)
            return False
        body = float(s.body_committed[i])
        dir_diff = abs(normalize(math.atan2(ry, rx) - body))
        dist_ball = math.hypot(rx, ry) - size - p.ball_size
        eff = power * kick_power_rate * (1.0 - 0.25 * dir_diff / math.pi - 0.25 * dist_ball / margin)
        ax, ay = eff * math.cos(d + body), eff * math.sin(d + body)
        pos_rate = 0.5 + 0.25 * (dir_diff / math.pi + dist_ball / margin)
        bvx, bvy = s.vel[BALL].tolist()
        speed_rate = 0.5 + 0.5 * (math.hypot(bvx, bvy) / (p.ball_speed_max * p.ball_decay))
        max_rand = kick_rand * self.kick_rand_factor[i] * (power / p.maxpower) * (pos_rate + speed_rate)
        r = self._uniform(0.0, max_rand)
        th = self._uniform(-math.pi, math.pi)
        ax, ay = ax + r * math.cos(th), ay + r * math.sin(th)
        s.ball_catcher = -1
        s.acc[BALL] += (ax, ay)
        self.hooks.kick_taken(i, math.hypot(ax, ay))
        s.counts[i, C_KICK] += 1
        return True

    # ---- tackle ---------------------------------------------------------------------------------

    def tackle(self, i: int, power_or_dir: float, foul: bool = False) -> bool:
        """``(tackle DIR [on|off])``; True if the tackle succeeded.

        Freezes the player for tackle_cycles (0 after a successful intentional
        foul), counts it, and succeeds with probability ``1 -``
        :func:`tackle_fail_probability` (with foul_exponent when ``foul`` and an
        opponent can kick the ball — only then is it a foul).  A success sets
        TACKLE and, outside the idle modes, pushes the ball with
        ``(max_back + (max - max_back)*(1 - |dir|/pi)) * tackle_power_rate *
        (1 - 0.5*|ball angle|/pi)`` along ``dir + body`` plus noise; a failure
        sets TACKLE_FAULT (with TACKLE when the draw failed).
        """
        s, p = self.state, self.params
        s.leg_set[i] = True
        s.tackle_cycles[i] = p.tackle_cycles
        s.counts[i, C_TACKLE] += 1
        body = s.body_committed[i]
        bx, by = _rotate(s.pos[BALL, 0] - s.pos[i, 0], s.pos[BALL, 1] - s.pos[i, 1], -body)
        dist = p.tackle_dist if bx > 0.0 else p.tackle_back_dist
        if abs(dist) <= 1.0e-5:
            s.flags[i] |= TACKLE_FAULT
            return False
        exponent = p.tackle_exponent
        if foul:
            foul = self._opponent_can_kick(i)
            if foul:
                exponent = p.foul_exponent
        fail = tackle_fail_probability(p, bx, by, exponent)
        if fail >= 1.0:
            self.hooks.failed_tackle(i, foul)
            s.flags[i] |= TACKLE_FAULT
            return False
        if not self.rng.random() < 1.0 - fail:
            self.hooks.failed_tackle(i, foul)
            s.flags[i] |= TACKLE | TACKLE_FAULT
            return False
        s.flags[i] |= TACKLE
        if s.play_mode in TACKLE_IDLE_MODES:
            return True
        if foul:
            s.tackle_cycles[i] = 0
        angle = math.radians(min(max(power_or_dir, p.minmoment), p.maxmoment))
        eff = (p.max_back_tackle_power + (p.max_tackle_power - p.max_back_tackle_power)
               * (1.0 - abs(angle) / math.pi)) * p.tackle_power_rate
        eff *= 1.0 - 0.5 * (abs(math.atan2(by, bx)) / math.pi)
        ax, ay = eff * math.cos(angle + body), eff * math.sin(angle + body)
        pos_rate = 0.5 + 0.5 * (1.0 - fail)
        ball_speed = math.hypot(s.vel[BALL, 0], s.vel[BALL, 1])
        speed_rate = 0.5 + 0.5 * (ball_speed / (p.ball_speed_max * p.ball_decay))
        kick_rand = s.ptype[i, T_KICK_RAND] * self.kick_rand_factor[i]
        max_rand = kick_rand * p.tackle_rand_factor * (pos_rate + speed_rate)  # power_rate 1 (v12+)
        r = self._uniform(0.0, max_rand)
        th = self._uniform(-math.pi, math.pi)
        ax, ay = ax + r * math.cos(th), ay + r * math.sin(th)
        s.ball_catcher = -1
        s.acc[BALL, 0] += ax
        s.acc[BALL, 1] += ay
        self.hooks.tackle_taken(i, foul, math.hypot(ax, ay))
        return True

    def _opponent_can_kick(self, i: int) -> bool:
        """Whether an enabled opponent of ``i`` has the ball in its kickable area."""
        s = self.state
        for j in np.flatnonzero(s.enabled & (SIDES != SIDES[i])):
            j = int(j)
            rx, ry = s.pos[BALL, 0] - s.pos[j, 0], s.pos[BALL, 1] - s.pos[j, 1]
            if rx * rx + ry * ry <= self.kickable_area(j) ** 2:
                return True
        return False

    # ---- catch ----------------------------------------------------------------------------------

    def catch(self, i: int, dir: float) -> bool:
        """``(catch DIR)`` by a goalie; True if the ball was caught.

        Sets CATCH; a non-goalie, a goalie under catch ban or a mode other than
        play_on and the penalty modes gives CATCH_FAULT.  Otherwise the ban
        starts, and the ball (in the frame of ``body + dir``, dir clamped to
        [min_catch_angle, max_catch_angle]) is caught with
        :func:`catch_success_probability`: the goalie steps to touch it, faces
        it and stops, the referee hears ``ball_touched`` and ``ball_caught``
        (and the server says ``goalie_catch_ball_<side>``); a failed draw
        reflects the ball's velocity across the catch direction
        (``ball_punched``).
        """

        s, p = self.state, self.params
        d = min(max(dir, p.min_catch_angle), p.max_catch_angle)
        s.flags[i] |= CATCH
        if not s.goalie[i] or s.catch_ban[i] > 0 or (
            s.play_mode != PlayMode.play_on and s.play_mode not in PENALTY_MODES
        ):
            s.flags[i] |= CATCH_FAULT
            return False
        s.catch_ban[i] = p.catch_ban_cycle
        catch_angle = s.body_committed[i] + math.radians(min(max(d, p.minmoment), p.maxmoment))
        rx, ry = s.pos[BALL, 0] - s.pos[i, 0], s.pos[BALL, 1] - s.pos[i, 1]
        x, y = _rotate(rx, ry, -catch_angle)
        prob = catch_success_probability(p, s.ptype[i, T_CATCH_STRETCH], x, y)
        if prob is None:
            s.flags[i] |= CATCH_FAULT
            return False
        caught = bool(self.rng.random() < prob)
        if caught:
            r = math.hypot(rx, ry)
            k = (r - p.ball_size - s.ptype[i, T_SIZE]) / max(r, 1.0e-10)
            s.pos[i, 0] += rx * k
            s.pos[i, 1] += ry * k
            s.body[i] = math.atan2(ry * k, rx * k)
            s.vel[i] = 0.0
            if s.play_mode not in PENALTY_MODES:
                s.referee_said.append("goalie_catch_ball_" + ("l" if SIDES[i] > 0 else "r"))
            self.collisions()
            self.hooks.ball_touched(i)
            self.hooks.ball_caught(i)
            if s.play_mode in (PlayMode.free_kick_l, PlayMode.free_kick_r):
                s.ball_catcher = i
        else:
            s.flags[i] |= CATCH_FAULT
            vx, vy = s.vel[BALL]
            fx, fy = _rotate(vx, vy, -catch_angle)
            nx, ny = _rotate(-fx, fy, catch_angle)
            s.acc[BALL, 0] += nx - vx
            s.acc[BALL, 1] += ny - vy
            self.hooks.ball_touched(i)
            self.hooks.ball_punched(i)
        s.counts[i, C_CATCH] += 1
        s.goalie_moves[i] = 0
        return caught

    # ---- move, arm ------------------------------------------------------------------------------

    def move_to(self, i: int, x: float, y: float) -> None:
        """``(move X Y)`` placed at server coordinates (x, y) (the caller turns own-side ones).

        The caller decides whether the move is allowed (play mode, goalie moves).
        Velocity is kept, as in ``Player::move``; before kick-off and after a
        goal, overlaps are resolved at once (``Stadium::collisions``).  Counted.
        """
        s = self.state
        s.leg_set[i] = True
        s.pos[i] = x, y
        if s.play_mode in MOVE_COLLIDE_MODES:
            self.collisions()
        s.counts[i, C_MOVE] += 1

    def pointto(self, i: int, dist: float, dir: float) -> bool:
        """``(pointto DIST DIR)``: point at the spot (dist, dir) from the face; False while banned."""
        s, p = self.state, self.params
        if s.arm_timer[i] < p.point_to_ban:
            return False
        dx, dy = _rotate(dist * math.cos(math.radians(dir)), dist * math.sin(math.radians(dir)),
                         s.body_committed[i] + s.neck_committed[i])
        s.arm_target[i] = s.pos[i, 0] + dx, s.pos[i, 1] + dy
        s.arm_timer[i] = 0
        s.counts[i, C_POINTTO] += 1
        return True

    def pointto_off(self, i: int) -> bool:
        """``(pointto off)``: stop pointing; False while banned."""
        s, p = self.state, self.params
        if s.arm_timer[i] < p.point_to_ban:
            return False
        s.arm_target[i] = 0.0
        s.arm_timer[i] = p.point_to_duration
        s.counts[i, C_POINTTO] += 1
        return True

