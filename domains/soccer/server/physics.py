"""The server's physics: motion, noise, goal posts, collisions, dash and stamina.

:class:`Physics` works on a :class:`~domains.soccer.server.state.GameState`
in place, with the formulas and order of rcssserver 19 (``rcssserver19.md``
§3).  Its methods come in two groups:

* **command effects** (:mod:`domains.soccer.server.commands_effects`), called
  as a player's command arrives: ``dash``, ``dash_leg``, ``turn``,
  ``turn_neck``, ``kick``, ``tackle``, ``catch``, ``move_to``, ``pointto``,
  ``pointto_off``.  The caller (the stadium's command layer) has parsed the
  command and applied the one-body-command-per-cycle rule
  (``state.command_done``) and the play-mode rules for ``move``; these
  methods do the physical effect and the checks the server makes inside
  them (kickable area, goalie and catch ban, tackle area), set the state
  bits and count the command as the server counts it;
* **step parts**, called by the stadium in the order of ``Stadium::step()``:
  :meth:`Physics.apply_legs`, :meth:`~Physics.reset_command_flags`, then
  :meth:`~Physics.turn_movable_objects` (before kick-off) or
  :meth:`~Physics.inc_movable_objects`, the referee's ``analyse``,
  :meth:`~Physics.update_stamina` and, after the display/log,
  :meth:`~Physics.reset_state_flags`.

Motion, noise and collisions are vectorised with numpy over the 23 objects
(positions and velocities seen as complex numbers ``x + iy``, sharing the
state's memory); goal posts are detected in bulk and resolved one object at
a time by :mod:`~domains.soccer.server.posts`, for the few objects near a
post.  All randomness comes from the generator given to the constructor.
The referee hears about touches through :class:`TouchHooks`.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.server import collide_kernel
from domains.soccer.server.angles import normalize
from domains.soccer.server.collisions import Collisions
from domains.soccer.server.commands_effects import CommandEffects
from domains.soccer.server.field import EPS, GOAL_POST_RADIUS, PITCH_HALF_LENGTH
from domains.soccer.server.posts import post_move
from domains.soccer.server.state import (
    BALL,
    C_DASH,
    DISCARD,
    FOUL_CHARGED,
    GOALIE,
    KICK,
    KICK_FAULT,
    N_PLAYERS,
    POST_COLLIDE,
    RED_CARD,
    SIDES,
    STAND,
    T_DASH_POWER_RATE,
    T_DECAY,
    T_EFFORT_MAX,
    T_EFFORT_MIN,
    T_EXTRA_STAMINA,
    T_SIZE,
    T_SPEED_MAX,
    T_STAMINA_INC_MAX,
    TACKLE,
    TACKLE_FAULT,
    YELLOW_CARD,
    GameState,
)

#: the server's ServerParam::WIND_WEIGHT
WIND_WEIGHT = 10000.0

_KEEP_FLAGS = STAND | GOALIE | DISCARD | YELLOW_CARD | RED_CARD


class TouchHooks(Protocol):
    """What the referee is told, at the moments the server tells its referees.

    ``i`` is the player index.  ``ball_touched`` comes from ball–player
    collisions and before ``ball_caught``/``ball_punched``; ``kick_taken``
    after the kick's acceleration is on the ball, with its magnitude
    ``accel_r`` (noise included, before the 2.7 cap, as the server passes it);
    ``failed_kick`` for a kick outside the kickable area (not for kicks
    refused by the play mode); ``tackle_taken``/``failed_tackle`` with
    whether the tackle counted as an intentional foul.
    """

    def ball_touched(self, i: int) -> None: ...
    def kick_taken(self, i: int, accel_r: float) -> None: ...
    def failed_kick(self, i: int) -> None: ...
    def tackle_taken(self, i: int, foul: bool, accel_r: float) -> None: ...
    def failed_tackle(self, i: int, foul: bool) -> None: ...
    def ball_caught(self, i: int) -> None: ...
    def ball_punched(self, i: int) -> None: ...


class NullHooks:
    """Hooks that do nothing (trainer mode without a referee, tests)."""

    def ball_touched(self, i: int) -> None:
        pass

    def kick_taken(self, i: int, accel_r: float) -> None:
        pass

    def failed_kick(self, i: int) -> None:
        pass

    def tackle_taken(self, i: int, foul: bool, accel_r: float) -> None:
        pass

    def failed_tackle(self, i: int, foul: bool) -> None:
        pass

    def ball_caught(self, i: int) -> None:
        pass

    def ball_punched(self, i: int) -> None:
        pass


class Physics(CommandEffects, Collisions):
    """The physics of one game on ``state`` (see the module docstring)."""

    def __init__(self, params: ServerParams, state: GameState, rng: np.random.Generator,
                 hooks: TouchHooks | None = None) -> None:
        self.params = params
        self.state = state
        self.rng = rng
        self.hooks: TouchHooks = hooks if hooks is not None else NullHooks()
        p = params
        # per-player actuator noise (Player::init: player_rand, times the team factor if
        # team_actuator_noise) and the team factor on each type's kick_rand
        team_noise = p.team_actuator_noise
        randp = np.where(
            SIDES > 0, p.player_rand * (p.prand_factor_l if team_noise else 1.0),
            p.player_rand * (p.prand_factor_r if team_noise else 1.0))
        self.player_randp: list[float] = randp.tolist()
        self.kick_rand_factor: list[float] = np.where(
            SIDES > 0, p.kick_rand_factor_l if team_noise else 1.0,
            p.kick_rand_factor_r if team_noise else 1.0).tolist()
        self._randp = np.append(randp, p.ball_rand)
        self._slowness = np.where(SIDES > 0, p.slowness_on_top_for_left_team,
                                  p.slowness_on_top_for_right_team)
        self._weight = np.append(np.full(N_PLAYERS, p.player_weight), p.ball_weight)
        self._max_accel = np.append(np.full(N_PLAYERS, p.player_accel_max), p.ball_accel_max)
        self._max_speed = np.empty(23)
        self._decay = np.empty(23)
        self._size = np.empty(23)
        self._max_speed[BALL], self._decay[BALL], self._size[BALL] = (
            p.ball_speed_max, p.ball_decay, p.ball_size)
        # Weather::init: the wind (zero unless wind_rand > 0 or wind_random)
        if p.wind_none:
            self.wind_vector, self.wind_rand = np.zeros(2), 0.0
        elif p.wind_random:
            force, ang = rng.uniform(0.0, 100.0), rng.uniform(-math.pi, math.pi)
            self.wind_vector = force * np.array([math.cos(ang), math.sin(ang)])
            self.wind_rand = rng.uniform(0.0, 0.5)
        else:
            ang = math.radians(p.wind_dir)
            self.wind_vector = p.wind_force * np.array([math.cos(ang), math.sin(ang)])
            self.wind_rand = p.wind_rand
        self._any_slowness = bool(np.any(self._slowness != 1.0))
        self._neg_randp = -self._randp
        self._views: dict[int, np.ndarray] = {}
        self._limits_key = b""
        self._limits = np.empty(0)
        self._buffers = collide_kernel.buffers()
        # each leg's dash direction rate and unit vector (relative to the body), set by dash_leg
        self._leg_rate = np.zeros((N_PLAYERS, 2))
        self._leg_unit = np.ones((N_PLAYERS, 2), dtype=np.complex128)
        # Arm::Arm: the timer starts at point_to_duration (not pointing, movable)
        state.arm_timer[:] = p.point_to_duration

    # ---- per-object constants (types can change at substitutions) ---------------------------

    def _refresh_constants(self) -> None:
        t = self.state.ptype
        self._max_speed[:N_PLAYERS] = t[:, T_SPEED_MAX]
        self._decay[:N_PLAYERS] = t[:, T_DECAY]
        self._size[:N_PLAYERS] = t[:, T_SIZE]

    # ---- step part 1: dash legs, command flags, arm ------------------------------------------

    def apply_legs(self) -> None:
        """``Player::applyLegsEffect`` for every player: the v19 bipedal dash.

        Each dashing leg costs ``power/2`` stamina (``-power`` if negative),
        limited in total to ``stamina + extra_stamina``; each leg's
        acceleration is ``effort * power' * dir_rate * dash_power_rate`` along
        ``body + dir``; the player gets the mean of both legs' velocities and,
        if the left leg dashed, turns by the difference of their components
        along the body over twice the player size (with turn noise).  Legs are
        set by :meth:`dash` / :meth:`dash_leg` (which also keep each leg's
        direction rate and unit vector for this step).
        """
        s, p = self.state, self.params
        dash = s.leg_dash
        if not dash.any():
            return
        s.counts[:, C_DASH] += dash[:, 0] | dash[:, 1]
        t = s.ptype
        power = s.leg_power  # 0 for legs that did not dash (reset every step)
        signed = p.min_dash_power < 0.0
        cons = np.where(power < 0.0, -power, 0.5 * power) if signed else 0.5 * power
        total = cons[:, 0] + cons[:, 1]
        act = total >= 1.0e-5
        consumed = np.minimum(total, s.stamina + t[:, T_EXTRA_STAMINA])
        ratio = consumed / np.where(act, total, 1.0)
        if signed:
            cons *= ratio[:, None]
            eff = np.minimum(np.maximum(np.where(power < 0.0, -cons, 2.0 * cons),
                                        p.min_dash_power), p.max_dash_power)
        else:
            eff = power * ratio[:, None]  # 2 * the leg's share, within [0, max_dash_power]
        mag = eff * self._leg_rate
        mag *= (s.effort * t[:, T_DASH_POWER_RATE])[:, None]
        if signed:
            mag = np.abs(mag)
            mag = np.where(eff < 0.0, -mag, mag)
        if self._any_slowness:
            mag /= np.where(s.pos[:N_PLAYERS, 1] < 0.0, self._slowness, 1.0)[:, None]
        body_unit = np.exp(1j * s.body_committed)
        accel = (mag * self._leg_unit) * body_unit[:, None]  # per leg, complex
        self._z(s.acc)[:N_PLAYERS] += (accel[:, 0] + accel[:, 1]) * 0.5
        # the server tests the left leg twice, so only a dashing left leg turns the body;
        # equal legs turn it by 0, which resets it to the committed angle
        turning = act & dash[:, 0]
        np.copyto(s.body, s.body_committed, where=turning)
        uneven = turning & (accel[:, 0] != accel[:, 1])
        if uneven.any():
            for i in np.flatnonzero(uneven).tolist():
                along = ((accel[i, 0] - accel[i, 1]) * body_unit[i].conjugate()).real
                omega = along / (2.0 * t[i, T_SIZE])
                randp = self.player_randp[i]
                noise = self._uniform(-randp, randp)
                s.body[i] = normalize(float(s.body_committed[i]) + (1.0 + noise) * omega)
        np.copyto(s.stamina, np.maximum(0.0, s.stamina - consumed), where=act)

    def _z(self, arr: np.ndarray) -> np.ndarray:
        """The (23, 2) float array ``arr`` seen as 23 complex numbers x + iy (shares memory)."""
        view = self._views.get(id(arr))
        if view is None:
            if len(self._views) > 8:  # the state's arrays were replaced; forget old views
                self._views.clear()
            view = self._views[id(arr)] = arr.view(np.complex128)[:, 0]
        return view

    def reset_command_flags(self) -> None:
        """``Player::resetCommandFlags`` and ``incArmAge`` for every player (step start).

        Kick/dash cycles count down (``kicked()`` is ``kick_cycles >= 0``),
        tackle and foul cycles count down to 0; a player may act again only
        when ``kick_cycles <= 0`` and it is neither tackle- nor foul-frozen.
        """
        s = self.state
        s.kick_cycles -= s.kick_cycles >= 0
        s.dash_cycles -= s.dash_cycles >= 0
        s.tackle_cycles -= s.tackle_cycles > 0
        s.foul_cycles -= s.foul_cycles > 0
        free = (s.kick_cycles <= 0) & (s.tackle_cycles == 0) & (s.foul_cycles == 0)
        s.command_done &= ~free
        s.turn_neck_done.fill(False)
        s.leg_set.fill(False)
        s.leg_dash.fill(False)
        s.leg_power.fill(0.0)
        s.leg_dir.fill(0.0)
        s.arm_timer += 1

    # ---- step part 2: motion ---------------------------------------------------------------

    def turn_movable_objects(self) -> None:
        """Before kick-off: players commit body and neck angles, and stop (``Player::turnImpl``)."""
        s = self.state
        on = s.enabled
        np.copyto(s.body_committed, s.body, where=on)
        np.copyto(s.neck_committed, s.neck, where=on)
        s.vel[:N_PLAYERS][on] = 0.0
        s.acc[:N_PLAYERS][on] = 0.0

    def inc_movable_objects(self) -> None:
        """``Stadium::incMovableObjects``: move every object, resolve collisions, carry a caught ball.

        Per object (``MPObject::_inc``): the acceleration is capped at the
        object's max accel and the speed at its max speed (only when there
        was an acceleration), players commit their angles, noise
        ``polar(U(0, rand*|v|), U(-pi, pi))`` and wind are added, goal posts
        push out and reflect, then ``pos += vel``, ``vel *= decay``, accel 0.
        Disabled players do not move.
        """
        s, p = self.state, self.params
        self._refresh_constants()
        on = s.enabled
        all_on = bool(on.all())
        if not all_on:
            parked_pos, parked_vel = s.pos[:N_PLAYERS][~on], s.vel[:N_PLAYERS][~on]
        zpos, zvel, zacc = self._z(s.pos), self._z(s.vel), self._z(s.acc)
        max_a, max_s = self._max_accel, self._max_speed
        if self._any_slowness:
            factor = np.append(np.where(s.pos[:N_PLAYERS, 1] < 0.0, self._slowness, 1.0), 1.0)
            max_a, max_s = max_a * factor, max_s * factor
        amag = np.abs(zacc)
        zvel += zacc * np.minimum(1.0, max_a / np.maximum(amag, 1e-300))
        zvel *= np.where(amag > 0.0, np.minimum(1.0, max_s / np.maximum(np.abs(zvel), 1e-300)), 1.0)

        if all_on:
            s.body_committed[:] = s.body
            s.neck_committed[:] = s.neck
        else:
            np.copyto(s.body_committed, s.body, where=on)
            np.copyto(s.neck_committed, s.neck, where=on)

        # noise polar(U(0, rand*|v|), U(-pi, pi)); exp(i(2 pi u - pi)) = -exp(2 pi i u)
        u = self.rng.random((2, 23))
        zvel += (u[0] * self._neg_randp * np.abs(zvel)) * np.exp((2j * math.pi) * u[1])
        if self.wind_rand >= EPS:
            w = self.wind_vector + self.rng.uniform(-self.wind_rand, self.wind_rand, (23, 2))
            s.vel[:] += np.abs(zvel)[:, None] * w / (self._weight[:, None] * WIND_WEIGHT)

        near = self._near_post(s.pos, np.abs(zvel))
        if near is not None:
            new_pos = s.pos + s.vel
            for k in near.tolist():
                if k < N_PLAYERS and not on[k]:
                    continue
                (nx, ny), (vx, vy), hit = post_move(
                    (float(s.pos[k, 0]), float(s.pos[k, 1])), (float(s.vel[k, 0]), float(s.vel[k, 1])),
                    float(self._size[k]), p.goal_width, GOAL_POST_RADIUS,
                    lambda a, b: float(self.rng.uniform(a, b)))
                new_pos[k] = nx, ny
                s.vel[k] = vx, vy
                if hit and k < N_PLAYERS:
                    s.flags[k] |= POST_COLLIDE
            s.pos[:] = new_pos
        else:
            zpos += zvel
        zvel *= self._decay
        zacc.fill(0.0)
        if not all_on:
            s.pos[:N_PLAYERS][~on] = parked_pos
            s.vel[:N_PLAYERS][~on] = parked_vel

        self._collide()
        if s.ball_catcher >= 0:
            c = s.ball_catcher
            zpos[BALL] = zpos[c] + (self._size[c] + p.ball_size) * np.exp(1j * s.body_committed[c])

    def _near_post(self, pos: np.ndarray, speed: np.ndarray) -> np.ndarray | None:
        """Indices of objects that may touch a goal post this cycle (a cheap, conservative test)."""
        px = PITCH_HALF_LENGTH - GOAL_POST_RADIUS
        ax = np.abs(pos[:, 0])
        if ax.max() < px - (speed.max() + GOAL_POST_RADIUS + 1.0 + 1.0e-6):
            return None  # nobody within reach of a goal line (sizes are below 1 m)
        reach = speed + (GOAL_POST_RADIUS + 1.0e-6) + self._size
        py = self.params.goal_width * 0.5 + GOAL_POST_RADIUS
        close = np.hypot(ax - px, np.abs(pos[:, 1]) - py) <= reach
        return np.flatnonzero(close) if close.any() else None

    # ---- step part 3: stamina ----------------------------------------------------------------

    def update_stamina(self) -> None:
        """``Player::updateStamina`` for every enabled player (after motion), and the catch-ban
        countdown of ``Player::updateCapacity`` that follows it (the hearing capacity it also
        restores is the audio module's)."""
        s, p = self.state, self.params
        on = s.enabled
        t = s.ptype
        st_max = p.stamina_max
        stamina = s.stamina
        # (most cycles nobody is tired or below effort_max: test before computing)
        low = on & (stamina <= p.recover_dec_thr * st_max)
        if low.any():
            # "if r > min: r -= dec; if r < min: r = min" is max(min, r - dec) in every case
            np.copyto(s.recovery, np.maximum(p.recover_min, s.recovery - p.recover_dec), where=low)
        low = on & (stamina <= p.effort_dec_thr * st_max)
        if low.any():
            np.copyto(s.effort, np.maximum(t[:, T_EFFORT_MIN], s.effort - p.effort_dec), where=low)
        e_max = t[:, T_EFFORT_MAX]
        rise = s.effort < e_max
        if rise.any():
            np.copyto(s.effort, np.minimum(e_max, s.effort + p.effort_inc),
                      where=rise & on & (stamina >= p.effort_inc_thr * st_max))
        # inc <= 8000 - stamina and <= capacity, so neither needs clamping afterwards
        inc = np.minimum(s.recovery * t[:, T_STAMINA_INC_MAX], st_max - stamina)
        if p.stamina_capacity >= 0.0:
            np.minimum(inc, s.capacity, out=inc)
        inc *= on
        stamina += inc
        if p.stamina_capacity >= 0.0:
            s.capacity -= inc
        s.catch_ban -= on & (s.catch_ban > 0)

    def recover_all(self, i: int) -> None:
        """``Player::recoverAll``: full stamina, recovery 1, the type's effort_max, full capacity.

        (The hearing capacity, also restored by the server here, is the audio module's.)
        """
        s, p = self.state, self.params
        s.stamina[i] = p.stamina_max
        s.recovery[i] = 1.0
        s.effort[i] = s.ptype[i, T_EFFORT_MAX]
        s.capacity[i] = p.stamina_capacity

    def recover_all_players(self) -> None:
        """``Stadium::recoveryPlayers``: :meth:`recover_all` for every enabled player."""
        for i in np.flatnonzero(self.state.enabled):
            self.recover_all(int(i))

    def reset_state_flags(self) -> None:
        """``Player::resetState`` after the display: keep stand/goalie/discard/cards, and the
        kick, tackle and foul bits while those actions still freeze the player."""
        s = self.state
        keep: np.ndarray | int = _KEEP_FLAGS
        for cycles, bits in ((s.kick_cycles, KICK | KICK_FAULT), (s.tackle_cycles, TACKLE | TACKLE_FAULT),
                             (s.foul_cycles, FOUL_CHARGED)):
            frozen = cycles > 0
            if frozen.any():
                keep = keep | np.where(frozen, bits, 0)
        s.flags &= keep

