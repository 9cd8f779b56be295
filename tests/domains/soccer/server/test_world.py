"""The soccer world on the kernel: conformance, determinism, software in the loop, the protocol."""

from __future__ import annotations

from typing import Any

import pytest

from domains.soccer.cli import match_config
from domains.soccer.protocol.parse import parse
from domains.soccer.server.world import SoccerWorld
from mpades.agent import Agent, ThinkContext
from mpades.config import parse_config
from mpades.engine import AgentEntry, Engine
from mpades.runner import run
from mpades.testing import check_world
from mpades.think import DeclaredClock

SHORT = {"half_time": 5, "extra_half_time": 0, "kick_off_wait": 2}  # 50-cycle halves


class Recorder(Agent):
    """Keeps every sensation; sends ``plan[k]`` (a list of commands) in its k-th think cycle."""

    def __init__(self, plan: list[list[str]] | None = None) -> None:
        self.plan = plan or []
        self.seen: list[Any] = []

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        self.seen.append(sensation)
        k = len(self.seen) - 1
        if k < len(self.plan):
            for command in self.plan[k]:
                ctx.act(command)


def play(agents: dict[str, tuple[Agent, str, dict]], world: dict | None = None, *,
         think_ticks: dict[str, int] | None = None, end_time: int = 2000,
         seed: int = 0) -> tuple[SoccerWorld, Any]:
    w = SoccerWorld(**{**SHORT, **(world or {})})
    entries = [
        AgentEntry(name, agent, DeclaredClock((think_ticks or {}).get(name, 0)), role, params)
        for name, (agent, role, params) in agents.items()
    ]
    engine = Engine(w, entries, end_time=end_time, seed=seed)
    stats = engine.run()
    engine.close()
    return w, stats


def test_check_world_passes():
    check_world(SoccerWorld, dict(SHORT), agents=[("a", "player"), ("b", "player"),
                                                  ("c", "coach")], end_time=600)


def test_a_match_is_reproducible_from_its_seed_and_differs_across_seeds():
    def digest(seed: int) -> tuple[str, dict]:
        summary = run(parse_config(match_config("chasers", "chasers", seed=seed, world=SHORT)))
        return summary["digest"], summary["metrics"]

    d1, m1 = digest(3)
    d2, m2 = digest(3)
    d3, _ = digest(4)
    assert d1 == d2 and m1 == m2
    assert d1 != d3
    assert m1["play_mode"] == "time_over" and m1["cycles"] == 100


def test_chasers_play_the_same_game_from_text_and_from_data():
    def metrics(protocol: str) -> dict:
        config = match_config("chasers", "chasers", seed=8, world=SHORT, protocol=protocol)
        return run(parse_config(config))["metrics"]

    assert metrics("text") == metrics("data")


def test_players_in_agent_processes_give_the_serial_digest():
    config = match_config("chasers", "statues", seed=5, world=SHORT)
    serial = run(parse_config(config))
    for agent in config["agents"][:3]:
        agent["host"] = "subprocess"
    config["hosts"] = {"workers": 2}
    parallel = run(parse_config(config))
    assert parallel["digest"] == serial["digest"]
    assert parallel["metrics"] == serial["metrics"]


def test_structured_data_is_exactly_the_parsed_text_over_a_whole_game():
    def sensations(protocol: str) -> list[list[Any]]:
        agents = {f"p{k}": (Recorder([["(move -10 0)"]] + [["(dash 80)", "(turn 20)"]] * 300),
                            "player", {"team": "A" if k < 2 else "B", "protocol": protocol})
                  for k in range(4)}
        agents["coach"] = (Recorder([["(eye on)"]]), "coach", {"team": "A", "protocol": protocol})
        play(agents, end_time=1500, seed=11)
        return [a.seen for a, _, _ in agents.values()]

    text, data = sensations("text"), sensations("data")
    assert len(text) == len(data)
    kinds = set()
    for t_seen, d_seen in zip(text, data, strict=True):
        assert len(t_seen) == len(d_seen) > 100
        for t_msgs, d_msgs in zip(t_seen, d_seen, strict=True):
            assert all(isinstance(m, str) for m in t_msgs)
            assert [parse(m) for m in t_msgs] == d_msgs
            kinds.update(m["type"] for m in d_msgs)
    assert {"init", "server_param", "player_type", "sense_body", "see", "hear",
            "see_global"} <= kinds


def test_a_player_that_thinks_longer_than_a_cycle_acts_a_cycle_late():
    fast, slow = Recorder(), Recorder()
    plan = [["(move -20 0)"]] + [["(dash 100)"]] * 60
    fast.plan = slow.plan = plan

    def speeds(agent: Recorder, think: int) -> list[float]:
        play({"p": (agent, "player", {"team": "A", "protocol": "data"})},
             world={"player_rand": 0.0, "kick_off_wait": 1}, think_ticks={"p": think},
             end_time=300)
        return [m["speed"] for msgs in agent.seen for m in msgs if m["type"] == "sense_body"]

    # Sensed at 10c; 3 ticks of thinking: the dash arrives at 10c + 4, before the step at
    # 10c + 10.  12 ticks: it arrives at 10c + 13, after that step, and waits for the next one.
    quick = speeds(fast, 3)
    late = speeds(slow, 12)
    first_quick = next(k for k, v in enumerate(quick) if v > 0)
    first_late = next(k for k, v in enumerate(late) if v > 0)
    assert first_late == first_quick + 1


def test_one_body_command_per_cycle_and_errors_as_the_server_replies():
    agent = Recorder([["(move -20 0)"], ["(turn 90)", "(turn 90)", "(dash 100)", "(dosh 1)",
                                         "(turn_neck 30)", "(turn_neck 30)"]])
    w, _ = play({"p": (agent, "player", {"team": "A", "protocol": "text"})},
                world={"player_rand": 0.0}, end_time=60)
    bodies = [parse(m) for msgs in agent.seen for m in msgs if m.startswith("(sense_body")]
    last = bodies[-1]
    assert last["counts"]["turn"] == 1 and last["counts"]["dash"] == 0
    # deg(rad(30)) is 29.999999999999996 in IEEE doubles and the server truncates: 29.
    assert last["counts"]["turn_neck"] == 1 and last["head_angle"] == 29
    replies = [m for msgs in agent.seen for m in msgs if m.startswith("(error")]
    assert replies == ["(error illegal_command_form)"]
    assert w.metrics()["command_errors"] == 1


def test_unknown_role_and_full_team_are_config_errors_that_write_no_log(tmp_path):
    from mpades.config import ConfigError

    with pytest.raises(ConfigError, match="role must be one of player, goalie, coach, trainer"):
        play({"x": (Recorder(), "referee", {})}, world={"log_dir": str(tmp_path)})
    crowd = {f"p{k}": (Recorder(), "player", {"team": "A"}) for k in range(12)}
    with pytest.raises(ConfigError, match="no_more_player"):
        play(crowd, world={"log_dir": str(tmp_path)})
    assert list(tmp_path.iterdir()) == []


def test_agents_without_a_role_are_players():
    config = {"domain": "soccer", "end_time": 100, "world": SHORT,
              "agents": [{"name": "north", "type": "chaser", "count": 2,
                          "params": {"team": "north"}}]}
    summary = run(parse_config(config))
    assert summary["metrics"]["team_l"] == "north" and summary["status"] == "ok"


def test_a_player_may_ask_for_its_unum_and_a_bad_one_is_a_config_error():
    from mpades.config import ConfigError

    first, second = Recorder(), Recorder()
    play({"a": (first, "player", {"team": "A", "unum": 9}), "b": (second, "player", {"team": "A"})},
         end_time=20)
    inits = [parse(m) for m in first.seen[0] + second.seen[0] if m.startswith("(init")]
    assert [m["unum"] for m in inits] == [9, 1]
    with pytest.raises(ConfigError, match=r"agent 'a': params.unum must be 1..11, got 12"):
        play({"a": (Recorder(), "player", {"team": "A", "unum": 12})}, end_time=20)


def test_an_in_process_trainer_with_its_eye_on_gets_see_global_every_cycle():
    from mpades.agent import Agent
    from mpades.engine import AgentEntry, Engine
    from mpades.think import DeclaredClock

    class EyeTrainer(Agent):
        def __init__(self) -> None:
            self.got: list[str] = []

        def think(self, ctx, sensation) -> None:
            first = not self.got
            self.got.extend(sensation or ())
            times = [m for m in self.got if m.startswith("(see_global ")]
            if first:
                ctx.act("(eye on)")
                ctx.act("(move (ball) 3 4)")
            elif len(times) == 3:
                ctx.act("(eye off)")

    trainer = EyeTrainer()
    w = SoccerWorld(coach=True)
    engine = Engine(w, [AgentEntry("trainer", trainer, DeclaredClock(0), "trainer", {})],
                    end_time=8 * 10 + 5, seed=0)
    engine.run()
    engine.close()
    sees = [m for m in trainer.got if m.startswith("(see_global ")]
    assert "(ok eye on)" in trainer.got and "(ok eye off)" in trainer.got
    assert len(sees) == 3  # the (eye off) sent at the third is realised before the next step
    assert all(m.startswith("(see_global 0 ((g r) 52.5 0) ((g l) -52.5 0) ((b) 3 4 0 0)")
               for m in sees)
    assert trainer.got[-1] == "(ok eye off)"
