"""Heterogeneous types: the reference server's generator, reproduced draw for draw."""

from __future__ import annotations

import numpy as np
import pytest

from domains.soccer.params import PlayerParams, ServerParams
from domains.soccer.protocol.init_msgs import player_type_msg
from domains.soccer.server.hetero import (
    MT19937,
    PRINTED_FIELDS,
    apply_type,
    first_kick_off_assignment,
    generate_types,
    generate_types_from_seed,
    hetero_seed,
    player_types_for_game,
)
from domains.soccer.server.state import TYPE_FIELDS, GameState
from tests.domains.soccer.reference_messages import PLAYER_TYPES_SEED_42

SP = ServerParams()


def test_mt19937_matches_the_standard_sequence():
    # std::mt19937 default seed 5489: the 10000th output is 4123659995 (C++ standard, [rand.predef]).
    engine = MT19937(5489)
    out = [engine.next_u32() for _ in range(10000)]
    assert out[0] == 3499211612
    assert out[-1] == 4123659995


def test_seed_42_gives_the_reference_servers_types():
    types = generate_types_from_seed(SP, PlayerParams(), 42)
    for line in PLAYER_TYPES_SEED_42:
        type_id = int(line.split("(id ")[1].split(")")[0])
        assert player_type_msg(types[type_id], 19) == line


def test_eighteen_types_type_zero_is_default_and_all_are_accepted():
    types = generate_types(SP, PlayerParams(), np.random.default_rng(7))
    assert len(types) == 18
    assert [t.id for t in types] == list(range(18))
    t0 = types[0]
    assert (t0.player_decay, t0.inertia_moment, t0.dash_power_rate, t0.effort_max) == (0.4, 5.0, 0.006, 1.0)
    for t in types[1:]:
        real_speed = 100 * t.dash_power_rate * t.effort_max / (1 - t.player_decay)
        assert 0.75 - 1e-10 < real_speed < t.player_speed_max + 1e-10
        # the trade-offs of player_param
        d = t.player_decay - 0.4
        assert -0.1 <= d <= 0.1 and t.inertia_moment == pytest.approx(5 + 25 * d)
        d = t.dash_power_rate - 0.006
        assert -0.0012 <= d <= 0.0008 and t.stamina_inc_max == pytest.approx(45 - 6000 * d)
        d = t.kickable_margin - 0.7
        assert t.kick_rand == pytest.approx(0.1 + d)
        d = t.extra_stamina - 50
        assert 0 <= d <= 50 and t.effort_max == pytest.approx(1 - 0.004 * d)
        assert t.effort_min == pytest.approx(0.6 - 0.004 * d)
        assert 1.0 <= t.catchable_area_l_stretch <= 1.3
        assert t.player_size == 0.3 and t.kick_power_rate == 0.027


def test_seed_precedence_player_then_server_then_rng():
    rng = np.random.default_rng(3)
    assert hetero_seed(SP, PlayerParams(random_seed=5), rng) == 5
    assert hetero_seed(SP.changed(random_seed=9), PlayerParams(), rng) == 9
    a = hetero_seed(SP, PlayerParams(), np.random.default_rng(3))
    b = hetero_seed(SP, PlayerParams(), np.random.default_rng(3))
    assert a == b and a >= 0
    same = generate_types(SP, PlayerParams(), np.random.default_rng(3))
    assert same == generate_types_from_seed(SP, PlayerParams(), a)
    assert same != generate_types(SP, PlayerParams(), np.random.default_rng(4))


def test_the_game_types_come_with_the_seed_in_the_player_params():
    pp, types = player_types_for_game(SP, PlayerParams(), np.random.default_rng(3))
    seed = hetero_seed(SP, PlayerParams(), np.random.default_rng(3))
    assert pp.random_seed == seed and types == generate_types_from_seed(SP, pp, seed)
    pp42, types42 = player_types_for_game(SP, PlayerParams(random_seed=42), np.random.default_rng(3))
    assert pp42.random_seed == 42 and player_type_msg(types42[1], 19) == PLAYER_TYPES_SEED_42[1]


def test_impossible_acceptance_falls_back_to_defaults():
    # player_speed_max_min above every reachable speed: 1000 trials fail, defaults are used.
    types = generate_types_from_seed(SP.changed(player_speed_max_min=5.0), PlayerParams(), 1)
    assert all(t.player_decay == 0.4 and t.dash_power_rate == 0.006 for t in types)


def test_printed_fields_are_the_29_of_print_params_sexp():
    assert len(PRINTED_FIELDS) == 29
    assert PRINTED_FIELDS[:3] == ("player_speed_max", "stamina_inc_max", "player_decay")
    assert PRINTED_FIELDS[-1] == "land_focus_dist_noise_rate"
    assert set(TYPE_FIELDS) <= set(PRINTED_FIELDS)


def test_apply_type_fills_the_state_row():
    types = generate_types_from_seed(SP, PlayerParams(), 42)
    state = GameState()
    apply_type(state, 13, types[3])
    assert state.type_id[13] == 3
    assert state.ptype[13, TYPE_FIELDS.index("dash_power_rate")] == types[3].dash_power_rate
    assert state.ptype[13, TYPE_FIELDS.index("catchable_area_l_stretch")] == types[3].catchable_area_l_stretch


def _team_state(goalie_unum: int, n: int = 11) -> GameState:
    state = GameState()
    for base in (0, 11):
        state.enabled[base:base + n] = True
        state.goalie[base + goalie_unum - 1] = True
    return state


def test_first_kick_off_goalie_zero_others_in_unum_order():
    types = generate_types_from_seed(SP, PlayerParams(), 42)
    state = _team_state(goalie_unum=1)
    changes = first_kick_off_assignment(state, types, PlayerParams(), SP)
    # as the real log of Appendix A: goalie type 0, players 2..11 types 1..10
    assert state.type_id[:11].tolist() == [0] + list(range(1, 11))
    assert state.type_id[11:].tolist() == [0] + list(range(1, 11))
    assert (0, 0) not in changes and (1, 1) in changes and len(changes) == 20
    assert state.ptype[5, TYPE_FIELDS.index("player_decay")] == types[5].player_decay


def test_first_kick_off_goalie_not_number_one_and_substituted_kept():
    types = generate_types_from_seed(SP, PlayerParams(), 42)
    state = _team_state(goalie_unum=5)
    apply_type(state, 2, types[4])  # left 3 was substituted to type 4 before kick-off
    first_kick_off_assignment(state, types, PlayerParams(), SP, substituted=[2])
    assert state.type_id[:11].tolist() == [1, 2, 4, 3, 0, 5, 6, 7, 8, 9, 10]


def test_first_kick_off_only_connected_and_off_with_mult_default():
    types = generate_types_from_seed(SP, PlayerParams(), 42)
    state = _team_state(goalie_unum=1, n=3)
    first_kick_off_assignment(state, types, PlayerParams(), SP)
    assert state.type_id[:4].tolist() == [0, 1, 2, 0]
    state = _team_state(goalie_unum=1)
    assert first_kick_off_assignment(state, types, PlayerParams(allow_mult_default_type=True), SP) == []
    assert not state.type_id.any()
