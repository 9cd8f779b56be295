"""``SetPlayRecogniser``: recognising the opponents' set-play model from what an online coach sees.

It is fed each ``see_global`` with the play mode the referee last announced,
keeps one row per view (every player's position, velocity and face
direction, the ball), and watches every set play its own side takes
(kick-ins, corners, goal and free kicks; not kick-offs): the opponents'
positions when the set play is taken (the last row before ``play_on``), the
ball's path and our players' paths over the next ``delta`` rows, and where
the opponents are then -- the observation of
:func:`coach.opponents.setplay.observed_set_play`, as
:func:`~coach.opponents.setplay.set_plays_from_log` reads it from a log (a
set play cut short by a new stoppage is skipped).  Only players on the pitch
from the kick to the observation count, and the opponents' goalie is left
out: in every team it follows its goalie code, not the team's set-play
movement.

After each observed set play it recognises the model over the standard
models (:func:`~coach.opponents.models.standard_models`, or those named in
``models``; the formation for ``return_to_formation`` being the opponents'
mean positions in ``play_on`` so far).  Players turn before they run, so a
model's pace is unknown: the posterior treats it as a nuisance parameter
with a uniform prior over :data:`~coach.opponents.recognition.PACES` and
sums it out (each model's likelihood of the set plays so far is its mean
over the paces; ``hold`` does not depend on it).  The models start each
opponent from where its motion at the kick carries it (``SetPlay.velocity``,
from ``see_global``) and let each defender go for the ball with probability
``chaser`` (default 0.1: teams send their player first to the ball), and
``mark_nearest`` marks only an attacker within ``mark_within`` (30 m) of the
defender, and (``mark_seen``) only one the defender can know of: one that
was in its view cone (``view_angle``, from the body and neck directions in
``see_global``) in the last ``view_memory`` cycles
(:func:`~coach.opponents.setplay.view_seen`), re-deciding every cycle.

With ``compare`` it also recognises, for comparison: each model at its
maximum-likelihood pace (:func:`~coach.opponents.recognition.fit_pace`'s
choice, ``recognised_fitted``), at full pace (``recognised_full``), pace
summed out with the models as the first S3 run had them -- no momentum, no
chaser, no marking zone (``recognised_still``) -- and pace summed out with
every attacker known to every defender, as the third S3 run had it
(``recognised_blind``).  The first ``max_plays`` set plays count.
"""

from __future__ import annotations

import warnings
from dataclasses import replace
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator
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
from domains.soccer.params import ServerParams

MODEL_NAMES = ("hold", "chase_ball", "fall_back", "mark_nearest", "return_to_formation")


class RecognitionSettings(BaseModel):
    """How the recogniser observes and which models it weighs (see the module docstring)."""

    model_config = ConfigDict(extra="forbid")
    delta: int = Field(10, ge=1, le=100, description="cycles from the kick to the observation")
    max_plays: int = Field(10, ge=1, le=200, description="set plays that count")
    models: list[str] = Field(list(MODEL_NAMES), min_length=1,
                              description="the models weighed, of the five standard ones")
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

    @field_validator("models")
    @classmethod
    def _known(cls, models: list[str]) -> list[str]:
        bad = [m for m in models if m not in MODEL_NAMES]
        if bad or len(set(models)) != len(models):
            raise ValueError(f"models must be distinct names of {', '.join(MODEL_NAMES)}; "
                             f"got {models}")
        return models


class SetPlayRecogniser:
    """Watches our set plays in ``see_global`` and recognises the opponents' movement model.

    ``team`` is our team's name; the caller sets ``side`` (ours, "l"/"r") once
    the server tells it and ``params`` to the server's parameters.
    """

    def __init__(self, settings: RecognitionSettings, team: str, *, compare: bool = False) -> None:
        self.s, self.team, self.compare = settings, team, compare
        self.side = "l"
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
        self.posterior: dict[str, float] = {}  # the last, rounded to 6 places
        self.probabilities: list[dict[str, float]] = []  # the posterior after each set play
        self.paces: dict[str, float] = {}

    @property
    def defending(self) -> str:
        return "r" if self.side == "l" else "l"

    @property
    def current(self) -> str:
        """The MAP model now: the first model before any set play is observed."""
        return self.recognised[-1] if self.recognised else self.s.models[0]

    def see(self, msg: dict[str, Any], play_mode: str) -> bool:
        """Take one ``see_global`` (parsed) seen in ``play_mode``; True if it completed the
        observation of a set play (and the recognition was updated)."""
        pos = np.full((22, 2), np.nan)
        vel = np.zeros((22, 2))
        face = np.full(22, np.nan)
        ball = np.zeros(2)
        ours = 0 if self.side == "l" else 11
        for obj in msg["objects"]:
            if obj["name"] == "b":
                ball[:] = obj["x"], obj["y"]
            elif obj["name"] == "p":
                mine = obj["team"] == self.team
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
        self.modes.append(play_mode)
        self.times.append(int(msg["time"]))
        return self._advance()

    def _advance(self) -> bool:
        """Start, drop or complete the pending set plays at the newest row."""
        j = len(self.modes) - 1
        ours = {f"{m}_{self.side}" for m in SET_PLAY_MODES if m != "kick_off"}
        if j >= 1 and self.modes[j - 1] in ours and self.modes[j] == "play_on":
            self.pending.append(j - 1)
        still, observed = [], False
        for k in self.pending:
            if self.modes[j] != "play_on":
                continue  # cut short by a new stoppage
            if j - k < self.s.delta:
                still.append(k)
            elif len(self.plays) < self.s.max_plays:
                observed |= self._observe(k)
        self.pending = still
        return observed

    def _observe(self, k: int) -> bool:
        delta = self.s.delta
        pos, ball = np.array(self.pos[k:k + delta + 1]), np.array(self.ball[k:])
        on = ~np.isnan(pos).any(axis=(0, 2))  # on the pitch from the kick to the observation
        theirs, mine = (0, 11) if self.defending == "l" else (11, 0)
        defenders = [i for i in range(11) if i != self.goalie and on[theirs + i]]
        attackers = [i for i in range(11) if on[mine + i]]
        if not defenders or not attackers:
            return False
        dyn = (PlayerDynamics.from_params(self.params),) * len(defenders)
        play = observed_set_play(pos, ball, 0, delta, self.defending, dyn, defenders,
                                 {"mode": self.modes[k], "time": self.times[k]},
                                 vel=np.array(self.vel[k:k + 1]), attackers=attackers)
        if self.s.mark_seen:
            first = max(0, k - self.s.view_memory + 1)
            rows = slice(first, k + delta + 1)
            play = replace(play, seen=view_seen(
                np.array(self.pos[rows]), np.array(self.face[rows]), k - first, delta,
                self.defending, defenders, attackers, memory=self.s.view_memory,
                view_angle=self.s.view_angle))
        self.plays.append(play)
        self._recognise()
        return True

    # ---- recognition ----------------------------------------------------------------------------
    def _home(self) -> np.ndarray:
        """The opponents' mean positions over the play_on rows so far (all rows if none)."""
        pos, modes = np.array(self.pos), np.array(self.modes)
        team = slice(0, 11) if self.defending == "l" else slice(11, 22)
        rows = pos[modes == "play_on"] if (modes == "play_on").any() else pos
        with warnings.catch_warnings():  # a player never on the pitch: NaN, then 0
            warnings.simplefilter("ignore", RuntimeWarning)
            return np.nan_to_num(np.nanmean(rows[:, team], axis=0))

    def _paced(self, plays: list[SetPlay], home: np.ndarray, *, first_run: bool = False
               ) -> tuple[list[str], np.ndarray]:
        """The models' names and ``ll[m, p]``: the summed log likelihood of ``plays`` under
        model m at pace p (:data:`PACES`); ``first_run``: the models without chaser and
        marking zone, as the first S3 run had them."""
        models = (standard_models(home) if first_run else
                  standard_models(home, chaser=self.s.chaser, mark_within=self.s.mark_within))
        models = [m for name in self.s.models for m in models if m.name == name]
        ll = np.array([[sum(m.with_pace(p).log_likelihood(play) for play in plays)
                        for p in PACES] for m in models])
        return [m.name for m in models], ll

    def _recognise(self) -> None:
        home = self._home()  # the same for every pass below
        names, ll = self._paced(self.plays, home)
        marginal = logsumexp(ll, axis=1) - np.log(len(PACES))  # the pace summed out
        post = np.exp(marginal - logsumexp(marginal))
        best = np.argmax(ll, axis=1)  # each model's maximum-likelihood pace (ties: full pace)
        self.recognised.append(names[int(np.argmax(marginal))])
        self.probabilities.append({n: float(v) for n, v in zip(names, post, strict=True)})
        self.posterior = {n: round(v, 6) for n, v in self.probabilities[-1].items()}
        self.paces = {n: PACES[int(b)] for n, b in zip(names, best, strict=True)}
        if not self.compare:
            return
        self.recognised_fitted.append(names[int(np.argmax(ll.max(axis=1)))])
        self.recognised_full.append(names[int(np.argmax(ll[:, 0]))])
        # the same, pace summed out, with the models of the first run (opponents standing at
        # the kick, nobody going for the ball, marking at any distance): for comparison
        still = [replace(play, velocity=None, seen=None) for play in self.plays]
        _, ll_still = self._paced(still, home, first_run=True)
        self.recognised_still.append(names[int(np.argmax(logsumexp(ll_still, axis=1)))])
        # and with every attacker known to every defender (the third run's models)
        blind = [replace(play, seen=None) for play in self.plays]
        _, ll_blind = self._paced(blind, home)
        self.recognised_blind.append(names[int(np.argmax(logsumexp(ll_blind, axis=1)))])
