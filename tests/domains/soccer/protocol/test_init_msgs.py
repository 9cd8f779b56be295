"""Connection messages against the literal lines of the reference server."""

from __future__ import annotations

import pytest

from domains.soccer.params import PlayerParams, ServerParams
from domains.soccer.protocol.init_msgs import (
    change_player_type_msg,
    change_to_goalie_msg,
    changed_players_msgs,
    coach_init_sequence,
    init_reply,
    online_coach_init_reply,
    player_init_sequence,
    player_param_msg,
    player_type_msg,
    reconnect_reply,
    server_param_msg,
    trainer_init_reply,
)
from domains.soccer.server.field import PlayMode
from domains.soccer.server.hetero import generate_types_from_seed
from tests.domains.soccer.reference_messages import (
    PLAYER_PARAM_PREFIX,
    PLAYER_TYPES_SEED_42,
    SERVER_PARAM_PREFIX,
)

CAPTURE_SP = ServerParams(auto_mode=True, synch_mode=True)
CAPTURE_PP = PlayerParams(random_seed=42)


def _names(msg: str) -> list[str]:
    return [part.split(" ", 1)[0] for part in msg[len("(server_param ("):-2].split(")(")]


def test_server_param_prefix_is_the_servers():
    assert server_param_msg(CAPTURE_SP, 19).startswith(SERVER_PARAM_PREFIX)


def test_player_param_prefix_is_the_servers():
    assert player_param_msg(CAPTURE_PP, 19).startswith(PLAYER_PARAM_PREFIX)


def test_version_filtering_drops_the_v999_params_for_players():
    log = server_param_msg(ServerParams())
    player = server_param_msg(ServerParams(), 19)
    assert log.count(")(") + 1 == 204
    assert player.count(")(") + 1 == 199
    missing = set(_names(log)) - set(_names(player))
    assert missing == {"coach_msg_file", "long_kick_delay", "long_kick_power_factor",
                       "max_monitors", "random_seed"}
    assert _names(log) == sorted(_names(log))
    # a v13 client gets neither the v14+ nor the v19 params
    v13 = server_param_msg(ServerParams(), 13)
    assert "(dist_noise_rate " not in v13 and "(back_dash_rate 0.7)" in v13
    assert "(foul_detect_probability " not in v13


def test_values_are_raw_config_values_strings_quoted_bools_digits():
    msg = server_param_msg(ServerParams(random_seed=42))
    assert "(half_time 300)" in msg and "(simulator_step 100)" in msg
    assert '(game_log_dir "./")' in msg and '(log_date_format "%Y%m%d%H%M%S-")' in msg
    assert "(back_passes 1)" in msg and "(coach 0)" in msg and "(random_seed 42)" in msg
    assert '(landmark_file "~/.rcssserver-landmark.xml")' in msg
    assert msg.endswith("(wind_random 0))")


def test_old_clients_are_refused_with_a_clear_error():
    with pytest.raises(ValueError, match="version 7"):
        server_param_msg(ServerParams(), 7)


def test_player_type_field_sets_per_version():
    types = generate_types_from_seed(ServerParams(), PlayerParams(), 42)
    assert player_type_msg(types[1], 19) == PLAYER_TYPES_SEED_42[1]
    v18 = player_type_msg(types[1], 18)
    assert v18.endswith("(flag_max_observation_length 125.096))") and "noise_rate" not in v18
    v14 = player_type_msg(types[1], 14)
    assert v14.endswith("(catchable_area_l_stretch 1.13375))")
    v13 = player_type_msg(types[1], 13)
    assert v13.endswith("(effort_min 0.48063))") and v13.count(")(") == 11


def test_replies():
    assert init_reply("l", 11, PlayMode.before_kick_off) == "(init l 11 before_kick_off)"
    assert reconnect_reply("r", PlayMode.free_kick_l) == "(reconnect r free_kick_l)"
    assert online_coach_init_reply("l") == "(init l ok)"
    assert trainer_init_reply() == "(init ok)"
    assert change_player_type_msg(11) == "(change_player_type 11)"
    assert change_player_type_msg(3, 2) == "(change_player_type 3 2)"
    assert change_to_goalie_msg("l", 5) == "(change_player_type l 5 goalie)"


def test_changed_players_own_side_with_type_other_without():
    msgs = changed_players_msgs(1, [1, 1, -1, -1], [1, 2, 1, 2], [0, 1, 0, 10])
    assert msgs == ["(change_player_type 2 1)", "(change_player_type 2)"]


def test_player_init_sequence_order():
    types = generate_types_from_seed(ServerParams(), CAPTURE_PP, 42)
    seq = player_init_sequence("l", 11, PlayMode.before_kick_off, 19, CAPTURE_SP, CAPTURE_PP,
                               types, changed=["(change_player_type 2 1)"])
    assert seq[0] == "(init l 11 before_kick_off)"
    assert seq[1].startswith(SERVER_PARAM_PREFIX) and seq[2].startswith(PLAYER_PARAM_PREFIX)
    assert seq[3:8] == PLAYER_TYPES_SEED_42
    assert len(seq) == 3 + 18 + 2 and seq[-2] == "(change_player_type 2 1)"
    assert seq[-1] == "(ok synch_see)"
    old = player_init_sequence("l", 2, PlayMode.play_on, 17, CAPTURE_SP, CAPTURE_PP, types)
    assert old[-1].startswith("(player_type (id 17)") and "(dist_noise_rate" not in old[-1]


def test_coach_init_sequences():
    types = generate_types_from_seed(ServerParams(), CAPTURE_PP, 42)
    olc = coach_init_sequence("r", 19, CAPTURE_SP, CAPTURE_PP, types, ["(change_player_type 3)"])
    assert olc[0] == "(init r ok)" and olc[-1] == "(change_player_type 3)" and len(olc) == 22
    trainer = coach_init_sequence(None, 19, CAPTURE_SP, CAPTURE_PP, types, ["x"])
    assert trainer[0] == "(init ok)" and len(trainer) == 21
