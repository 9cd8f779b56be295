"""What a player learns at connection: the server's rules and the player types.

:class:`Rules` holds the ``server_param`` values the skills need (defaults are
the server's, so a model built before the message arrives is right for a
default server); :class:`PlayerType` one ``player_type`` with the quantities
derived from it that the skills use every cycle (kickable area, top speed,
the distance covered by n full dashes).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any


@dataclass
class Rules:
    """The server parameters a player's skills depend on (server names, server defaults)."""

    ball_decay: float = 0.94
    ball_size: float = 0.085
    ball_speed_max: float = 3.0
    ball_accel_max: float = 2.7
    player_accel_max: float = 1.0
    max_power: float = 100.0
    min_dash_power: float = 0.0
    max_moment: float = 180.0
    max_neck_moment: float = 180.0
    min_neck_angle: float = -90.0
    max_neck_angle: float = 90.0
    dash_angle_step: float = 1.0
    side_dash_rate: float = 0.4
    back_dash_rate: float = 0.7
    stamina_max: float = 8000.0
    effort_dec_thr: float = 0.3
    recover_dec_thr: float = 0.3
    catchable_area_l: float = 1.2
    catchable_area_w: float = 1.0
    catch_ban_cycle: int = 5
    goalie_max_moves: int = 2
    tackle_dist: float = 2.0
    tackle_back_dist: float = 0.0
    tackle_width: float = 1.25
    tackle_exponent: float = 6.0
    tackle_power_rate: float = 0.027
    max_tackle_power: float = 100.0
    goal_width: float = 14.02
    visible_distance: float = 3.0
    visible_angle: float = 90.0
    quantize_step: float = 0.1
    quantize_step_l: float = 0.01
    half_time: int = 300
    simulator_step: int = 100
    drop_ball_time: int = 100
    player_rand: float = 0.1
    hear_max: int = 1
    hear_inc: int = 1
    hear_decay: int = 1

    @property
    def hears_every_cycle(self) -> bool:
        """Whether a player can hear a teammate every cycle (its hearing capacity comes back
        as fast as a message uses it up); with ``hear_decay`` 2 and ``hear_inc`` 1, only
        every other cycle."""
        return self.hear_decay <= self.hear_inc

    def update(self, params: dict[str, Any]) -> None:
        """Take the values of a ``server_param`` message."""
        for f in fields(self):
            if f.name in params:
                setattr(self, f.name, type(f.default)(params[f.name]))


@dataclass
class PlayerType:
    """One heterogeneous player type (the fields of ``(player_type ...)``) and derived values."""

    id: int = 0
    player_speed_max: float = 1.05
    stamina_inc_max: float = 45.0
    player_decay: float = 0.4
    inertia_moment: float = 5.0
    dash_power_rate: float = 0.006
    player_size: float = 0.3
    kickable_margin: float = 0.7
    kick_rand: float = 0.1
    extra_stamina: float = 50.0
    effort_max: float = 1.0
    effort_min: float = 0.6
    kick_power_rate: float = 0.027
    foul_detect_probability: float = 0.5
    catchable_area_l_stretch: float = 1.0
    #: distance covered by n full-power dashes from standing, n = 0, 1, ... (see :meth:`derive`)
    run_table: list[float] = field(default_factory=list, repr=False)
    kickable_area: float = 0.0
    real_speed_max: float = 0.0

    @classmethod
    def from_message(cls, params: dict[str, Any]) -> PlayerType:
        """The type of a ``player_type`` message's ``params``."""
        known = {f.name for f in fields(cls)}
        t = cls(**{k: v for k, v in params.items() if k in known})
        return t

    def derive(self, rules: Rules) -> PlayerType:
        """Fill the derived values for ``rules``; returns ``self``."""
        self.kickable_area = self.player_size + rules.ball_size + self.kickable_margin
        accel = min(rules.max_power * self.dash_power_rate * self.effort_max, rules.player_accel_max)
        v = covered = 0.0
        table = [0.0]
        for _ in range(80):
            v = min(v + accel, self.player_speed_max)
            covered += v
            table.append(covered)
            v *= self.player_decay
        self.run_table = table
        self.real_speed_max = min(self.player_speed_max, accel / (1.0 - self.player_decay))
        return self

    def dash_cycles(self, distance: float) -> int:
        """Full-power dashes from standing to cover ``distance`` metres (at most 80)."""
        table = self.run_table
        if distance <= 0.0:
            return 0
        n = len(table) - 1
        if distance > table[n]:
            return n
        # the table grows almost linearly after the first cycles: start near the answer
        k = max(1, min(n, int(distance / self.real_speed_max)))
        while k > 1 and table[k - 1] >= distance:
            k -= 1
        while table[k] < distance:
            k += 1
        return k

    def effective_turn(self, moment: float, speed: float) -> float:
        """The body turn (degrees) a ``turn`` of ``moment`` gives at ``speed`` (noise aside)."""
        return moment / (1.0 + self.inertia_moment * speed)

    def catch_reach(self, rules: Rules) -> float:
        """The longest catch distance along the catch direction (``l_max``)."""
        delta = rules.catchable_area_l * (self.catchable_area_l_stretch - 1.0)
        return rules.catchable_area_l + delta

    def kick_rate(self, ball_dist: float, ball_dir_deg: float, rules: Rules) -> float:
        """Kick acceleration per power unit with the ball at ``ball_dist`` (centre to centre)
        and ``ball_dir_deg`` relative to the body (``Player::kick``)."""
        d = ball_dist - self.player_size - rules.ball_size
        return self.kick_power_rate * (1.0 - 0.25 * abs(ball_dir_deg) / 180.0
                                       - 0.25 * max(d, 0.0) / self.kickable_margin)


def default_type(rules: Rules | None = None) -> PlayerType:
    """Type 0 (the server's defaults), derived."""
    return PlayerType().derive(rules or Rules())

