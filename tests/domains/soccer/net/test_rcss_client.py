"""The protocol test client (examples/rcss_client.py): its parsing, on messages the reference
server sent (rcssserver19.md and its captured messages), and its side of the handshake and of
synch mode against a scripted peer on real UDP sockets."""

from __future__ import annotations

import importlib.util
import json
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[4]
CLIENT = ROOT / "examples" / "rcss_client.py"


def _load():
    spec = importlib.util.spec_from_file_location("rcss_client", CLIENT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


rc = _load()

# literal messages of the reference server (rcssserver19-messages.txt, rcssserver19.md §2)
SENSE_BODY = ("(sense_body 23 (view_mode high normal) (stamina 8000 0.814668 130600) (speed 0 0) "
              "(head_angle 0) (kick 0) (dash 0) (turn 0) (say 0) (turn_neck 100) (catch 0) (move 1) "
              "(change_view 0) (change_focus 0) (arm (movable 0) (expires 0) (target 0 0) (count 0)) "
              "(focus (target none) (count 0)) (tackle (expires 0) (count 0)) (collision none) "
              "(foul (charged 0) (card none)) (focus_point 0 0))")
SEE = ('(see 245 ((f c) 15.5 2 0 1.3) ((f c b) 48.9 16) ((b) 33.1 -81 0.662 0.9) '
       '((p "HELIOS_base" 3) 12.2 17 0 1.2 -104 -50) ((p "HELIOS_base") 27.1 6 -131) '
       '((p) 54.6 -57) ((p "col") 30 -26) ((l b) 52.5 -67))')


def test_parse_sexp_atoms_strings_and_nesting():
    assert rc.parse_sexp('(hear 0 online_coach_left (freeform "ref msg 0 at 0"))') == [
        "hear", 0, "online_coach_left", ["freeform", "ref msg 0 at 0"]]
    assert rc.parse_sexp("(init l 11 before_kick_off)\0") == ["init", "l", 11, "before_kick_off"]
    assert rc.parse_sexp("(a -0 1e-05 0x9)") == ["a", 0, 1e-05, "0x9"]
    with pytest.raises(ValueError):
        rc.parse_sexp("(see 1 ((b) 1 2)")
    with pytest.raises(ValueError):
        rc.parse_sexp("(a))")


def test_parse_sense_body_reference_message():
    body = rc.parse_sense_body(rc.parse_sexp(SENSE_BODY))
    assert body["time"] == 23
    assert body["view_mode"] == ["high", "normal"]
    assert body["stamina"] == [8000, 0.814668, 130600]
    assert body["turn_neck"] == 100 and body["move"] == 1 and body["dash"] == 0
    assert body["arm"] == {"movable": 0, "expires": 0, "target": [0, 0], "count": 0}
    assert body["foul"] == {"charged": 0, "card": "none"}
    assert body["collision"] == "none"
    assert body["focus_point"] == [0, 0]


def test_parse_see_reference_message():
    see = rc.parse_see(rc.parse_sexp(SEE))
    assert see["time"] == 245
    objs = {o["name"]: o for o in see["objects"]}
    assert objs["f c"] == {"name": "f c", "kind": "f", "dist": 15.5, "dir": 2.0,
                           "dist_chg": 0.0, "dir_chg": 1.3}
    assert objs["f c b"] == {"name": "f c b", "kind": "f", "dist": 48.9, "dir": 16.0}
    assert objs["b"]["dist"] == 33.1 and objs["b"]["dir_chg"] == 0.9
    mate = objs["p HELIOS_base 3"]
    assert (mate["dist"], mate["dir"], mate["body"], mate["head"]) == (12.2, 17.0, -104.0, -50.0)
    # a player without unum: dist, dir and an odd number -> pointing direction
    assert objs["p HELIOS_base"]["point_dir"] == -131.0
    assert objs["p"] == {"name": "p", "kind": "p", "dist": 54.6, "dir": -57.0}
    assert objs["l b"]["dist"] == 52.5


def test_parse_see_flags_low_quality_and_behind():
    see = rc.parse_see(rc.parse_sexp('(see 3 ((p "A" 2 goalie) 5 10 0 0 30 0 k) ((b) -40) '
                                     '((B) 1.2 170))'))
    a, ball, behind = see["objects"]
    assert a["name"] == "p A 2 goalie" and a["flag"] == "k" and a["body"] == 30.0
    assert ball == {"name": "b", "kind": "b", "dir": -40.0}
    assert behind["kind"] == "B" and behind["dist"] == 1.2


@pytest.mark.parametrize("text, expected", [
    ("(hear 0 referee kick_off_l)", {"time": 0, "sender": "referee", "message": "kick_off_l"}),
    ('(hear 1 145 our 1 "RBV95R<I9U")',
     {"time": 1, "dir": 145, "sender": "our", "unum": 1, "message": "RBV95R<I9U"}),
    ('(hear 3 18 opp "RhM8i+DCGk")', {"time": 3, "dir": 18, "sender": "opp",
                                     "message": "RhM8i+DCGk"}),
    ('(hear 20 online_coach_left (freeform "ref msg 6 at 20"))',
     {"time": 20, "sender": "online_coach_left", "message": '(freeform "ref msg 6 at 20")'}),
    ("(hear 4 online_coach_right (unsupported_clang))",
     {"time": 4, "sender": "online_coach_right", "message": "(unsupported_clang)"}),
    ('(hear 9 self "hi")', {"time": 9, "sender": "self", "message": "hi"}),
])
def test_parse_hear_reference_forms(text, expected):
    assert rc.parse_hear(rc.parse_sexp(text)) == expected


def _player(side="l"):
    p = rc.Player("127.0.0.1", 9, "T")
    p.side, p.unum, p.play_mode = side, 7, "play_on"
    return p


def test_decide_chases_turns_and_kicks_towards_the_goal():
    p = _player()
    p.see = rc.parse_see(rc.parse_sexp("(see 5 ((b) 10 30))"))
    assert p.decide() == "(turn 30)"
    p.see = rc.parse_see(rc.parse_sexp("(see 5 ((b) 10 4))"))
    assert p.decide() == "(dash 80)"
    p.see = rc.parse_see(rc.parse_sexp("(see 5 ((g r) 40 -12) ((b) 0.8 4))"))
    assert p.decide() == "(kick 100 -12)"
    right = _player("r")
    right.see = rc.parse_see(rc.parse_sexp("(see 5 ((g r) 40 -12) ((b) 0.8 4))"))
    assert right.decide() == "(kick 60 168)"  # away from its own goal
    p.see = rc.parse_see(rc.parse_sexp("(see 5 ((f c) 3 1))"))
    assert p.decide() == "(turn 60)"
    p.play_mode = "before_kick_off"
    assert p.decide() == "(move -20 -8)"  # once per play mode
    assert p.decide() == "(turn 0)"


def test_burns_on_every_nth_answer_and_tags_answers(monkeypatch):
    p = _player()
    p.burn_ms, p.burn_every, p.tag = 20, 2, True
    sent = []
    monkeypatch.setattr(p, "send", sent.append)
    t0 = time.process_time()
    for t in range(4):
        p.handle(f"(sense_body {t} (turn_neck 0))")  # realtime: it answers each one
        p.handle("(think)")  # synch from here on: answered once, with (done)
    assert p.answers == 4 and p.burned == 2
    assert time.process_time() - t0 >= 0.04
    tags = [s for s in sent if s.startswith("(say")]
    assert tags == ['(say "b0")', '(say "a1")', '(say "b2")', '(say "a3")']
    assert sent.count("(done)") == 4


def _peer(script, results):
    """A scripted server: the init port and a reply port of its own, as the reference has."""
    init = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    init.bind(("127.0.0.1", 0))
    own = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    own.bind(("127.0.0.1", 0))

    def serve():
        init.settimeout(10)
        own.settimeout(10)
        data, client = init.recvfrom(8192)
        results.append(("init-port", data))
        for out in script:
            own.sendto(out.encode() + b"\0", client)
            if out == "(think)":
                while True:
                    data, _ = own.recvfrom(8192)
                    results.append(("own-port", data))
                    if data.startswith(b"(done)"):
                        break
        while True:  # the rest, up to (bye)
            try:
                data, _ = own.recvfrom(8192)
            except TimeoutError:
                break
            results.append(("own-port", data))
            if data.startswith(b"(bye)"):
                break
        init.close()
        own.close()

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    return init.getsockname()[1], thread


def test_handshake_follows_the_reply_port_and_answers_think_with_done():
    results = []
    script = ["(init r 4 before_kick_off)", "(player_type (id 0)(player_size 0.3)(kickable_margin 0.7))",
              "(sense_body 0 (turn_neck 0))", "(think)",
              "(hear 0 referee play_on)", '(hear 0 online_coach_right (freeform "go"))',
              "(see 1 ((b) 0.5 0))", "(sense_body 1 (turn_neck 1))", "(think)",
              "(hear 1 referee time_over)"]
    port, thread = _peer(script, results)
    out = subprocess.run([sys.executable, str(CLIENT), "--team", "netx", "--port", str(port),
                          "--timeout", "5"], capture_output=True, text=True, timeout=30)
    thread.join(10)
    assert out.returncode == 0, out.stderr
    assert results[0] == ("init-port", b"(init netx (version 19))\0")
    sent = [data.rstrip(b"\0").decode() for where, data in results[1:]]
    assert all(where == "own-port" for where, _ in results[1:])
    assert sent[:2] == ["(clang (ver 7 8))", "(change_view narrow)"]
    # cycle 0 before kick-off: move; cycle 1 in play_on with the ball at 0.5 m: kick
    assert sent[2:4] == ["(move -35 7)", "(done)"]
    assert sent[4].startswith("(kick ") and sent[5] == "(done)"
    assert sent[-1] == "(bye)"
    summary = json.loads(out.stdout)
    assert (summary["side"], summary["unum"], summary["synch"]) == ("r", 4, True)
    assert summary["coach"] == ['(freeform "go")']
    assert summary["answers"] == 2
    assert summary["received"]["think"] == 2 and summary["received"]["see"] == 1


def test_refusal_is_one_line_and_exit_1():
    init = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    init.bind(("127.0.0.1", 0))

    def refuse():
        init.settimeout(10)
        _, client = init.recvfrom(8192)
        init.sendto(b"(error no_more_team)\0", client)

    thread = threading.Thread(target=refuse, daemon=True)
    thread.start()
    out = subprocess.run([sys.executable, str(CLIENT), "--team", "x", "--port",
                          str(init.getsockname()[1]), "--timeout", "5"],
                         capture_output=True, text=True, timeout=30)
    thread.join(10)
    init.close()
    assert out.returncode == 1
    assert out.stderr.strip().splitlines() == [
        "rcss_client: the server refused (init x (version 19)): (error no_more_team)"]
