"""The senses over 300 cycles of real physics: every message renders and parses back exactly,
and the texts built straight from the arrays for text clients are the rendered dicts."""

from __future__ import annotations

import numpy as np

from domains.soccer.params import PlayerParams, ServerParams
from domains.soccer.protocol.parse import parse
from domains.soccer.protocol.render import render
from domains.soccer.server import hetero
from domains.soccer.server.audio import Audio
from domains.soccer.server.body import sense_bodies
from domains.soccer.server.field import PlayMode
from domains.soccer.server.physics import Physics
from domains.soccer.server.state import LEFT, N_PLAYERS, GameState
from domains.soccer.server.vision import Vision


def test_300_cycles_of_play_round_trip_through_text():
    params = ServerParams()
    rng = np.random.default_rng(5)
    s = GameState()
    s.team_names = ["Left", "Right"]
    s.enabled[:] = True
    s.goalie[0] = s.goalie[11] = True
    s.play_mode = PlayMode.play_on
    types = hetero.generate_types(params, PlayerParams(), np.random.default_rng(1))
    for i in range(N_PLAYERS):
        hetero.apply_type(s, i, types[i % len(types)])
    s.pos[:N_PLAYERS] = np.c_[rng.uniform(-30, 30, N_PLAYERS), rng.uniform(-20, 20, N_PLAYERS)]
    physics = Physics(params, s, np.random.default_rng(2))
    vision = Vision(params, s, np.random.default_rng(3))
    audio = Audio(params, s, np.random.default_rng(4))
    audio.coach_listening[LEFT] = True
    counts = {"see": 0, "sense_body": 0, "hear": 0, "see_global": 0}
    for _ in range(300):
        for i in range(N_PLAYERS):  # commands during the cycle
            r = rng.random()
            if r < 0.5:
                physics.dash(i, float(rng.uniform(-50, 100)), float(rng.uniform(-90, 90)))
            elif r < 0.7:
                physics.turn(i, float(rng.uniform(-180, 180)))
            elif r < 0.8:
                physics.kick(i, 100.0, float(rng.uniform(-180, 180)))
            if rng.random() < 0.3:
                physics.turn_neck(i, float(rng.uniform(-90, 90)))
            if rng.random() < 0.2:
                audio.say(i, "msg" + str(int(rng.integers(1000))))
            if rng.random() < 0.05:
                physics.pointto(i, 10.0, float(rng.uniform(-90, 90)))
            if rng.random() < 0.05:
                vision.change_view(i, ["narrow", "normal", "wide"][int(rng.integers(3))])
        physics.apply_legs()
        physics.reset_command_flags()
        physics.inc_movable_objects()
        s.time += 1
        physics.update_stamina()
        audio.update_capacity()
        collisions = s.flags.copy()
        physics.reset_state_flags()
        messages = [audio.referee("play_on")] if s.time % 50 == 0 else []
        messages += [h for i in range(N_PLAYERS) for h in audio.deliver(i)]
        bodies = sense_bodies(params, s, list(range(N_PLAYERS)), collisions=collisions)
        assert sense_bodies(params, s, list(range(N_PLAYERS)), collisions=collisions,
                            text=[True] * N_PLAYERS) == [render(b) for b in bodies]
        messages += bodies
        before = vision.rng.bit_generator.state
        sees = vision.see_all()
        viewers = [i for i, see in enumerate(sees) if see is not None]
        after = vision.rng.bit_generator.state
        vision.rng.bit_generator.state = before  # the same draws again, half as texts
        as_text = [k % 2 == s.time % 2 for k in range(len(viewers))]
        again = vision.observe(viewers, as_text)
        assert vision.rng.bit_generator.state == after
        for i, text, see in zip(viewers, as_text, again, strict=True):
            assert see == (render(sees[i]) if text else sees[i])
        messages += [sees[i] for i in viewers]
        messages += [vision.see_global(side=LEFT)] + audio.deliver_coach(LEFT)
        for m in messages:
            assert parse(render(m)) == m, render(m)
            counts[m["type"]] += 1
    assert counts["sense_body"] == 300 * N_PLAYERS and counts["see_global"] == 300
    assert counts["see"] > 300 * N_PLAYERS / 3 and counts["hear"] > 1000
