"""``setplays``: the online coach that plans our set plays and learns how the opponents defend them.

:class:`SetPlayCoach` watches ``see_global`` and the referee.  At each set
play of ours (free kick, corner, kick-in, indirect free kick) it reads the
situation from the first view in the new mode -- the ball, our players, the
opponents -- and, by ``plan``:

* ``mastn``: plans with :class:`~coach.setplays.planner.SetPlayPlanner`
  against its current opponent model;
* ``fixed``: the same template without the model (:meth:`SetPlayPlanner.fixed`);
* ``none``: says nothing (the players' own set play).

It says the plan as freeform messages, one a cycle (outside ``play_on`` the
coach channel takes them all and delivers one a cycle, at once).

Its opponent model, by ``model``: ``default`` (the fixed ``default`` model,
hold), ``oracle`` (``truth``, the model the opponents were built to follow),
or ``recognise``: the MAP model of a
:class:`~coach.opponents.watch.SetPlayRecogniser` -- the online recognition
of study S3, each model's pace summed out, momentum, a ball-chaser, marking
within 30 m of what each defender has seen -- over hold, chase the ball, fall
back and mark, updated after each of our set plays from where the opponents
were ``observe_delta`` cycles after the kick (a set play cut short by a
stoppage is not used).  Before any observation it is the first model, hold,
as the default is.

Its metric ``setplays`` lists each set play (the model planned with, the
plan's prediction and waypoints, the chunks said), ``posterior`` the final
posterior, ``recognised`` its MAP model and ``recognised_true`` whether that is
``truth``.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from coach.mastn import PlanError
from coach.opponents import ChaseBall, FallBack, Hold, MarkNearest
from coach.opponents.watch import RecognitionSettings, SetPlayRecogniser
from coach.setplays.plan import encode
from coach.setplays.planner import PlannerConfig, SetPlayPlanner, situation_from_positions
from domains.soccer.params import ServerParams
from domains.soccer.teams.coach_sensing import SensingCoach
from mpades.agent import ThinkContext

#: the set-play modes the coach plans for (the side suffix is added)
OUR_SET_PLAYS = ("free_kick", "corner_kick", "kick_in", "indirect_free_kick")
MODELS = {m.name: m for m in (Hold(), ChaseBall(), FallBack(), MarkNearest())}


class SetPlayCoachParams(BaseModel):
    """The coach's parameters (``team``/``protocol``/``version`` as for every coach)."""

    model_config = ConfigDict(extra="forbid")

    team: str = "left"
    protocol: Literal["text", "data"] = "data"
    version: int = 19
    plan: Literal["mastn", "fixed", "none"] = "mastn"
    model: Literal["recognise", "default", "oracle"] = "recognise"
    default: str = Field("hold", description="the default model's name")
    truth: str | None = Field(None, description="the opponents' true model (for oracle)")
    kicker: int | None = Field(None, description="our set-play taker (None: nearest the ball)")
    receivers: list[int] | None = Field(None, description="the two receivers (None: next nearest)")
    latency: int = Field(3, ge=1, description="the executors' news latency, checked for deadlocks")
    observe_delta: int = Field(10, ge=1, le=15, description="cycles after the kick the "
                               "opponents' positions are compared with the models")
    plan_ids: str = Field("pqrstuvwxyz", description="plan ids, used in turn")


class SetPlayCoach(SensingCoach):
    """Plans and says our set plays; recognises the opponents' set-play model (docstring)."""

    Params = SetPlayCoachParams

    def __init__(self, **params: Any) -> None:
        self.p = SetPlayCoachParams(**params)
        for name in (self.p.default, self.p.truth):
            if name is not None and name not in MODELS:
                raise ValueError(f"unknown model {name!r} (models: {', '.join(MODELS)})")
        if self.p.model == "oracle" and self.p.truth is None:
            raise ValueError("model = 'oracle' needs truth, the opponents' model")
        self.recogniser = SetPlayRecogniser(
            RecognitionSettings(delta=self.p.observe_delta, max_plays=200, models=list(MODELS)),
            self.p.team)
        self.server = ServerParams()
        self.side = "l"  # until (init SIDE ok)
        self.eye_sent = False
        self.time = 0
        self.view: dict[str, Any] | None = None
        self.pending = False  #: a set play of ours began: plan at the next view
        self.queue: list[str] = []
        self.plays: list[dict[str, Any]] = []
        self._changed = False

    # ---- what it senses -------------------------------------------------------------------

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        for msg in self.sensed(sensation):
            if msg.get("type") == "see_global":
                self.time = int(msg["time"])
                self.view = self._frame(msg)
                self.recogniser.side = self.side
                if self.recogniser.see(msg, self.play_mode):
                    if self.plays:
                        self.plays[-1]["recognised_after"] = self.recogniser.current
                    self._changed = True
        if not self.eye_sent:
            ctx.act("(eye on)")
            self.eye_sent = True
        if self.pending and self.view is not None:
            self.pending = False
            self._plan()
        if self.queue:
            ctx.act(f'(say (freeform "{self.queue.pop(0)}"))')
        if self._changed:
            ctx.metric("setplays", self.plays)
            ctx.metric("posterior", {k: round(v, 4) for k, v in self.recogniser.posterior.items()})
            ctx.metric("recognised", self.recogniser.current)
            if self.p.truth is not None:
                ctx.metric("recognised_true", int(self.recogniser.current == self.p.truth))
            self._changed = False

    def server_params(self, params: dict[str, Any]) -> None:
        """Keep the server's parameters the planner and the recogniser use (those they know
        by name)."""
        self.server = ServerParams(**{k: v for k, v in params.items()
                                      if k in ServerParams.model_fields})
        self.recogniser.params = self.server

    def referee(self, message: str) -> None:
        """Start a set play of ours (planned at the next view); the play mode follows the
        referee."""
        ours = tuple(f"{m}_{self.side}" for m in OUR_SET_PLAYS)
        if message in ours and self.play_mode != message:
            self.pending = True
        super().referee(message)

    def _frame(self, msg: dict[str, Any]) -> dict[str, Any]:
        """The view in our team's coordinates: ball, our players and opponents by unum."""
        sign = 1.0 if self.side == "l" else -1.0
        ball = np.zeros(2)
        ours: dict[int, np.ndarray] = {}
        theirs: dict[int, np.ndarray] = {}
        for o in msg["objects"]:
            if o["name"] == "b":
                ball = sign * np.array([o["x"], o["y"]], dtype=float)
            elif o["name"] == "p":
                pos = sign * np.array([o["x"], o["y"]], dtype=float)
                (ours if o["team"] == self.p.team else theirs)[int(o["unum"])] = pos
        unums = sorted(theirs)
        return {"ball": ball, "ours_by_unum": ours, "opp_unums": unums,
                "ours": np.array([ours[u] for u in sorted(ours)]) if ours else np.zeros((0, 2)),
                "opponents": np.array([theirs[u] for u in unums]) if unums else np.zeros((0, 2))}

    # ---- recognition ----------------------------------------------------------------------

    def model_name(self) -> str:
        """The model plans are made against now."""
        if self.p.model == "oracle":
            return str(self.p.truth)
        if self.p.model == "default":
            return self.p.default
        return self.recogniser.current

    # ---- planning -------------------------------------------------------------------------

    def _plan(self) -> None:
        v = self.view
        assert v is not None
        entry: dict[str, Any] = {"time": self.time, "mode": self.play_mode, "plan": self.p.plan,
                                 "model": self.model_name()}
        self.plays.append(entry)
        self._changed = True
        if self.p.plan == "none" or len(v["ours_by_unum"]) < 3 or len(v["opponents"]) == 0:
            return
        ids = self.p.plan_ids
        plan_id = ids[(len(self.plays) - 1) % len(ids)]
        try:
            situation = situation_from_positions(v["ball"], v["ours_by_unum"], v["opponents"],
                                                 self.p.kicker, self.p.receivers,
                                                 self.play_mode.rpartition("_")[0])
            planner = SetPlayPlanner(MODELS[entry["model"]], self.server,
                                     PlannerConfig(latency=self.p.latency))
            plan = (planner.plan(situation, plan_id) if self.p.plan == "mastn"
                    else planner.fixed(situation, plan_id))
            chunks = encode(plan, self.server.say_coach_msg_size)
        except PlanError as exc:
            entry["error"] = str(exc)
            return
        entry.update(plan.info, id=plan_id, chunks=len(chunks),
                     characters=sum(len(c) for c in chunks))
        self.queue += chunks
