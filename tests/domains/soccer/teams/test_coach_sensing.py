"""What every online coach reads first: parse_sensation, referee_play_mode and SensingCoach."""

from __future__ import annotations

from typing import Any

import pytest

from domains.soccer.protocol.parse import parse_sensation
from domains.soccer.teams.coach_sensing import SensingCoach, referee_play_mode


def test_parse_sensation_parses_text_passes_data_and_skips_what_it_cannot_read():
    data = {"type": "see_global", "time": 3, "objects": []}
    out = list(parse_sensation(["(hear 3 referee play_on)", "(no_such_message 1)", data,
                                "(unbalanced"]))
    assert out == [{"type": "hear", "time": 3, "sender": "referee", "message": "play_on"}, data]
    assert list(parse_sensation(None)) == []


@pytest.mark.parametrize("message, mode", [
    ("play_on", "play_on"), ("goal_l_1", "goal_l"), ("goal_r_12", "goal_r"),
    ("free_kick_r", "free_kick_r"), ("yellow_card_l_5", None), ("red_card_r_2", None)])
def test_referee_play_mode_trims_goals_and_ignores_cards(message, mode):
    assert referee_play_mode(message) == mode


class _Recorder(SensingCoach):
    def __init__(self) -> None:
        self.log: list[Any] = []

    def server_params(self, params: dict[str, Any]) -> None:
        self.log.append(("params", params["say_coach_msg_size"]))


def test_sensing_coach_takes_side_params_and_referee_in_order_and_yields_the_rest():
    coach = _Recorder()
    assert coach.side is None and coach.play_mode == "before_kick_off"
    modes = []
    sensation = ["(init r ok)", "(server_param (say_coach_msg_size 128))",
                 "(hear 0 referee kick_off_l)", "(see_global 0 ((b) 0 0 0 0))",
                 "(hear 1 referee yellow_card_l_4)", "(hear 1 referee goal_r_1)", "(ok say)",
                 "(bad"]
    for msg in coach.sensed(sensation):
        modes.append((msg["type"], coach.play_mode))
    assert coach.side == "r" and coach.log == [("params", 128)]
    # each yielded message sees the play mode of the referee's messages before it only
    assert modes == [("see_global", "kick_off_l"), ("ok", "goal_r")]
