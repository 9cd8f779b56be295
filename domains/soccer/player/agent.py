"""``PlayerAgent``: the mpades agent a team's players derive from.

Each cycle it feeds the sensation to its :class:`~domains.soccer.player.world.WorldModel`
(text is parsed, structured data taken as is), calls :meth:`PlayerAgent.play`
with the model and an empty :class:`~domains.soccer.player.commands.Commands`,
and sends what ``play`` wrote as one message.  A team overrides ``play``
only.  The agent's params are those of its ``[[agents]]`` entry: ``team``
(its team's name, required) and ``protocol``; the rest go to the subclass.
"""

from __future__ import annotations

from time import thread_time
from typing import Any

from domains.soccer.player.commands import Commands
from domains.soccer.player.world import WorldModel
from mpades.agent import Agent, AgentSetup, ThinkContext


class PlayerAgent(Agent):
    """A soccer player built on the world model (see the module docstring)."""

    def __init__(self, **params: Any) -> None:
        self.params = params
        self.wm: WorldModel | None = None
        self.cmds = Commands()
        #: CPU seconds (this thread's) spent in think so far (benchmarks: the players' share)
        self.think_s = 0.0

    def setup(self, ctx: AgentSetup) -> None:
        super().setup(ctx)
        team = ctx.params.get("team") or "left"
        self.wm = WorldModel(str(team), goalie=ctx.role == "goalie")

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        t0 = thread_time()
        wm = self.wm
        assert wm is not None, "PlayerAgent.think before setup"
        wm.update(sensation)
        if wm.ready and sensation:
            cmds = self.cmds
            cmds.clear()
            self.play(wm, cmds)
            cmds.tell(wm)
            text = cmds.text()
            if text:
                ctx.act(text)
        self.think_s += thread_time() - t0

    def play(self, wm: WorldModel, cmds: Commands) -> None:
        """Decide this cycle's commands from ``wm`` into ``cmds`` (override this)."""
        raise NotImplementedError
