"""``advised`` players that also execute the set-play plans their online coach says.

:class:`PlanPlayer` is an :class:`~domains.soccer.teams.advised.AdvisedPlayer`
(so it follows CLang rules as before) that collects the coach's freeform plan
chunks (:mod:`coach.setplays.plan`).  When a plan is complete -- the cycle its
last chunk is heard, the same cycle for every teammate, which is the plan's
``start`` -- a player that owns points in it runs a
:class:`~coach.setplays.execution.PlanRun`; the others ignore it.  While the
run decides its commands the base behaviour waits; when it is done, or
aborted, the player plays its base behaviour again (a kicker keeps off the
ball it has just passed, as the base team's set-play taker does).

Its metric ``plans`` lists each plan it took part in (:meth:`PlanRun.summary`);
``plan_violations`` counts the plans' constraints broken by the times it knows,
``plans_done`` and ``plans_aborted`` are the shares of its plans that ended so.
While the coach is saying a plan at our set play (some chunks heard, not
all) the players hold still for up to :data:`PLAN_WAIT` cycles, so the
set play is not taken from under it.  The domain's own team list does not import this (the domain imports no coach
module): a config names it ``coach.setplays.player:PlanPlayer``.
"""

from __future__ import annotations

from typing import Any

from pydantic import Field

from coach.mastn import PlanError
from coach.setplays.execution import PlanRun, agent_name
from coach.setplays.plan import ChunkCollector
from domains.soccer.player import skills
from domains.soccer.player.commands import Commands
from domains.soccer.player.world import WorldModel
from domains.soccer.teams import advised
from domains.soccer.teams.base import NO_SECOND_TOUCH
from domains.soccer.teams.base_style import BaseStyle
from mpades.agent import ThinkContext

_PLAN_FIELDS = ("plan_latency", "go_margin", "hold_back")
#: cycles into our set play the players wait for a plan being said before playing it their way
PLAN_WAIT = 30


class PlanStyle(BaseStyle):
    """A base player's style plus how it executes plans."""

    plan_latency: int = Field(3, ge=1, le=20, description="cycles news of a teammate's point "
                              "may take (the executors' latency)")
    go_margin: int = Field(8, ge=0, le=20, description="a run starts this many cycles before "
                           "its window closes")
    hold_back: int = Field(0, ge=0, le=100, description="cycles the player waits past the start "
                           "of each of its runs (0; more to see a plan missed)")


class PlanPlayer(advised.AdvisedPlayer):
    """An advised player that executes set-play plans (see the module docstring)."""

    Params = PlanStyle

    def __init__(self, **params: Any) -> None:
        own = {k: params.pop(k) for k in _PLAN_FIELDS if k in params}
        super().__init__(**params)
        self.plan_style = PlanStyle(**params, **own)
        self.collector = ChunkCollector()
        self.run: PlanRun | None = None
        self.runs: list[PlanRun] = []
        self._reported: list[dict[str, Any]] = []
        self._open = False

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        super().think(ctx, sensation)
        if not self._open and not self._reported and not self.runs:
            # no plan yet: the metrics exist from the start (a study reads them in every run)
            for name in ("plan_violations", "plans_done", "plans_aborted"):
                ctx.metric(name, 0)
            self._open = True
        if self.runs and (self.run is not None or self._open):
            summary = [r.summary() for r in self.runs]
            if summary != self._reported:
                ctx.metric("plans", summary)
                n = len(summary)
                ctx.metric("plan_violations", sum(r["violations"] for r in summary))
                ctx.metric("plans_done", sum(r["status"] == "done" for r in summary) / n)
                ctx.metric("plans_aborted", sum(r["status"] == "aborted" for r in summary) / n)
                self._reported = summary
            self._open = self.run is not None  # one more report after a run ends

    def play(self, wm: WorldModel, cmds: Commands) -> None:
        if not self._announced:
            cmds.clang_versions(*advised.CLANG_VERSIONS)
            self._announced = True
        self._hear_plans(wm)
        run = self.run
        if run is not None:
            if run.step(wm, cmds):
                skills.view_for_ball(wm, cmds)
                skills.face_ball_or_scan(wm, cmds)
                return
            if run.executed and not run.acting:
                last = max(run.executed.values())
                self.keep_off_until = max(self.keep_off_until, last + NO_SECOND_TOUCH)
            if run.status != "running" and not run.has_news:
                self.run = None  # done or off, and everything it had to say is said
        elif (self.collector.pending and wm.mode.our_set_play
              and wm.step - wm.mode.since < PLAN_WAIT):
            # the coach is still saying a plan: keep the set play as it is until it is heard
            if wm.ball.seen_at >= 0:
                skills.turn_to_point(wm, cmds, wm.ball.x, wm.ball.y)
            skills.view_for_ball(wm, cmds)
            return
        super().play(wm, cmds)

    def _hear_plans(self, wm: WorldModel) -> None:
        coach = "online_coach_left" if wm.side == "l" else "online_coach_right"
        for m in wm.heard:
            if m.get("sender") != coach or m.get("kind") != "freeform":
                continue
            try:
                plan = self.collector.add(str(m["message"]))
            except PlanError as exc:
                self.log.problem(wm.time, f"plan: {exc}")
                continue
            if plan is None or agent_name(wm.unum) not in plan.mastn.owners:
                continue
            s = self.plan_style
            self.run = PlanRun(plan, wm.unum, wm.step, latency=s.plan_latency,
                               go_margin=s.go_margin, hold_back=s.hold_back,
                               in_a_row=not wm.rules.hears_every_cycle)
            self.runs.append(self.run)


def team(side: str, name: str, protocol: str = "data", host: str | None = None,
         **style: Any) -> list[dict[str, Any]]:
    """Eleven plan-executing advised players for ``side`` named ``name``."""
    entries = advised.team(side, name, protocol=protocol, host=host, **style)
    for e in entries:
        e["type"] = "coach.setplays.player:PlanPlayer"
    return entries
