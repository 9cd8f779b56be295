"""Drills for the player library: real games on the soccer world with a trainer setting
the scene, players running a skill, and the world's truth recorded beside their beliefs
(tests may read the truth to check; the players never do)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from domains.soccer.player.agent import PlayerAgent
from domains.soccer.player.commands import Commands
from domains.soccer.player.world import WorldModel
from domains.soccer.server.state import BALL, LEFT, RIGHT, player_index
from domains.soccer.server.world import SoccerWorld
from mpades.agent import Agent, ThinkContext
from mpades.engine import AgentEntry, Engine
from mpades.think import DeclaredClock


class Trainer(Agent):
    """Sends its commands in its first think cycle (realised before the first step)."""

    def __init__(self, commands: list[str]) -> None:
        self.commands = commands
        self.done = False

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        if not self.done:
            for c in self.commands:
                ctx.act(c)
            self.done = True


class Probe(PlayerAgent):
    """Runs ``skill(wm, cmds, step)`` each cycle; records (step, belief, truth) rows."""

    def __init__(self, skill: Callable[[WorldModel, Commands, int], None], **params: Any) -> None:
        super().__init__(**params)
        self.skill = skill
        self.world: SoccerWorld | None = None
        self.rows: list[dict[str, Any]] = []

    def play(self, wm: WorldModel, cmds: Commands) -> None:
        assert self.world is not None and self.world.stadium is not None
        s = self.world.stadium.state
        sign = 1.0 if wm.side == "l" else -1.0
        i = player_index(LEFT if wm.side == "l" else RIGHT, wm.unum)
        self.rows.append({
            "step": wm.step, "see": wm.see_step == wm.step, "mode": wm.mode.name,
            "me": (wm.me.x, wm.me.y), "true_me": (sign * s.pos[i][0], sign * s.pos[i][1]),
            "ball": (wm.ball.x, wm.ball.y), "ball_vel": (wm.ball.vx, wm.ball.vy),
            "vel_seen": wm.ball.vel_at == wm.step,
            "true_ball": (sign * s.pos[BALL][0], sign * s.pos[BALL][1]),
            "true_ball_vel": (sign * s.vel[BALL][0], sign * s.vel[BALL][1]),
            "kickable": wm.kickable(), "catcher": int(s.ball_catcher),
        })
        self.skill(wm, cmds, wm.step)


def run_drill(players: list[tuple[str, str, Probe | Agent]], trainer: list[str], cycles: int,
              seed: int = 0, **world: Any) -> SoccerWorld:
    """Play ``cycles`` steps in trainer mode with ``players`` = (team, role, agent) and the
    trainer's set-up commands; returns the world (its state is the truth)."""
    w = SoccerWorld(**{"coach": True, **world})
    entries = [AgentEntry("trainer", Trainer(trainer), DeclaredClock(0), "trainer", {})]
    for k, (team, role, agent) in enumerate(players):
        if isinstance(agent, Probe):
            agent.world = w
        entries.append(AgentEntry(f"p{k}", agent, DeclaredClock(0), role,
                                  {"team": team, "protocol": "data"}))
    engine = Engine(w, entries, end_time=cycles * 10 + 5, seed=seed)
    engine.run()
    engine.close()
    return w
