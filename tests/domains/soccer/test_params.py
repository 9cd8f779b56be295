"""Server and player parameters: names, defaults and --set parsing as the reference server has them."""

import pytest
from pydantic import ValidationError

from domains.soccer.params import (
    PLAYER_PARAM_SPECS,
    SERVER_PARAM_SPECS,
    ParamError,
    PlayerParams,
    ServerParams,
    parse_assignments,
)


def test_tables_hold_every_reference_parameter():
    assert len(SERVER_PARAM_SPECS) == 204
    assert len(PLAYER_PARAM_SPECS) == 29
    names = [s.name for s in SERVER_PARAM_SPECS]
    assert names == sorted(names)  # the server prints them alphabetically


def test_defaults_are_the_servers():
    p = ServerParams()
    assert p.ball_decay == 0.94 and p.ball_speed_max == 3.0 and p.player_rand == 0.1
    assert p.half_time == 300 and isinstance(p.half_time, int)
    assert p.back_passes is True and p.coach is False
    assert p.max_dash_power == 100.0 and p.min_dash_power == 0.0
    assert p.game_log_fixed_name == "rcssserver"
    assert p.random_seed == -1
    assert PlayerParams().player_types == 18 and PlayerParams().subs_max == 3
    assert PlayerParams().new_dash_power_rate_delta_min == -0.0012


def test_set_parses_by_the_type_of_the_default():
    got = parse_assignments(["ball_decay=0.9", "player_rand=0", "coach=true", "half_time=10",
                             'team_l_start="x"'])
    assert got == {"ball_decay": 0.9, "player_rand": 0.0, "coach": True, "half_time": 10,
                   "team_l_start": "x"}
    assert ServerParams(**{k: v for k, v in got.items()}).half_time == 10


@pytest.mark.parametrize(
    ("item", "needle"),
    [
        ("bal_decay=1", "unknown parameter 'bal_decay' (did you mean 'ball_decay'?)"),
        ("half_time=1.5", "half_time=1.5: expected an integer"),
        ("coach=maybe", "coach=maybe: expected a boolean"),
        ("ball_decay=nan", "expected a finite number"),
        ("ball_decay", "expected NAME=VALUE"),
    ],
)
def test_bad_set_is_one_line_naming_it(item, needle):
    with pytest.raises(ParamError) as err:
        parse_assignments([item])
    assert needle in str(err.value) and "\n" not in str(err.value)


def test_model_refuses_unknown_names_and_wrong_types():
    with pytest.raises(ValidationError):
        ServerParams(ball_decy=0.9)
    with pytest.raises(ValidationError):
        ServerParams(half_time="long")
