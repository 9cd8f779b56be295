"""The trainer's commands answered as ``Coach::parse_command`` answers them."""

from __future__ import annotations

from domains.soccer.params import ServerParams
from domains.soccer.server.stadium import Stadium
from domains.soccer.server.trainer import Trainer


def _trainer() -> tuple[Stadium, Trainer]:
    st = Stadium(ServerParams(coach=True))
    st.connect_player("alpha")
    st.connect_player("beta")
    return st, Trainer(st)


def test_eye_ear_compression_done_and_say_get_the_servers_replies() -> None:
    st, t = _trainer()
    assert t.execute("(eye on)") == "(ok eye on)" and t.eye
    assert t.see_global().startswith("(see_global 0 ((g r) 52.5 0) ((g l) -52.5 0) ((b) 0 0 0 0)")
    assert t.execute("(eye off)") == "(ok eye off)" and not t.eye
    assert t.execute("(ear on)") == "(ok ear on)"
    assert t.execute("(compression 9)") == "(ok compression 9)"
    assert t.execute("(compression 10)") == "(error illegal_command_form)"
    assert t.execute("(done)") == ""
    assert t.execute("(say hello)") == "(ok say)"
    st.step()
    heard = [m for m in st.sensations()[("player", 0)] if m.startswith("(hear")]
    assert heard == ['(hear 0 coach "hello")']  # as the spec has it


def test_change_player_type_substitutes_by_team_name() -> None:
    st, t = _trainer()
    assert t.execute("(change_player_type alpha 1 3)") == "(ok change_player_type alpha 1 3)"
    assert int(st.state.type_id[0]) == 3
    broadcast = st.sensations()
    assert "(change_player_type 1 3)" in broadcast[("player", 0)]
    assert "(change_player_type 1)" in broadcast[("player", 11)]
    assert t.execute("(change_player_type gamma 1 3)") == "(warning no_team_found)"
    assert t.execute("(change_player_type alpha 1 99)") == "(error out_of_range_player_type)"
    assert t.execute("(change_player_type alpha 2 3)") == "(warning no_such_player)"
