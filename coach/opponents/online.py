"""``RecognisingCoach``: the online coach that recognises the opponents' set-play model in a game.

It turns its eye on and, from ``see_global`` and the referee's play modes
alone (what the coach channel shows), watches every set play its own side
takes (kick-ins, corners, goal and free kicks; not kick-offs): the
opponents' positions when the set play is taken (the last cycle before
``play_on``), the ball's path and our players' paths over the next
``delta`` cycles, and where the opponents are then -- the observation of
:func:`coach.opponents.setplay.observed_set_play`, as
:func:`~coach.opponents.setplay.set_plays_from_log` reads it from a log
(a set play cut short by a new stoppage is skipped).  The opponents' goalie
is left out: in every team it follows its goalie code, not the team's
set-play movement.

After each observed set play it recognises the model over the five standard
models (:func:`~coach.opponents.models.standard_models`, the formation for
``return_to_formation`` being the opponents' mean positions in ``play_on``
so far).  Players turn before they run, so a model's pace is unknown: the
posterior treats it as a nuisance parameter with a uniform prior over
:data:`~coach.opponents.recognition.PACES` and sums it out (each model's likelihood of the set plays so
far is its mean over the paces; ``hold`` does not depend on it).  The models
start each opponent from where its motion at the kick carries it
(``SetPlay.velocity``, from ``see_global``) and let each defender go for the
ball with probability ``chaser`` (default 0.1: teams send their player first
to the ball), and ``mark_nearest`` marks only an attacker within
``mark_within`` (30 m) of the defender, and (``mark_seen``) only one the defender
can know of: one that was in its view cone (``view_angle``, from the body and
neck directions in ``see_global``) in the last ``view_memory`` cycles
(:func:`~coach.opponents.setplay.view_seen`), re-deciding every cycle.  Also
reported, for comparison: each model at its
maximum-likelihood pace (:func:`~coach.opponents.recognition.fit_pace`'s
choice, ``_fitted``), at full pace (``_full_pace``), and pace summed out with
the models as the first S3 run had them -- no momentum, no chaser, no marking
zone (``_still``); and pace summed out with every attacker known to every
defender, as the third S3 run had it (``_blind``).  The first ``max_plays`` set
plays count.

Reported metrics (``agents.<coach>.<name>`` in a study): ``set_plays`` and
``set_play_times`` (the game time at each kick),
``recognised`` (the MAP model after each set play), ``posterior`` (the last
one), ``paces``; and with ``truth`` -- the model the opponents' code follows,
read only for these metrics -- ``correct`` (1 if the MAP model after ``k``
set plays is the truth, ``k = 1..max_plays``; 0 for a ``k`` not reached),
``posterior_true``, ``correct_at_K`` for each ``K`` of ``report_at``, and the
same for the other four (``correct_fitted``, ``correct_fitted_at_K``,
``correct_full_pace``, ``correct_full_pace_at_K``, ``correct_still``,
``correct_still_at_K``, ``correct_blind``, ``correct_blind_at_K``).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from scipy.special import logsumexp

from coach.opponents.models import standard_models
from coach.opponents.reach import PlayerDynamics
from coach.opponents.recognition import PACES
from coach.opponents.setplay import (
    NORMAL_VIEW_ANGLE,
    SET_PLAY_MODES,
    VIEW_MEMORY,
    SetPlay,
    observed_set_play,
    view_seen,
)
from domains.soccer.params import ServerParams, split_params
from domains.soccer.teams.coach_sensing import SensingCoach
from mpades.agent import ThinkContext

MODEL_NAMES = ("hold", "chase_ball", "fall_back", "mark_nearest", "return_to_formation")


class RecognisingParams(BaseModel):
    """The coach's parameters (see the module docstring)."""

    model_config = ConfigDict(extra="forbid")
    team: str = Field(description="our team's name")
    protocol: str = "data"
    version: int = 19
    delta: int = Field(10, ge=1, le=100, description="cycles from the kick to the observation")
    max_plays: int = Field(10, ge=1, le=200, description="set plays that count")
    truth: str | None = Field(None, description="the opponents' true model (for the metrics only)")
    report_at: list[int] = Field([1, 3, 5, 10], description="k of the correct_at_k metrics")
    mark_within: float | None = Field(30.0, gt=0.0,
                                      description="mark_nearest: a defender marks only an "
                                                  "attacker this near (m; None: any)")
    mark_seen: bool = Field(True, description="mark_nearest: a defender marks only an attacker "
                                              "it can know of (its views)")
    view_angle: float = Field(NORMAL_VIEW_ANGLE, gt=0.0, le=360.0,
                              description="the defenders' view width assumed (degrees)")
    view_memory: int = Field(VIEW_MEMORY, ge=1, le=200,
                             description="cycles a defender remembers an attacker it saw")
    chaser: float = Field(0.1, ge=0.0, lt=1.0,
                          description="the chance a defender goes for the ball whatever its "
                                      "team's model (MovementModel's chaser)")


class RecognisingCoach(SensingCoach):
    """Online coach: watches our set plays and recognises the opponents' movement model."""

    Params = RecognisingParams

    def __init__(self, **params: Any) -> None:
        self.p = RecognisingParams(**params)
        if self.p.truth is not None and self.p.truth not in MODEL_NAMES:
            raise ValueError(f"truth {self.p.truth!r} is not a model ({', '.join(MODEL_NAMES)})")
        self.eye_sent = False
        self.params = ServerParams()
        self.pos: list[np.ndarray] = []
        self.vel: list[np.ndarray] = []
        self.face: list[np.ndarray] = []  # body + neck, degrees
        self.ball: list[np.ndarray] = []
        self.modes: list[str] = []
        self.times: list[int] = []
        self.goalie = 0  # the opponents' goalie, 0-based unum - 1
        self.pending: list[int] = []  # rows at which one of our set plays was taken
        self.plays: list[SetPlay] = []
        self.recognised: list[str] = []
        self.recognised_fitted: list[str] = []
        self.recognised_full: list[str] = []
        self.recognised_still: list[str] = []
        self.recognised_blind: list[str] = []
        self.posterior_true: list[float] = []
        self.posterior: dict[str, float] = {}
        self.paces: dict[str, float] = {}

    # ---- sensing ----------------------------------------------------------------------------
    @property
    def defending(self) -> str:
        return "r" if self.side == "l" else "l"

    def _see(self, msg: dict[str, Any]) -> None:
        pos = np.full((22, 2), np.nan)
        vel = np.zeros((22, 2))
        face = np.full(22, np.nan)
        ball = np.zeros(2)
        ours = 0 if self.side == "l" else 11
        for obj in msg["objects"]:
            if obj["name"] == "b":
                ball[:] = obj["x"], obj["y"]
            elif obj["name"] == "p":
                mine = obj["team"] == self.p.team
                k = obj["unum"] - 1 + (ours if mine else 11 - ours)
                pos[k] = obj["x"], obj["y"]
                vel[k] = obj["vx"], obj["vy"]
                face[k] = obj["body"] + obj["neck"]
                if not mine and obj.get("goalie"):
                    self.goalie = obj["unum"] - 1
        self.pos.append(pos)
        self.vel.append(vel)
        self.face.append(face)
        self.ball.append(ball)
        self.modes.append(self.play_mode)
        self.times.append(int(msg["time"]))
        self._advance()

    def _advance(self) -> None:
        """Start, drop or complete the pending set plays at the newest row."""
        j = len(self.modes) - 1
        ours = {f"{m}_{self.side}" for m in SET_PLAY_MODES if m != "kick_off"}
        if j >= 1 and self.modes[j - 1] in ours and self.modes[j] == "play_on":
            self.pending.append(j - 1)
        still = []
        for k in self.pending:
            if self.modes[j] != "play_on":
                continue  # cut short by a new stoppage
            if j - k < self.p.delta:
                still.append(k)
            elif len(self.plays) < self.p.max_plays:
                self._observe(k)
        self.pending = still

    def _observe(self, k: int) -> None:
        pos, ball = np.array(self.pos[k:k + self.p.delta + 1]), np.array(self.ball[k:])
        defenders = [i for i in range(11) if i != self.goalie]
        team = slice(0, 11) if self.defending == "l" else slice(11, 22)
        seen = pos[:, team][:, defenders]
        if np.isnan(seen).any() or np.isnan(pos[0]).any():
            return  # someone was not on the pitch
        dyn = (PlayerDynamics.from_params(self.params),) * len(defenders)
        play = observed_set_play(pos, ball, 0, self.p.delta, self.defending, dyn, defenders,
                                 {"mode": self.modes[k], "time": self.times[k]},
                                 vel=np.array(self.vel[k:k + 1]))
        if self.p.mark_seen:
            first = max(0, k - self.p.view_memory + 1)
            rows = slice(first, k + self.p.delta + 1)
            play = replace(play, seen=view_seen(
                np.array(self.pos[rows]), np.array(self.face[rows]), k - first, self.p.delta,
                self.defending, defenders, memory=self.p.view_memory,
                view_angle=self.p.view_angle))
        self.plays.append(play)
        self._recognise()

    # ---- recognition ----------------------------------------------------------------------------
    def _home(self) -> np.ndarray:
        """The opponents' mean positions over the play_on rows so far (all rows if none)."""
        pos, modes = np.array(self.pos), np.array(self.modes)
        team = slice(0, 11) if self.defending == "l" else slice(11, 22)
        rows = pos[modes == "play_on"] if (modes == "play_on").any() else pos
        return np.nan_to_num(np.nanmean(rows[:, team], axis=0))

    def _paced(self, plays: list[SetPlay], *, first_run: bool = False
               ) -> tuple[list[str], np.ndarray]:
        """The models' names and ``ll[m, p]``: the summed log likelihood of ``plays`` under
        model m at pace p (:data:`PACES`); ``first_run``: the models without chaser and
        marking zone, as the first S3 run had them."""
        home = self._home()
        models = (standard_models(home) if first_run else
                  standard_models(home, chaser=self.p.chaser, mark_within=self.p.mark_within))
        ll = np.array([[sum(m.with_pace(p).log_likelihood(play) for play in plays)
                        for p in PACES] for m in models])
        return [m.name for m in models], ll

    def _recognise(self) -> None:
        names, ll = self._paced(self.plays)
        marginal = logsumexp(ll, axis=1) - np.log(len(PACES))  # the pace summed out
        post = np.exp(marginal - logsumexp(marginal))
        best = np.argmax(ll, axis=1)  # each model's maximum-likelihood pace (ties: full pace)
        self.recognised.append(names[int(np.argmax(marginal))])
        self.recognised_fitted.append(names[int(np.argmax(ll.max(axis=1)))])
        self.recognised_full.append(names[int(np.argmax(ll[:, 0]))])
        # the same, pace summed out, with the models of the first run (opponents standing at
        # the kick, nobody going for the ball, marking at any distance): for comparison
        still = [replace(play, velocity=None, seen=None) for play in self.plays]
        _, ll_still = self._paced(still, first_run=True)
        self.recognised_still.append(names[int(np.argmax(logsumexp(ll_still, axis=1)))])
        # and with every attacker known to every defender (the third run's models)
        blind = [replace(play, seen=None) for play in self.plays]
        _, ll_blind = self._paced(blind)
        self.recognised_blind.append(names[int(np.argmax(logsumexp(ll_blind, axis=1)))])
        self.posterior = {n: round(float(v), 6) for n, v in zip(names, post, strict=True)}
        self.paces = {n: PACES[int(b)] for n, b in zip(names, best, strict=True)}
        if self.p.truth is not None:
            self.posterior_true.append(float(post[names.index(self.p.truth)]))

    def _correct(self, recognised: list[str]) -> list[int]:
        hits = [int(r == self.p.truth) for r in recognised]
        return hits + [0] * (self.p.max_plays - len(hits))

    def server_params(self, params: dict[str, Any]) -> None:
        """Keep the server's parameters (for the opponents' dynamics)."""
        self.params = ServerParams(**split_params(params)[0])

    def report(self, ctx: ThinkContext) -> None:
        """Report the metrics (see the module docstring)."""
        ctx.metric("set_plays", len(self.plays))
        ctx.metric("set_play_times", [p.meta["time"] for p in self.plays])
        ctx.metric("recognised", self.recognised)
        ctx.metric("posterior", self.posterior)
        ctx.metric("paces", self.paces)
        if self.p.truth is None:
            return
        ctx.metric("posterior_true", self.posterior_true)
        for suffix, recognised in (("", self.recognised), ("_fitted", self.recognised_fitted),
                                   ("_full_pace", self.recognised_full),
                                   ("_still", self.recognised_still),
                                   ("_blind", self.recognised_blind)):
            correct = self._correct(recognised)
            ctx.metric(f"correct{suffix}", correct)
            for k in self.p.report_at:
                ctx.metric(f"correct{suffix}_at_{k}", correct[k - 1] if k <= len(correct) else 0)

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        seen = [msg for msg in self.sensed(sensation) if msg.get("type") == "see_global"]
        before = len(self.plays)
        for msg in seen:  # after the referee's messages of the same cycle
            self._see(msg)
        if not self.eye_sent:
            ctx.act("(eye on)")
            self.eye_sent = True
            self.report(ctx)
        elif len(self.plays) > before:
            self.report(ctx)
