"""The trainer on its port (6001) over real UDP: ``(eye on)`` brings ``see_global`` every cycle
with the ball's true position and, in synch mode, ``(think)`` -- the step waits for its
``(done)`` --; ``(eye off)`` stops both; it may compress as any client."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import pytest

from domains.soccer.net.gateway import Gateway
from domains.soccer.rcg_reader import read_rcg
from tests.domains.soccer.net.helpers import RawPlayer, client_process, play_served

#: trainer mode with the referee (the game still ends at time over); only the trainer kicks off
TRAINER_MODE = {"coach_w_referee": True, "kick_off_wait": 10_000}
MOVE_AT, COMPRESS_AT, EYE_OFF_AT = 5, 8, 12


def _trainer(gw: Gateway, started: list, seen: dict) -> None:
    """Connect first, then start the remote team; drive the script by see_global time."""
    t = RawPlayer(gw.ports[1], init="(init (version 19))")
    t.sock.settimeout(0.2)
    while True:  # the port answers once the game is set up
        try:
            seen["init"] = t.connect()
            break
        except TimeoutError:
            continue
    t.sock.settimeout(1)
    t.send("(compression 10)")  # a trainer's level over 9 is an error (Coach::compression)
    t.send("(eye on)")
    t.send("(start)")
    started.append(client_process(gw.ports[0], team="statues"))
    now = -1
    seen["trainer"] = t
    while not gw._closing:  # listening to the end: after (eye off) nothing more comes
        if (text := t.recv()) is None:
            continue
        if text.startswith("(see_global "):
            now = int(text.split()[1])
            seen["see_global"].append(text)
        elif text == "(think)":
            seen["thinks"].append(now)
            if now == MOVE_AT:
                time.sleep(0.3)  # the step must wait: the move is in the very next one
                t.send("(move (ball) 10 -5)")
            elif now == COMPRESS_AT:
                t.send("(compression 9)")
            elif now == EYE_OFF_AT:
                t.send("(eye off)")
            t.send("(done)")


def _play(out: Path) -> tuple[dict, dict]:
    seen: dict = {"see_global": [], "thinks": []}

    def clients(gw: Gateway) -> list:
        started: list = []
        seen["thread"] = threading.Thread(target=_trainer, args=(gw, started, seen), daemon=True)
        seen["thread"].start()
        return started

    summary, _ = play_served(out, left="statues", half_time=2, clients=clients,
                             world=TRAINER_MODE)
    seen["thread"].join(timeout=10)
    return summary, seen


def _ball(line: str) -> tuple[float, ...]:
    head = line.index("((b) ") + len("((b) ")
    return tuple(float(v) for v in line[head:line.index(")", head)].split())


def test_a_trainer_with_its_eye_on_sees_every_cycle_and_is_waited_for(tmp_path: Path) -> None:
    summary, seen = _play(tmp_path / "a")
    m = summary["metrics"]
    assert seen["init"] == "(init ok)"
    assert (m["cycles"], m["play_mode"], m["net"]["missed_cycles"]) == (20, "time_over", 0)
    t = seen["trainer"]
    assert "(error illegal_command_form)" in t.received  # (compression 10)
    assert "(ok eye on)" in t.received and "(ok start)" in t.received
    times = [int(line.split()[1]) for line in seen["see_global"]]
    # one see_global and one (think) after every step from the kick-off to the eye's close
    assert times == list(range(1, EYE_OFF_AT + 1)) and seen["thinks"] == times
    shows = {show.time: show for show in read_rcg(next((tmp_path / "a").glob("*.rcg"))).shows}
    for line, now in zip(seen["see_global"], times, strict=True):
        assert line.startswith(f"(see_global {now} ((g r) 52.5 0) ((g l) -52.5 0) ((b) ")
        # the ball's true position and velocity (the game log's, to its 4 decimals)
        assert _ball(line) == pytest.approx(shows[now].ball, abs=1e-4)
        assert line.count('((p "statues" ') == 11 and line.count('((p "remote" ') == 11
    # the move sent 0.3 s after the (think) of MOVE_AT is in the step right after it
    assert _ball(seen["see_global"][MOVE_AT - 1])[:2] != (10.0, -5.0)
    assert _ball(seen["see_global"][MOVE_AT])[:2] == (10.0, -5.0)
    # (compression 9) at COMPRESS_AT: the ack plain, then deflated both ways ((eye off) too)
    levels = [level for level, _ in t.datagrams]
    at = t.received.index("(ok compression 9)")
    assert levels[at] == -1 and set(levels[at + 1:]) == {9}
    assert t.received[-1] == "(ok eye off)"  # nothing after it: no see_global, no (think)
    lines = (next((tmp_path / "a").glob("*.rcl"))).read_text()
    assert "(move (ball) 10 -5)" in lines and "(eye off)" in lines
    # synch mode: the same game twice
    again, _ = _play(tmp_path / "b")
    assert again["digest"] == summary["digest"]


def test_a_silent_trainer_with_its_eye_on_misses_cycles_and_is_then_no_longer_waited_for(
        tmp_path: Path) -> None:
    """The players' accounting: no (done) within the timeout is a missed cycle; after
    ``max_missed`` in a row the trainer is not waited for, and the game goes on."""
    logged: list[str] = []

    def silent(gw: Gateway, started: list) -> None:
        gw.log = logged.append
        t = RawPlayer(gw.ports[1], init="(init (version 19))")
        t.sock.settimeout(0.2)
        while True:
            try:
                t.connect()
                break
            except TimeoutError:
                continue
        t.send("(eye on)")
        t.send("(start)")
        started.append(client_process(gw.ports[0], team="statues"))
        while not gw._closing:
            t.recv()  # listens, never says (done)

    def clients(gw: Gateway) -> list:
        started: list = []
        threading.Thread(target=silent, args=(gw, started), daemon=True).start()
        return started

    summary, _ = play_served(tmp_path, left="statues", half_time=1, clients=clients,
                             world=TRAINER_MODE, done_timeout_s=0.2, max_missed=3)
    assert (summary["metrics"]["cycles"], summary["metrics"]["play_mode"]) == (10, "time_over")
    missed = [line for line in logged if line.startswith("trainer: missed a cycle")]
    assert len(missed) == 3
    assert missed[-1].endswith("3 cycles in a row: no longer waited for)")
