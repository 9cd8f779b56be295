"""The referee of the soccer server: play modes, restarts and the rule referees in the server's order.

:class:`Referee` is what the world talks to.  It plays the part of the
reference ``Stadium`` for refereeing (``changePlayMode``, ``placeBall``,
``kickOff``, ``callHalfTime``, cards, referee audio) and owns the rule
referees ``TimeRef, BallStuckRef, OffsideRef, FreeKickRef, TouchRef,
CatchRef, FoulRef`` (``src/referee.cpp``), called in that order.

It implements the physics' ``TouchHooks`` by duck typing: physics calls
``ball_touched``, ``kick_taken``, ``failed_kick``, ``tackle_taken``,
``failed_tackle``, ``ball_caught``, ``ball_punched`` at the moment the
server calls its referees, and the world calls :meth:`Referee.analyse` once
per step where ``Stadium::step`` does (spec §3).  Messages players hear from
the referee are appended to ``state.referee_said`` in the order the server
sends them.  All memory (last toucher, offside candidates, timers) lives in
these objects; the shared :class:`GameState` only carries the outcome.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.server.field import PlayMode
from domains.soccer.server.referee import placement
from domains.soccer.server.referee.base import SubReferee
from domains.soccer.server.referee.discipline import CatchRef, FoulRef
from domains.soccer.server.referee.modes import (
    NEUTRAL,
    PENALTY_MODES,
    PM,
    by_side,
    kicker_side_of,
    side_str,
)
from domains.soccer.server.referee.offside import OffsideRef
from domains.soccer.server.referee.rules import BallStuckRef, TimeRef, TouchRef
from domains.soccer.server.referee.set_plays import FreeKickRef
from domains.soccer.server.state import (
    BALL,
    DISCARD,
    LEFT,
    RED_CARD,
    RIGHT,
    YELLOW_CARD,
    GameState,
    side_of,
    unum_of,
)


def _cycles(seconds: int, params: ServerParams) -> int:
    # ServerParam::setHalfTime: seconds * 1000 / (sim_step / slow_down) + 0.5, truncated
    scaler = 1000.0 / (params.simulator_step / params.slow_down_factor)
    return int(seconds * scaler + 0.5)


class Referee:
    """Referee of one game over ``state`` (see the module docstring).

    ``rng`` draws the random own-half spots before a kick-off and the foul
    detection.  ``recover(i)`` restores player ``i``'s stamina (physics'
    ``recover_all``) at the kick-off of each normal half; ``on_first_kick_off()``
    runs at the kick-off at time 0, before ``kick_off_l`` is announced
    (the hetero type assignment); ``collisions()`` (physics) runs after players
    are pushed away from the ball, as the server does; ``on_half_time()`` runs
    at every half's end (the server turns the wind round: ``Weather::halfTime``).

    ``enabled=False`` is the server's trainer mode (``coach=true``): no rule
    referee exists (hooks and :meth:`analyse` do nothing), while
    :meth:`change_mode`, :meth:`kick_off`, :meth:`drop_ball` and
    :meth:`call_foul` still work.
    """

    def __init__(self, params: ServerParams, state: GameState, rng: np.random.Generator, *,
                 enabled: bool = True,
                 recover: Callable[[int], None] | None = None,
                 on_first_kick_off: Callable[[], None] | None = None,
                 collisions: Callable[[], None] | None = None,
                 on_half_time: Callable[[], None] | None = None) -> None:
        self.params = params
        self.state = state
        self.rng = rng
        self.enabled = enabled
        self._recover = recover
        self._on_first_kick_off = on_first_kick_off
        self._collisions = collisions
        self._on_half_time = on_half_time
        self.half_time = _cycles(params.half_time, params)
        self.extra_half_time = _cycles(max(params.extra_half_time, 0), params)
        self.ball_size = params.ball_size
        #: the side to take the next restart (``Stadium::kickOffSide``)
        self.kick_off_side = LEFT
        #: fouls charged to each player (``Player::incFoulCount``), for statistics
        self.foul_counts = np.zeros(22, dtype=np.int64)
        self.time_ref = TimeRef(self)
        self.ball_stuck_ref = BallStuckRef(self)
        self.offside_ref = OffsideRef(self)
        self.free_kick_ref = FreeKickRef(self)
        self.touch_ref = TouchRef(self)
        self.catch_ref = CatchRef(self)
        self.foul_ref = FoulRef(self)
        self.rules: tuple[SubReferee, ...] = (
            self.time_ref, self.ball_stuck_ref, self.offside_ref, self.free_kick_ref,
            self.touch_ref, self.catch_ref, self.foul_ref,
        ) if enabled else ()

    # --- what the world calls ----------------------------------------------------------------

    def analyse(self) -> None:
        """Run every rule referee once, in the server's order (the step's ``analyse``)."""
        for rule in self.rules:
            rule.analyse()

    def kick_off(self, side: int | None = None) -> bool:
        """Start a half if the clock is at a half's start (``Stadium::kickOff``).

        The side follows the server (left in even halves, right in odd ones);
        ``side`` forces it.  Players are recovered (``recover``) in normal
        time, ``on_first_kick_off`` runs at time 0 before the kick-off is announced.
        Returns False (and does nothing) when the time is not a half's start.
        """
        p = self.params
        half, extra = self.half_time, self.extra_half_time
        normal = half * p.nr_normal_halfs
        t = self.state.time
        at_start = (half <= 0 or (t <= normal and t % half == 0)
                    or (t > normal and extra > 0 and (t - normal) % extra == 0))
        if not at_start:
            return False
        if side is None:
            current, length = t, half
            if t > normal:
                current, length = t - normal, extra
            side = LEFT if length <= 0 or (current // length) % 2 == 0 else RIGHT
        if p.nr_normal_halfs >= 0 and t < half * p.nr_normal_halfs:
            self.recover_players()
        self.place_ball(np.zeros(2), side)
        if t == 0 and self._on_first_kick_off is not None:
            self._on_first_kick_off()
        self.change_mode(by_side(side, PM.kick_off_l, PM.kick_off_r))
        return True

    def change_mode(self, pm: PlayMode) -> None:
        """Set the play mode, tell every rule referee, announce it (``Stadium::changePlayMode``).

        Players hear the mode's name, except for goal modes (the goal itself is
        announced as ``goal_l_N`` by the referee that saw it).
        """
        pm = PlayMode(pm)
        self.state.play_mode = pm
        for rule in self.rules:
            rule.play_mode_change(pm)
        side = kicker_side_of(pm)
        if side is not None:
            self.kick_off_side = side
        if pm not in (PM.goal_l, PM.goal_r):
            self.say(pm.text)

    def say(self, message: str) -> None:
        """A referee message every player hears (``Stadium::sendRefereeAudio``)."""
        self.state.referee_said.append(message)

    def drop_ball(self, pos: np.ndarray) -> None:
        """Drop the ball at ``pos`` and play on (``Stadium::dropBall``, the monitor's drop ball)."""
        self.clear_ball_catcher()
        self.place_ball(placement.truncate_to_pitch(np.asarray(pos, float)), NEUTRAL, PM.drop_ball)
        placement.place_players_in_field(self.state)
        if self.state.play_mode not in PENALTY_MODES:
            self.change_mode(PM.play_on)

    def call_foul(self, side: int, pos: np.ndarray) -> None:
        """A foul by ``side``'s opponents called from outside (``Stadium::callFoul``, dispfoul).

        Says ``foul_X`` (X the fouling side) and gives ``side`` a free kick at ``pos``.
        """
        if self.state.play_mode in PENALTY_MODES:
            return
        self.say(f"foul_{side_str(-side)}")
        self.clear_ball_catcher()
        pos = placement.truncate_to_pitch(np.asarray(pos, float))
        self.place_ball(pos, side, by_side(side, PM.free_kick_l, PM.free_kick_r))
        placement.place_players_in_field(self.state)
        self.clear_ball_catcher()

    # --- the physics hooks (TouchHooks) ---------------------------------------------------------

    def _accel(self, accel_r: float | None) -> float:
        if accel_r is not None:
            return float(accel_r)
        a = self.state.acc[BALL]
        return float(np.hypot(a[0], a[1]))

    def ball_touched(self, i: int) -> None:
        """Player ``i`` collided with the ball."""
        for rule in self.rules:
            rule.ball_touched(i)

    def kick_taken(self, i: int, accel_r: float | None = None) -> None:
        """Player ``i`` kicked the ball (after the kick's push; ``accel_r`` defaults to |ball acc|)."""
        a = self._accel(accel_r)
        for rule in self.rules:
            rule.kick_taken(i, a)

    def failed_kick(self, i: int) -> None:
        """Player ``i`` kicked with the ball out of reach."""
        for rule in self.rules:
            rule.failed_kick(i)

    def tackle_taken(self, i: int, foul: bool = False, accel_r: float | None = None) -> None:
        """Player ``i``'s tackle moved the ball (``foul``: the tackle was intentional, ``on``)."""
        a = self._accel(accel_r)
        for rule in self.rules:
            rule.tackle_taken(i, a, bool(foul))

    def failed_tackle(self, i: int, foul: bool = False) -> None:
        """Player ``i``'s tackle missed."""
        for rule in self.rules:
            rule.failed_tackle(i, bool(foul))

    def ball_caught(self, i: int) -> None:
        """Goalie ``i`` caught the ball (the referees' part of ``Stadium::ballCaught``).

        Physics does the stadium's part around it, as the server does: the
        ``goalie_catch_ball_X`` message, collisions, :meth:`ball_touched` first,
        and afterwards ``state.ball_catcher = i`` if the mode is then a free kick.
        """
        for rule in self.rules:
            rule.ball_caught(i)

    def ball_punched(self, i: int) -> None:
        """Goalie ``i``'s catch failed and the ball bounced off him (after :meth:`ball_touched`)."""
        for rule in self.rules:
            rule.ball_punched(i)

    # --- stadium helpers the rules use ----------------------------------------------------------

    def team_enabled(self, side: int) -> bool:
        name = self.state.team_names[0 if side == LEFT else 1]
        return bool(name)

    def place_ball(self, pos: np.ndarray, kick_off_side: int, pm: PlayMode | None = None) -> None:
        """Ball at rest at ``pos``; ``kick_off_side`` takes the restart; then ``pm`` (``placeBall``)."""
        s = self.state
        s.pos[BALL] = pos
        s.vel[BALL] = 0.0
        s.acc[BALL] = 0.0
        self.kick_off_side = kick_off_side
        if pm is not None:
            if s.play_mode in PENALTY_MODES and pm in (PM.play_on, PM.drop_ball):
                return
            self.change_mode(pm)

    def clear_ball_catcher(self) -> None:
        self.state.ball_catcher = -1

    def set_player_state(self, i: int, bit: int) -> None:
        if self.state.enabled[i]:
            self.state.flags[i] |= bit

    def recover_players(self) -> None:
        if self._recover is None:
            return
        for i in np.flatnonzero(self.state.enabled):
            self._recover(int(i))

    def score(self, side: int) -> None:
        if self.team_enabled(side):
            self.state.score[0 if side == LEFT else 1] += 1

    def clear_players_from_ball(self, side: int) -> None:
        placement.clear_players_from_ball(self.state, side, self.state.play_mode, self.ball_size,
                                          self._collisions)

    def place_players_in_their_field(self) -> None:
        kick_off_offside = self.params.forbid_kick_off_offside and self.state.play_mode in (
            PM.kick_off_l, PM.kick_off_r)
        placement.place_players_in_their_field(self.state, self.rng, self.kick_off_side,
                                               kick_off_offside)

    def call_half_time(self, kick_off_side: int, half_time_count: int) -> None:
        """Stop for a half's end: ball to the centre, before_kick_off, clock to the half's start."""
        p = self.params
        self.clear_ball_catcher()
        self.place_ball(np.zeros(2), kick_off_side)
        self.change_mode(PM.before_kick_off)
        if half_time_count < p.nr_normal_halfs:
            self.state.time = self.half_time * half_time_count
        else:
            extra_count = half_time_count - p.nr_normal_halfs
            self.state.time = self.half_time * p.nr_normal_halfs + self.extra_half_time * extra_count
        if half_time_count == p.nr_normal_halfs:
            # extra halves start with the stamina capacity restored, nothing else
            self.state.capacity[self.state.enabled] = p.stamina_capacity
        if self._on_half_time is not None:
            self._on_half_time()

    # --- awards (Referee::award*) ------------------------------------------------------------

    def award_free_kick(self, side: int, pos: np.ndarray) -> None:
        pos = placement.move_out_of_penalty(-side, placement.truncate_to_pitch(pos))
        self.place_ball(pos, side, by_side(side, PM.free_kick_l, PM.free_kick_r))

    def award_goal_kick(self, side: int, pos: np.ndarray) -> None:
        y = placement.GOAL_AREA_WIDTH / 2 * (1 if pos[1] > 0 else -1)
        x = (placement.L - placement.GOAL_AREA_LENGTH) * -side
        self.clear_ball_catcher()
        self.place_ball(np.array([x, y]), side, by_side(side, PM.goal_kick_l, PM.goal_kick_r))

    def award_drop_ball(self, pos: np.ndarray) -> None:
        self.clear_ball_catcher()
        pos = placement.move_out_of_penalty(NEUTRAL, placement.truncate_to_pitch(pos))
        self.place_ball(pos, NEUTRAL, PM.drop_ball)
        placement.place_players_in_field(self.state)
        if self.state.play_mode not in PENALTY_MODES:
            self.change_mode(PM.play_on)

    def award_kick_in(self, side: int, pos: np.ndarray) -> None:
        self.clear_ball_catcher()
        self.place_ball(placement.truncate_to_pitch(pos), side,
                        by_side(side, PM.kick_in_l, PM.kick_in_r))

    def award_corner_kick(self, side: int, pos: np.ndarray) -> None:
        margin = self.params.ckick_margin
        self.clear_ball_catcher()
        y = (placement.W - margin) * (1 if pos[1] > 0 else -1)
        x = (placement.L - margin) * side
        self.place_ball(np.array([x, y]), side, by_side(side, PM.corner_kick_l, PM.corner_kick_r))

    # --- discipline (Stadium::yellowCard / redCard / discardPlayer) -------------------------

    def punish_foul(self, i: int) -> None:
        if self.state.enabled[i]:
            self.foul_counts[i] += 1

    def yellow_card(self, i: int) -> None:
        """Show ``i`` a yellow card; a second one is a red card and sends him off."""
        s = self.state
        if not s.enabled[i]:
            return
        tag = f"{side_str(side_of(i))}_{unum_of(i)}"
        self.say(f"yellow_card_{tag}")
        if s.yellow[i] >= 1:
            self.say(f"red_card_{tag}")
            s.yellow[i] += 1
            self._send_off(i)
        else:
            s.yellow[i] = 1
            s.flags[i] |= YELLOW_CARD

    def red_card(self, i: int) -> None:
        """Show ``i`` a red card and send him off."""
        if not self.state.enabled[i]:
            return
        self.say(f"red_card_{side_str(side_of(i))}_{unum_of(i)}")
        self._send_off(i)

    def _send_off(self, i: int) -> None:
        # Player::redCard -> discard -> disable: off the field beside the top touch line
        s = self.state
        if s.ball_catcher == i:
            self.clear_ball_catcher()
        cards = int(s.flags[i]) & (YELLOW_CARD | RED_CARD)
        s.enabled[i] = False
        s.pos[i] = (-(unum_of(i) * 3 * side_of(i)), -placement.W - 3.0)
        s.vel[i] = 0.0
        s.acc[i] = 0.0
        s.flags[i] = (cards | DISCARD | RED_CARD) & ~YELLOW_CARD
        s.red[i] = True
