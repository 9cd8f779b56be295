"""The maze world: conformance, steps and episodes, walls and phases, slip, messages, logs."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest

from domains.maze.obslog import read_log
from domains.maze.world import MazeWorld
from mpades.agent import Agent, ThinkContext
from mpades.config import ConfigError, parse_config
from mpades.engine import AgentEntry, Engine
from mpades.runner import build
from mpades.testing import check_world
from mpades.think import DeclaredClock
from mpades.world import ActionError

CORRIDOR = "#######\n#S...G#\n#######\n"
DOOR = "#######\n#S.0.G#\n###1###\n"  # the 1 in the outer wall makes two phases


class Script(Agent):
    """Sends ``moves[i % len]`` in its i-th think cycle (``per_cycle`` times); keeps sensations."""

    def __init__(self, moves: list[Any], per_cycle: int = 1) -> None:
        self.moves = moves
        self.per_cycle = per_cycle
        self.seen: list[Any] = []

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        if sensation is None:
            return
        self.seen.append(sensation)
        for _ in range(self.per_cycle):
            ctx.act(self.moves[(len(self.seen) - 1) % len(self.moves)])


def run_world(agents: dict[str, Agent], roles: dict[str, str] | None = None, *, seed: int = 0,
              end_time: int = 10**6, **params: Any) -> tuple[MazeWorld, Any]:
    world = MazeWorld(**params)
    roles = roles or {}
    entries = [AgentEntry(n, a, DeclaredClock(1), role=roles.get(n, n)) for n, a in agents.items()]
    engine = Engine(world, entries, end_time=end_time, seed=seed)
    return world, engine.run()


def test_conformance_checker_passes_on_generated_and_bundled_mazes():
    check_world(MazeWorld, params={"width": 9, "height": 9, "moving_walls": 2, "episodes": 3,
                                   "max_steps": 40, "start": "random"},
                agents=[("w-0", "walker"), ("w-1", "walker"), ("coach", "coach")], end_time=3000)
    check_world(MazeWorld, params={"layout": "rooms9", "episodes": 2, "max_steps": 30},
                agents=2, end_time=2000)


def test_a_straight_walk_takes_one_step_per_cell_and_episodes_repeat():
    world, stats = run_world({"walker": Script(["E"])}, layout_text=CORRIDOR, slip=0.0,
                             episodes=3)
    m = world.metrics()
    assert m["steps_to_goal"] == [4, 4, 4] and m["reached"] == [True] * 3
    assert m["by_role"]["walker"]["mean_steps"] == 4.0
    assert m["success_rate"] == 1.0 and m["shortest_path"] == 4.0
    assert stats.stopped_by == "world"


def test_an_episode_is_cut_off_at_max_steps_and_bumps_are_counted():
    world, _ = run_world({"stuck": Script(["W"])}, layout_text=CORRIDOR, slip=0.0, episodes=2,
                         max_steps=7)
    m = world.metrics()
    assert m["steps_to_goal"] == [7, 7] and m["reached"] == [False, False]
    assert m["bumps"] == 14


def test_a_moving_wall_blocks_only_in_its_phase():
    # phase 0 for steps 0-2, phase 1 for steps 3-5: the door at x=3 opens at step 3
    world, _ = run_world({"walker": Script(["E"])}, layout_text=DOOR, slip=0.0, episodes=1,
                         phase_steps=[3, 3])
    m = world.metrics()
    assert m["steps_to_goal"] == [6] and m["bumps"] == 2
    assert [world.phase_at(k) for k in range(8)] == [0, 0, 0, 1, 1, 1, 0, 0]


def test_only_the_first_move_of_a_step_counts():
    world, _ = run_world({"walker": Script(["E"], per_cycle=3)}, layout_text=CORRIDOR, slip=0.0,
                         episodes=1)
    m = world.metrics()
    assert m["steps_to_goal"] == [4] and m["ignored_moves"] == 2 * 4


def test_slip_sends_a_move_elsewhere_with_the_configured_probability():
    open_field = "#" * 9 + "\n" + ("#" + "." * 7 + "#\n") * 3 + "#S.....G#\n" + "#" * 9 + "\n"
    world, _ = run_world({"walker": Script(["N", "S"])}, layout_text=open_field, slip=0.3,
                         episodes=1, max_steps=4000, seed=11)
    moves = world.metrics()["steps_to_goal"][0]
    slips = world.counters["slips"]
    # a binomial count: within 4 standard deviations of 0.3 * moves
    assert abs(slips - 0.3 * moves) < 4 * np.sqrt(moves * 0.3 * 0.7)


def test_sensations_show_nearby_walls_the_goal_and_the_plan_once_per_episode():
    walker = Script(["E"])
    run_world({"walker": walker}, layout_text=CORRIDOR, slip=0.0, episodes=2, plan_error=0.0)
    first = walker.seen[0]
    assert first["cell"] == [1, 1] and first["goal"] == [5, 1] and first["size"] == [7, 3]
    assert sorted(map(tuple, first["walls"])) == [(0, 0), (0, 1), (0, 2), (1, 0), (1, 2),
                                                 (2, 0), (2, 2)]
    assert first["plan"] == ["#######", "#.....#", "#######"]
    with_plan = [s["episode"] for s in walker.seen if "plan" in s]
    assert with_plan == [0, 1]


def test_a_fully_wrong_plan_flips_every_inner_cell_but_start_and_goal():
    walker = Script(["E"])
    run_world({"walker": walker}, layout_text=CORRIDOR, slip=0.0, episodes=1, plan_error=1.0)
    assert walker.seen[0]["plan"] == ["#######", "#.###.#", "#######"]


def test_coaches_see_the_world_and_their_advice_is_delivered_as_a_message():
    advice = {"regions": [[0, 0, 0, 6, 2]], "rules": [[0, None, 0]]}
    coach = Script([{"to": "walker", "advice": advice}, {"report": {"sent": 1}}])
    walker = Script(["E"])
    world, _ = run_world({"coach": coach, "walker": walker}, {"coach": "coach"},
                         layout_text=CORRIDOR, slip=0.0, episodes=2)
    assert "world" in coach.seen[0] and "world" not in coach.seen[1]
    described = coach.seen[0]["world"]
    assert described["navigators"] == {"walker": "walker"}
    assert described["layout"] == world.layout.to_text()
    assert described["rules"]["phase_steps"] == [25]
    got = [s["messages"] for s in walker.seen if "messages" in s]
    assert got[0] == [{"from": "coach", "advice": advice}]
    assert world.advice_received("walker") == advice
    assert world.metrics()["reports"] == {"coach": {"sent": 1}}


@pytest.mark.parametrize(("agent", "raw", "reason"), [
    ("walker", "X", "moves are N, E, S, W"),
    ("walker", {"to": "walker", "advice": {}}, "only coaches may send advice"),
    ("coach", "N", "a coach cannot send 'N'"),
    ("coach", {"to": "nobody", "advice": {}}, "not a navigator"),
    ("coach", {"to": "walker", "advice": {"regions": [], "rules": []}}, "1.."),
    ("coach", {"report": [1]}, "string keys"),
    ("coach", {"shout": 1}, "unknown action"),
    ("coach", {"report": {"x": "y" * 70000}}, "exceeds max_message_bytes"),
])
def test_invalid_actions_are_refused_without_changing_the_world(agent, raw, reason):
    world, _ = run_world({"coach": Script([{"report": {}}]), "walker": Script(["E"])},
                         {"coach": "coach"}, layout_text=CORRIDOR, episodes=1)
    before = json.dumps(world.snapshot(), sort_keys=True)
    with pytest.raises(ActionError, match=reason):
        world.parse_action(agent, raw)
    assert json.dumps(world.snapshot(), sort_keys=True) == before


def test_the_observation_log_holds_each_episode_at_consecutive_steps(tmp_path):
    path = tmp_path / "obs.jsonl"
    world, _ = run_world({"walker": Script(["E"]), "coach": Script([{"report": {}}])},
                         {"coach": "coach"}, layout_text=CORRIDOR, slip=0.0, episodes=2,
                         observation_log=str(path), keep_observations=True)
    log = read_log(path)
    assert log.header["agents"] == {"walker": "walker"}  # coaches have no body to observe
    assert log.layout_text == world.layout.to_text()
    rows = list(zip(log.episode.tolist(), log.step.tolist(), log.x.tolist(), strict=True))
    # episode 0: steps 0..4 from x=1 to the goal at x=5; episode 1 starts at step 4
    assert rows == [(0, 0, 1), (0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 5),
                    (1, 4, 1), (1, 5, 2), (1, 6, 3), (1, 7, 4), (1, 8, 5)]
    memory = world.observations()
    assert memory.step.tolist() == log.step.tolist() and memory.x.tolist() == log.x.tolist()


def test_runs_repeat_exactly_and_run_seeded_mazes_differ_by_seed():
    def digest(seed: int, maze_seed: Any) -> tuple[str, str]:
        world = MazeWorld(maze_seed=maze_seed, width=9, height=9, episodes=2, max_steps=200,
                          moving_walls=2)
        entries = [AgentEntry(n, cls(), DeclaredClock(1), role=n)
                   for n, cls in MazeWorld.agent_types.items()]
        from mpades.canonical import Recorder

        stats = Engine(world, entries, end_time=10**6, seed=seed, recorder=Recorder()).run()
        return stats.digest, world.layout.to_text()

    assert digest(3, "run") == digest(3, "run")
    assert digest(3, "run")[1] != digest(4, "run")[1]
    assert digest(3, 0)[1] == digest(4, 0)[1]


@pytest.mark.parametrize(("world", "message"), [
    ({"layout": "rooms9", "layout_text": CORRIDOR}, "not both"),
    ({"width": 14}, "odd width and height"),
    ({"layout_text": DOOR, "phase_steps": [1, 2, 3]}, "lists 3 phases but the layout has 2"),
    ({"slip": 1.0}, "world.slip"),
    ({"layout_text": "###\n#S#\n###\n"}, "no goal"),
])
def test_bad_world_parameters_are_config_errors(world, message):
    config = parse_config({"domain": "maze", "end_time": 10, "world": world})
    with pytest.raises(ConfigError, match=message):
        build(config)


def _maze_config(log: str, episodes: int = 1):
    from mpades.config import parse_config

    return parse_config({"domain": "maze", "end_time": 100_000, "seed": 1,
                         "world": {"width": 9, "height": 9, "episodes": episodes,
                                   "max_steps": 50, "observation_log": log},
                         "agents": [{"name": "w", "type": "wall_follower"}]})


def test_a_relative_observation_log_is_written_under_the_runs_folder(tmp_path, monkeypatch):
    from domains.maze.obslog import read_log
    from mpades.runner import run

    monkeypatch.chdir(tmp_path)
    for out in ("a", "b"):  # two runs (as two workers of a sweep) never share the file
        run(_maze_config("logs/obs.jsonl"), tmp_path / out)
        assert read_log(tmp_path / out / "logs" / "obs.jsonl").header["agents"] == {"w": "w"}
    assert not (tmp_path / "logs").exists()
    absolute = tmp_path / "elsewhere" / "obs.jsonl"
    run(_maze_config(str(absolute)), tmp_path / "c")  # told otherwise: used as given
    assert read_log(absolute).header["agents"] == {"w": "w"}


@pytest.mark.parametrize("log, message", [
    ("../../escape.jsonl", "leaves the run's folder"),
    ("obs.jsonl", "this run has no output folder"),
])
def test_an_observation_log_outside_the_run_is_refused(tmp_path, log, message):
    from mpades.config import ConfigError
    from mpades.runner import run

    out = tmp_path / "out" if log.startswith("..") else None
    with pytest.raises(ConfigError, match=message):
        run(_maze_config(log), out)
    assert not (tmp_path / "escape.jsonl").exists()
