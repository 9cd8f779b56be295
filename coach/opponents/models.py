"""Probabilistic movement models of how opponents move in a set play (study S3).

After Riley and Veloso's opponent models for set plays: each model says
where every defending opponent heads while the ball travels, and turns that
into a probability distribution over the opponent's position ``delta``
cycles after the set play is taken.

What every model promises (:meth:`MovementModel.predict`):

* **A target per cycle.**  The model names, for each opponent and each cycle
  ``1..delta``, the point the opponent runs toward (:meth:`MovementModel.targets`).
* **Momentum.**  An opponent moving when the set play is taken (its
  ``SetPlay.velocity``) keeps moving for the cycle before it reacts and then
  coasts (:meth:`~coach.opponents.reach.PlayerDynamics.carry`); the pursuit
  below starts from where that carries it, and so does the reachable disk.
* **Physics.**  The predicted point is the opponent's pursuit of that target,
  cycle by cycle, with the per-cycle distances of a full-power run of its
  :class:`~coach.opponents.reach.PlayerDynamics` (from the server's
  parameters, never a hard-coded speed) scaled by the model's ``pace``
  (1 by default; :func:`~coach.opponents.recognition.fit_pace` fits it to a
  team); it stops on reaching the target.  So the predicted point is always
  within the opponent's reach.
* **Uncertainty that grows with time.**  The distribution is an isotropic
  Gaussian around the predicted point with standard deviation
  ``sqrt(sigma0**2 + (growth * reach)**2)``, where ``reach`` is how far the
  opponent could run in ``delta`` cycles: the longer the set play, the less
  sure the model.
* **Only reachable points.**  The Gaussian is truncated to the disk of
  radius ``reach + slack`` around the start (``slack`` allows for the
  server's movement noise) and renormalised exactly (the mass of an offset
  disk under a Gaussian is a non-central chi-square CDF).
* **Someone goes for the ball.**  In the likelihood each opponent follows the
  model with probability ``1 - chaser`` and runs at the ball at full pace
  with probability ``chaser`` (default 0; the game coach of study S3 uses
  0.1): real teams send their player first to the ball, whatever the others do.
* **Never impossible.**  A small outlier mass ``outlier`` spread uniformly
  over ``outlier_area`` (the pitch with its margins) is mixed in, the same
  for every model, so one odd observation lowers a model's likelihood but
  never makes it zero; a point no model can reach carries no evidence.

The five models: :class:`Hold` (stays put), :class:`ChaseBall` (runs at
the ball where it is each cycle), :class:`FallBack` (runs toward its goal,
stopping ``stop_distance`` from it), :class:`MarkNearest` (shadows the
attacker nearest at the start, on the goal side), :class:`ReturnToFormation`
(runs to its formation position, which may shift with the ball).
"""

from __future__ import annotations

import copy
import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.stats import ncx2

from coach.opponents.setplay import GOAL_X, HALF_WIDTH, SetPlay

#: The pitch with its 5 m margins, m^2 (the outlier component's support).
OUTLIER_AREA = (2 * GOAL_X + 10.0) * (2 * HALF_WIDTH + 10.0)


@dataclass(frozen=True, eq=False)
class PositionDistribution:
    """Independent distributions of each opponent's position after ``delta`` cycles.

    Opponent ``i``: a Gaussian with mean ``mean[i]`` and standard deviation
    ``sigma[i]`` (both axes), truncated to the disk of radius ``radius[i]``
    around ``centre[i]`` (its start), mixed with ``outlier`` of uniform mass
    over ``outlier_area``.
    """

    mean: np.ndarray
    sigma: np.ndarray
    centre: np.ndarray
    radius: np.ndarray
    outlier: float
    outlier_area: float

    def _log_mass(self) -> np.ndarray:
        """log of the Gaussian's mass inside each disk."""
        nc = np.sum((self.mean - self.centre) ** 2, axis=1) / self.sigma**2
        x = (self.radius / self.sigma) ** 2
        return np.maximum(ncx2.logcdf(x, 2, nc), -745.0)

    def logpdf(self, points: Any) -> np.ndarray:
        """(n,) the log density of each opponent's observed position ``points[i]``."""
        pts = np.asarray(points, dtype=float)
        d2 = np.sum((pts - self.mean) ** 2, axis=1)
        log_gauss = -d2 / (2 * self.sigma**2) - np.log(2 * math.pi * self.sigma**2)
        inside = np.sum((pts - self.centre) ** 2, axis=1) <= self.radius**2
        log_trunc = np.where(inside, log_gauss - self._log_mass(), -np.inf)
        if self.outlier <= 0.0:
            return log_trunc
        log_floor = math.log(self.outlier) - math.log(self.outlier_area)
        return np.logaddexp(math.log1p(-self.outlier) + log_trunc, log_floor)

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        """(n, 2) one draw of every opponent's position from the truncated Gaussians.

        The outlier component is not sampled: it models what the model does
        not explain, not what the opponents do.
        """
        out = np.empty_like(self.mean)
        todo = np.arange(len(self.mean))
        for _ in range(1000):
            draw = self.mean[todo] + rng.standard_normal((len(todo), 2)) * self.sigma[todo, None]
            ok = np.sum((draw - self.centre[todo]) ** 2, axis=1) <= self.radius[todo] ** 2
            out[todo[ok]] = draw[ok]
            todo = todo[~ok]
            if todo.size == 0:
                return out
        raise RuntimeError("truncated Gaussian: rejection sampling did not finish")


def pursue(start: np.ndarray, targets: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """Where each player is after running at each cycle's target with the given step lengths.

    ``start`` (n, 2); ``targets`` (delta, n, 2), the target during cycle
    ``k + 1``; ``steps`` (n, delta), the farthest each can move in each
    cycle.  A player moves straight toward its current target by its step,
    or onto the target if that is nearer.
    """
    pos = start.copy()
    for k in range(targets.shape[0]):
        gap = targets[k] - pos
        dist = np.hypot(gap[:, 0], gap[:, 1])
        move = np.minimum(steps[:, k], dist)
        pos += gap * (move / np.maximum(dist, 1e-12))[:, None]
    return pos


class MovementModel(ABC):
    """A movement model: a target per opponent and cycle, and how sure it is.

    ``sigma0`` (m) is the spread at ``delta = 0``; ``growth`` the part of
    the reach distance added to it (see the module docstring); ``pace`` in
    (0, 1] scales the per-cycle distances of the pursuit (1: full power; a
    team that jogs, turns first or is tired runs at a lower pace, and the
    reachable disk stays the full-power one); ``slack`` (m)
    widens the reachable disk for the server's movement noise; ``outlier``
    and ``outlier_area`` define the mixture's uniform floor; ``chaser`` is the
    probability that an opponent goes for the ball instead of following the
    model (see :meth:`log_likelihood`).
    """

    name: str = "model"

    def __init__(self, *, sigma0: float = 0.5, growth: float = 0.1, pace: float = 1.0,
                 slack: float = 1.0, outlier: float = 0.01, outlier_area: float = OUTLIER_AREA,
                 chaser: float = 0.0) -> None:
        if (sigma0 <= 0 or growth < 0 or not 0 < pace <= 1 or slack < 0 or not 0 <= outlier < 1
                or outlier_area <= 0 or not 0 <= chaser < 1):
            raise ValueError(f"{self.name}: sigma0 > 0, growth >= 0, 0 < pace <= 1, slack >= 0, "
                             "0 <= outlier < 1, outlier_area > 0 and 0 <= chaser < 1 are required")
        self.sigma0, self.growth, self.pace, self.slack = sigma0, growth, pace, slack
        self.outlier, self.outlier_area, self.chaser = outlier, outlier_area, chaser

    @abstractmethod
    def targets(self, play: SetPlay) -> np.ndarray:
        """(delta, n, 2): the point each opponent runs toward during each cycle."""

    def predict_mean(self, play: SetPlay) -> np.ndarray:
        """(n, 2) the predicted positions after ``play.delta`` cycles (within reach): the
        pursuit from where each opponent's motion at the start carries it (``play.carried()``)."""
        return pursue(play.carried(), self.targets(play), self.pace * play.steps())

    def predict(self, play: SetPlay) -> PositionDistribution:
        """The distribution of every opponent's position after ``play.delta`` cycles."""
        reach = play.reach()
        sigma = np.sqrt(self.sigma0**2 + (self.growth * reach) ** 2)
        return PositionDistribution(self.predict_mean(play), sigma, play.carried(),
                                    reach + self.slack, self.outlier, self.outlier_area)

    def log_likelihood(self, play: SetPlay) -> float:
        """log P(observed positions | this model), opponents independent (naive Bayes).

        Each opponent follows the model, or with probability ``chaser`` goes for
        the ball at full pace instead (:class:`ChaseBall`'s distribution).
        """
        if play.observed is None:
            raise ValueError(f"{self.name}: the set play has no observed positions")
        logp = self.predict(play).logpdf(play.observed)
        if self.chaser > 0:
            chase = ChaseBall(sigma0=self.sigma0, slack=self.slack, outlier=self.outlier,
                              outlier_area=self.outlier_area, chaser=0.0)
            chasing = play.memo(("chaser", self.sigma0, self.slack, self.outlier,
                                 self.outlier_area),  # the same for every model and pace
                                lambda: chase.predict(play).logpdf(play.observed))
            logp = np.logaddexp(math.log1p(-self.chaser) + logp, math.log(self.chaser) + chasing)
        return float(logp.sum())

    def with_pace(self, pace: float) -> MovementModel:
        """A copy of this model running at ``pace`` (0 < pace <= 1)."""
        if not 0 < pace <= 1:
            raise ValueError(f"{self.name}: pace must be in (0, 1], got {pace}")
        model = copy.copy(self)
        model.pace = pace
        return model

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


def _fixed(play: SetPlay, points: np.ndarray) -> np.ndarray:
    return np.broadcast_to(points, (play.delta, *points.shape))


class Hold(MovementModel):
    """Every opponent stays where it stood when the set play was taken (or where its
    momentum then carries it)."""

    name = "hold"

    def targets(self, play: SetPlay) -> np.ndarray:
        return _fixed(play, play.carried())


class ChaseBall(MovementModel):
    """Every opponent runs at the ball, aiming each cycle at where the ball is then.

    The pursuit is less predictable than standing, so its default ``growth``
    is larger.
    """

    name = "chase_ball"

    def __init__(self, **kwargs: Any) -> None:
        kwargs.setdefault("growth", 0.15)
        super().__init__(**kwargs)

    def targets(self, play: SetPlay) -> np.ndarray:
        ball = play.ball[1:]
        return np.broadcast_to(ball[:, None, :], (play.delta, play.n_opponents, 2))


class FallBack(MovementModel):
    """Every opponent runs straight toward the goal it defends, stopping ``stop_distance`` from it.

    An opponent already nearer than ``stop_distance`` holds.
    """

    name = "fall_back"

    def __init__(self, stop_distance: float = 16.5, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        if stop_distance < 0:
            raise ValueError(f"fall_back: stop_distance must be >= 0, got {stop_distance}")
        self.stop_distance = stop_distance

    def targets(self, play: SetPlay) -> np.ndarray:
        away = play.carried() - play.goal
        dist = np.hypot(away[:, 0], away[:, 1])
        keep = np.minimum(dist, self.stop_distance) / np.maximum(dist, 1e-12)
        return _fixed(play, play.goal + away * keep[:, None])


class MarkNearest(MovementModel):
    """Every opponent shadows the attacker nearest to it.

    It aims at the point ``distance`` metres from that attacker toward the
    defended goal, following the attacker's path cycle by cycle.  Several
    opponents may mark the same attacker.  Without attackers it holds, and so
    does an opponent whose nearest attacker is more than ``within`` metres away
    (``None``: no limit) -- a defender marks in its own zone.

    Which attacker: without ``play.seen``, the one nearest at the start, marked
    throughout.  With it (what each opponent could know, from its views), each
    cycle the nearest to where the opponent then is among the attackers it knows
    of, as a player re-deciding every cycle from its memory does; one that knows
    of none within ``within`` stands.
    """

    name = "mark_nearest"

    def __init__(self, distance: float = 1.5, within: float | None = None, **kwargs: Any
                 ) -> None:
        super().__init__(**kwargs)
        if within is not None and within <= 0:
            raise ValueError(f"mark_nearest: within must be > 0 or None, got {within}")
        self.distance, self.within = distance, within

    def _goal_side(self, play: SetPlay, attackers: np.ndarray) -> np.ndarray:
        """The points ``distance`` m from ``attackers`` (..., 2) toward the defended goal."""
        toward = play.goal - attackers
        norm = np.maximum(np.linalg.norm(toward, axis=-1, keepdims=True), 1e-12)
        return attackers + toward / norm * np.minimum(self.distance, norm)

    def targets(self, play: SetPlay) -> np.ndarray:
        if play.attackers.shape[0] == 0:
            return _fixed(play, play.carried())
        if play.seen is not None:
            return self._pursuit_by_view(play)[1]
        d = np.linalg.norm(play.opponents[:, None, :] - play.attackers[None, :, :], axis=2)
        nearest = np.argmin(d, axis=1)
        targets = self._goal_side(play, play.attacker_path[1:, nearest])  # (delta, n, 2)
        if self.within is not None:
            far = d[np.arange(len(nearest)), nearest] > self.within
            targets[:, far] = play.carried()[far]
        return targets

    def predict_mean(self, play: SetPlay) -> np.ndarray:
        if play.seen is None or play.attackers.shape[0] == 0:
            return super().predict_mean(play)
        return self._pursuit_by_view(play)[0]

    def _pursuit_by_view(self, play: SetPlay) -> tuple[np.ndarray, np.ndarray]:
        """The pursuit re-deciding its target each cycle among the attackers each opponent
        knows of: (n, 2) the end positions and (delta, n, 2) the targets used."""
        assert play.seen is not None
        pos, steps = play.carried().copy(), self.pace * play.steps()
        limit = np.inf if self.within is None else self.within
        rows = np.arange(play.n_opponents)
        targets = np.empty((play.delta, play.n_opponents, 2))
        for k in range(play.delta):
            known = play.attacker_path[k]  # where the attackers are as the cycle is decided
            d = np.linalg.norm(pos[:, None, :] - known[None, :, :], axis=2)
            d[~play.seen[k]] = np.inf
            nearest = np.argmin(d, axis=1)
            gap = d[rows, nearest]
            marking = np.isfinite(gap) & (gap <= limit)  # inf: knows of nobody
            targets[k] = np.where(marking[:, None], self._goal_side(play, known[nearest]), pos)
            pos = pursue(pos, targets[k:k + 1], steps[:, k:k + 1])
        return pos, targets


class ReturnToFormation(MovementModel):
    """Every opponent runs to its formation position, which follows the ball.

    ``home`` (r, 2) are the formation's positions by role (opponent ``i``
    has home ``home[play.roles[i]]``), e.g. learned from logs by
    :mod:`coach.opponents.formation`.
    The position during cycle ``k`` is ``home + attraction * (ball_k - home)``
    per axis (``attraction = 0``: a fixed formation).
    """

    name = "return_to_formation"

    def __init__(self, home: Sequence[Sequence[float]] | np.ndarray,
                 attraction: tuple[float, float] = (0.0, 0.0), **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.home = np.asarray(home, dtype=float)
        if self.home.ndim != 2 or self.home.shape[1] != 2:
            raise ValueError(f"return_to_formation: home must be (n, 2), got {self.home.shape}")
        self.attraction = np.asarray(attraction, dtype=float).reshape(2)

    def targets(self, play: SetPlay) -> np.ndarray:
        if play.roles.max() >= self.home.shape[0]:
            raise ValueError(f"return_to_formation: role {play.roles.max()} of the set play is "
                             f"not among the formation's {self.home.shape[0]} roles")
        home = self.home[play.roles][None]
        return home + self.attraction * (play.ball[1:, None, :] - home)

    def __repr__(self) -> str:
        return f"ReturnToFormation(home={self.home.shape[0]} positions)"


def standard_models(home: np.ndarray | Sequence[Sequence[float]], *,
                    mark_within: float | None = None, **common: Any) -> list[MovementModel]:
    """The five models with their defaults; ``home`` is the formation for the last one,
    ``mark_within`` :class:`MarkNearest`'s ``within``; ``common`` are parameters given to
    all five (e.g. ``chaser=0.1``)."""
    return [Hold(**common), ChaseBall(**common), FallBack(**common),
            MarkNearest(within=mark_within, **common), ReturnToFormation(home, **common)]
