"""Heterogeneous player types, generated exactly as the reference server does.

Type 0 has the server parameters' defaults (``HeteroPlayer(int)`` ->
``setDefault``); types 1..17 come from ``HeteroPlayer()``: up to 1000 trials,
each drawing the trade-off deltas of ``player_param`` and accepting the type
when its real top speed ``maxpower * dash_power_rate * effort_max / (1 -
player_decay)`` lies in ``[player_speed_max_min, player_speed_max]``
(``src/heteroplayer.cpp``).

The server draws the deltas from its own ``std::mt19937`` seeded once with
``player_param random_seed`` (else ``server_param random_seed``, else a random
device) and ``std::uniform_real_distribution<double>``.  Both are reproduced
here bit for bit (:class:`MT19937`, libstdc++'s ``generate_canonical`` with two
32-bit draws), so a seed gives the reference server's very types: seed 42 gives
the ``player_type`` lines captured from rcssserver 19 (see the tests).  Only
when no seed is configured is one drawn from the world's numpy Generator
(the server would use ``std::random_device``).

:func:`apply_type` copies a type's parameters into the shared
:class:`~domains.soccer.server.state.GameState`; :func:`first_kick_off_assignment`
is ``Team::assignPlayerTypes`` (goalie first, then unum order, each type at
most ``pt_max`` times per team).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, fields

import numpy as np

from domains.soccer.params import PlayerParams, ServerParams
from domains.soccer.server.state import N_TEAM, TYPE_FIELDS, GameState

MAX_TRIAL = 1000
EPS = 1.0e-10  # the server's EPS (param.h)
#: sqrt(105^2 + 68^2), ``HeteroPlayer::setDefaultObservationParams``
MAX_DIST_IN_PITCH = math.sqrt(105.0**2 + 68.0**2)


@dataclass(frozen=True)
class HeteroType:
    """One player type; fields in ``HeteroPlayer::printParamsSExp`` order (29 printed values)."""

    id: int
    player_speed_max: float
    stamina_inc_max: float
    player_decay: float
    inertia_moment: float
    dash_power_rate: float
    player_size: float
    kickable_margin: float
    kick_rand: float
    extra_stamina: float
    effort_max: float
    effort_min: float
    # v14
    kick_power_rate: float
    foul_detect_probability: float
    catchable_area_l_stretch: float
    # v18
    unum_far_length: float = 20.0
    unum_too_far_length: float = 40.0
    team_far_length: float = MAX_DIST_IN_PITCH
    team_too_far_length: float = MAX_DIST_IN_PITCH
    player_max_observation_length: float = MAX_DIST_IN_PITCH
    ball_vel_far_length: float = 20.0
    ball_vel_too_far_length: float = 40.0
    ball_max_observation_length: float = MAX_DIST_IN_PITCH
    flag_chg_far_length: float = 20.0
    flag_chg_too_far_length: float = 40.0
    flag_max_observation_length: float = MAX_DIST_IN_PITCH
    # v19
    dist_noise_rate: float = 0.0125
    focus_dist_noise_rate: float = 0.0125
    land_dist_noise_rate: float = 0.00125
    land_focus_dist_noise_rate: float = 0.00125

    def printed(self) -> tuple[tuple[str, float], ...]:
        """(name, value) of the 29 printed fields, in the server's order."""
        return tuple((f.name, getattr(self, f.name)) for f in fields(self)[1:])

    def type_row(self) -> np.ndarray:
        """The values of ``state.TYPE_FIELDS`` (a row of ``GameState.ptype``)."""
        return np.array([getattr(self, name) for name in TYPE_FIELDS], dtype=np.float64)

    def kickable(self, ball_size: float) -> float:
        """The kickable distance ``player_size + ball_size + kickable_margin`` (``Player::kick``)."""
        return self.player_size + ball_size + self.kickable_margin


#: names of the 29 printed fields, in order
PRINTED_FIELDS = tuple(f.name for f in fields(HeteroType)[1:])
#: how many of the printed fields a client of protocol version v gets (printParamsSExp)
FIELDS_FOR_VERSION = ((19, 29), (18, 25), (14, 14), (0, 11))


def printed_field_count(version: float) -> int:
    """Number of ``player_type`` fields printed for a client of protocol ``version``."""
    for min_version, count in FIELDS_FOR_VERSION:
        if version >= min_version:
            return count
    return 11


class MT19937:
    """``std::mt19937`` (32-bit Mersenne Twister) with ``seed(int)`` as libstdc++ seeds it."""

    def __init__(self, seed: int) -> None:
        mt = [0] * 624
        mt[0] = seed & 0xFFFFFFFF
        for i in range(1, 624):
            prev = mt[i - 1]
            mt[i] = (1812433253 * (prev ^ (prev >> 30)) + i) & 0xFFFFFFFF
        self._mt = mt
        self._index = 624

    def _twist(self) -> None:
        mt = self._mt
        for k in range(624):
            y = (mt[k] & 0x80000000) | (mt[(k + 1) % 624] & 0x7FFFFFFF)
            mt[k] = mt[(k + 397) % 624] ^ (y >> 1) ^ (0x9908B0DF if y & 1 else 0)
        self._index = 0

    def next_u32(self) -> int:
        """The next 32-bit output."""
        if self._index >= 624:
            self._twist()
        y = self._mt[self._index]
        self._index += 1
        y ^= y >> 11
        y ^= (y << 7) & 0x9D2C5680
        y ^= (y << 15) & 0xEFC60000
        y ^= y >> 18
        return y

    def canonical(self) -> float:
        """libstdc++ ``generate_canonical<double, 53>``: two draws, ``(a + b*2^32) / 2^64``, < 1."""
        s = self.next_u32() + self.next_u32() * 4294967296.0
        r = s / 18446744073709551616.0
        return math.nextafter(1.0, 0.0) if r >= 1.0 else r

    def uniform(self, lo: float, hi: float) -> float:
        """``std::uniform_real_distribution<double>(lo, hi)(engine)``."""
        return (hi - lo) * self.canonical() + lo


def _delta(engine: MT19937, lo: float, hi: float) -> float:
    """``HeteroPlayer::delta``: ``lo`` without a draw when ``lo == hi``, bounds swapped if reversed."""
    if lo == hi:
        return lo
    if lo > hi:
        lo, hi = hi, lo
    return engine.uniform(lo, hi)


def default_type(sp: ServerParams, type_id: int = 0) -> HeteroType:
    """The default type (``HeteroPlayer::setDefault``) from the server parameters."""
    return HeteroType(
        id=type_id,
        player_speed_max=sp.player_speed_max, stamina_inc_max=sp.stamina_inc_max,
        player_decay=sp.player_decay, inertia_moment=sp.inertia_moment,
        dash_power_rate=sp.dash_power_rate, player_size=sp.player_size,
        kickable_margin=sp.kickable_margin, kick_rand=sp.kick_rand,
        extra_stamina=sp.extra_stamina, effort_max=sp.effort_init, effort_min=sp.effort_min,
        kick_power_rate=sp.kick_power_rate, foul_detect_probability=sp.foul_detect_probability,
        catchable_area_l_stretch=1.0,
        dist_noise_rate=sp.dist_noise_rate, focus_dist_noise_rate=sp.focus_dist_noise_rate,
        land_dist_noise_rate=sp.land_dist_noise_rate,
        land_focus_dist_noise_rate=sp.land_focus_dist_noise_rate,
    )


def _random_type(sp: ServerParams, pp: PlayerParams, engine: MT19937, type_id: int) -> HeteroType:
    """``HeteroPlayer::HeteroPlayer()``: the trial loop, draws in the server's order."""
    for _trial in range(MAX_TRIAL):
        d = _delta(engine, pp.player_speed_max_delta_min, pp.player_speed_max_delta_max)
        speed_max = sp.player_speed_max + d
        if speed_max <= 0.0:
            continue
        stamina_inc = sp.stamina_inc_max + d * pp.stamina_inc_max_delta_factor
        if stamina_inc <= 0.0:
            continue

        d = _delta(engine, pp.player_decay_delta_min, pp.player_decay_delta_max)
        decay = sp.player_decay + d
        if decay <= 0.0:
            continue
        inertia = sp.inertia_moment + d * pp.inertia_moment_delta_factor
        if inertia < 0.0:
            continue

        d = _delta(engine, pp.dash_power_rate_delta_min, pp.dash_power_rate_delta_max)
        dpr = sp.dash_power_rate + d
        if dpr <= 0.0:
            continue
        size = sp.player_size + d * pp.player_size_delta_factor
        if size <= 0.0:
            continue

        d = _delta(engine, pp.new_dash_power_rate_delta_min, pp.new_dash_power_rate_delta_max)
        dpr = sp.dash_power_rate + d
        if dpr <= 0.0:
            continue
        stamina_inc = sp.stamina_inc_max + d * pp.new_stamina_inc_max_delta_factor
        if stamina_inc <= 0.0:
            continue

        d = _delta(engine, pp.kickable_margin_delta_min, pp.kickable_margin_delta_max)
        margin = sp.kickable_margin + d
        if margin <= 0.0:
            continue
        kick_rand = sp.kick_rand + d * pp.kick_rand_delta_factor
        if kick_rand < 0.0:
            continue

        d = _delta(engine, pp.extra_stamina_delta_min, pp.extra_stamina_delta_max)
        extra = sp.extra_stamina + d
        if extra < 0.0:
            continue
        effort_max = sp.effort_init + d * pp.effort_max_delta_factor
        effort_min = sp.effort_min + d * pp.effort_min_delta_factor
        if effort_max <= 0.0 or effort_min <= 0.0:
            continue

        d = _delta(engine, pp.kick_power_rate_delta_min, pp.kick_power_rate_delta_max)
        kick_power_rate = sp.kick_power_rate + d
        foul_detect = sp.foul_detect_probability + d * pp.foul_detect_probability_delta_factor

        stretch = _delta(engine, pp.catchable_area_l_stretch_min, pp.catchable_area_l_stretch_max)

        real_speed_max = (sp.maxpower * dpr * effort_max) / (1.0 - decay)
        if sp.player_speed_max_min - EPS < real_speed_max < speed_max + EPS:
            base = default_type(sp, type_id)
            return HeteroType(
                id=type_id, player_speed_max=speed_max, stamina_inc_max=stamina_inc,
                player_decay=decay, inertia_moment=inertia, dash_power_rate=dpr,
                player_size=size, kickable_margin=margin, kick_rand=kick_rand,
                extra_stamina=extra, effort_max=effort_max, effort_min=effort_min,
                kick_power_rate=kick_power_rate, foul_detect_probability=foul_detect,
                catchable_area_l_stretch=stretch,
                **{name: getattr(base, name) for name in PRINTED_FIELDS[14:]},
            )
    return default_type(sp, type_id)  # "HeteroPlayer set default parameters."


def hetero_seed(sp: ServerParams, pp: PlayerParams, rng: np.random.Generator) -> int:
    """The seed the type generator uses: ``player_param random_seed``, else ``server_param
    random_seed`` (when >= 0), else one drawn from ``rng`` (the server: ``std::random_device``).

    The server then reports it as ``player_param random_seed``; a world should do the same.
    """
    if pp.random_seed >= 0:
        return int(pp.random_seed)
    if sp.random_seed >= 0:
        return int(sp.random_seed)
    return int(rng.integers(0, 2**31 - 1))


def generate_types_from_seed(sp: ServerParams, pp: PlayerParams, seed: int) -> list[HeteroType]:
    """``player_types`` types: 0 = defaults, the others drawn from one mt19937 seeded with ``seed``."""
    engine = MT19937(seed)
    types = [default_type(sp, 0)]
    types.extend(_random_type(sp, pp, engine, i) for i in range(1, pp.player_types))
    return types


def generate_types(sp: ServerParams, pp: PlayerParams, rng: np.random.Generator) -> list[HeteroType]:
    """The game's player types, as the server generates them (see :func:`hetero_seed`)."""
    return generate_types_from_seed(sp, pp, hetero_seed(sp, pp, rng))


def player_types_for_game(
    sp: ServerParams, pp: PlayerParams, rng: np.random.Generator
) -> tuple[PlayerParams, list[HeteroType]]:
    """The game's types and the player parameters with ``random_seed`` set to the seed used,
    as the server reports it (``HeteroPlayer::delta`` stores it in ``PlayerParam``), so the
    ``player_param`` lines of the logs and the init messages name the seed of the types."""
    seed = hetero_seed(sp, pp, rng)
    pp = pp.changed(random_seed=seed)  # type: ignore[assignment]
    return pp, generate_types_from_seed(sp, pp, seed)


def apply_type(state: GameState, i: int, htype: HeteroType) -> None:
    """Give player ``i`` the type ``htype``: ``state.type_id[i]`` and the ``state.ptype`` row.

    Only the type; the server's ``Player::substitute`` also recovers the player
    (``recoverAll``), which is the physics' job.
    """
    state.type_id[i] = htype.id
    state.ptype[i] = htype.type_row()


def first_kick_off_assignment(
    state: GameState,
    types: list[HeteroType],
    pp: PlayerParams,
    sp: ServerParams,
    substituted: Iterable[int] = (),
) -> list[tuple[int, int]]:
    """``Team::assignPlayerTypes`` at the first kick-off, for both teams; applies the types.

    Per team, the connected (``state.enabled``) players are taken goalie first,
    then in unum order; a player already substituted by the online coach keeps
    his type while that type is used at most ``pt_max`` times; every other player
    gets the lowest type id used fewer than ``pt_max`` times — so the goalie gets
    0 and the others 1, 2, 3, ...  Nothing happens when ``allow_mult_default_type``
    is on or the game has no halves.  Returns the ``(player index, type)`` changes
    (the ones the server broadcasts as ``change_player_type``), in order.
    """
    if pp.allow_mult_default_type or (sp.nr_normal_halfs == 0 and sp.nr_extra_halfs == 0):
        return []
    subs = set(substituted)
    changes: list[tuple[int, int]] = []
    for base in (0, N_TEAM):
        members = [i for i in range(base, base + N_TEAM) if state.enabled[i]]
        used: dict[int, int] = {}
        for i in members:
            t = int(state.type_id[i]) if i in subs else -1
            used[t] = used.get(t, 0) + 1
        order = [i for i in members if state.goalie[i]] + [i for i in members if not state.goalie[i]]
        for i in order:
            old = int(state.type_id[i]) if i in subs else -1
            if old >= 0 and used.get(old, 0) <= pp.pt_max:
                continue
            for t in range(pp.player_types):
                if used.get(t, 0) >= pp.pt_max:
                    continue
                used[t] = used.get(t, 0) + 1
                used[old] = used.get(old, 0) - 1
                if int(state.type_id[i]) != t:
                    apply_type(state, i, types[t])
                    changes.append((i, t))
                break
    return changes

