"""Recognising which movement model the opponents follow, one observed set play at a time.

A naive-Bayes posterior over a library of movement models: each observed
set play multiplies each model's probability by the likelihood of where the
opponents were seen, the opponents taken as independent given the model
(:meth:`coach.opponents.models.MovementModel.log_likelihood`), and set
plays independent of each other.  Everything is kept in log space and
normalised with log-sum-exp, so hundreds of observations of eleven players
neither underflow nor overflow.

Ties: the recognised model (:attr:`ModelPosterior.recognised`) is the
maximum a posteriori model; models whose log posteriors are within
``tie_tolerance`` of the best are *tied* (:attr:`ModelPosterior.tied`), and
among them the one listed first in the library wins, so the answer is
deterministic and, before any observation under a uniform prior, is the
library's first model.  :attr:`ModelPosterior.decided` says whether the
MAP model is unique.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.special import logsumexp

from coach.opponents.models import MovementModel
from coach.opponents.setplay import SetPlay


@dataclass(frozen=True)
class Update:
    """What one observed set play did: each model's log likelihood and the posterior after it."""

    log_likelihood: np.ndarray
    posterior: np.ndarray
    recognised: str


class ModelPosterior:
    """A posterior over ``models`` (distinct names), from ``prior`` (uniform if not given).

    ``prior`` maps model names to positive weights (normalised here); a
    model the prior leaves out or gives 0 can never be recognised.
    """

    def __init__(self, models: Sequence[MovementModel], prior: Mapping[str, float] | None = None,
                 *, tie_tolerance: float = 1e-9) -> None:
        if not models:
            raise ValueError("model posterior: no models")
        names = [m.name for m in models]
        if len(set(names)) != len(names):
            raise ValueError(f"model posterior: model names must be distinct, got {names}")
        self.models = list(models)
        self.names = tuple(names)
        if prior is None:
            weights = np.ones(len(models))
        else:
            unknown = set(prior) - set(names)
            if unknown:
                raise ValueError(f"model posterior: prior names unknown models {sorted(unknown)}")
            weights = np.array([float(prior.get(n, 0.0)) for n in names])
            if (weights < 0).any() or not np.isfinite(weights).all() or weights.sum() <= 0:
                raise ValueError("model posterior: prior weights must be finite, >= 0 and not "
                                 "all 0")
        with np.errstate(divide="ignore"):
            self.log_prior = np.log(weights / weights.sum())
        self.tie_tolerance = tie_tolerance
        self._log_joint = self.log_prior.copy()
        self.observations = 0

    @property
    def log_posterior(self) -> np.ndarray:
        """log P(model | set plays so far), normalised."""
        return self._log_joint - logsumexp(self._log_joint)

    @property
    def posterior(self) -> dict[str, float]:
        """P(model | set plays so far), by model name."""
        return dict(zip(self.names, np.exp(self.log_posterior).tolist(), strict=True))

    @property
    def tied(self) -> tuple[str, ...]:
        """The models within ``tie_tolerance`` (in log posterior) of the best, in library order."""
        lp = self._log_joint
        best = lp.max()
        return tuple(n for n, v in zip(self.names, lp, strict=True)
                     if v >= best - self.tie_tolerance and v > -math.inf)

    @property
    def recognised(self) -> str:
        """The MAP model's name; among tied models, the first in the library."""
        return self.tied[0]

    @property
    def decided(self) -> bool:
        """Whether the MAP model is unique (no tie)."""
        return len(self.tied) == 1

    def update(self, play: SetPlay) -> Update:
        """Add one observed set play; returns the models' log likelihoods and the new posterior."""
        ll = np.array([m.log_likelihood(play) for m in self.models])
        # Every model carries the same uniform floor, so -inf only comes from a model with no
        # outlier mass; a set play impossible under all models carries no evidence.
        if np.isneginf(ll).all():
            ll = np.zeros_like(ll)
        self._log_joint = self._log_joint + ll
        self.observations += 1
        return Update(ll, np.exp(self.log_posterior), self.recognised)

    def update_all(self, plays: Iterable[SetPlay]) -> list[Update]:
        """Add several set plays in order; one :class:`Update` each."""
        return [self.update(p) for p in plays]

    def reset(self) -> None:
        """Forget every observation (back to the prior)."""
        self._log_joint = self.log_prior.copy()
        self.observations = 0


def recognise(models: Sequence[MovementModel], plays: Iterable[SetPlay],
              prior: Mapping[str, float] | None = None) -> ModelPosterior:
    """The posterior after observing ``plays``, from ``prior``."""
    post = ModelPosterior(models, prior)
    post.update_all(plays)
    return post


#: the paces :func:`fit_pace` tries by default, full pace first
PACES = (1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2)


def fit_pace(model: MovementModel, plays: Sequence[SetPlay], paces: Sequence[float] = PACES
             ) -> MovementModel:
    """``model`` at the pace of ``paces`` that best explains ``plays`` (maximum likelihood).

    Real teams rarely run at full power from the first cycle of a set play
    (they turn first, react late, save stamina); fitting each model's pace
    on a team's observed set plays before recognition gives every model its
    best shot.  Ties go to the first pace listed (full pace, by default).
    """
    if not plays:
        raise ValueError("fit_pace: no set plays to fit on")
    models = [model.with_pace(p) for p in paces]
    scores = [sum(m.log_likelihood(play) for play in plays) for m in models]
    return models[int(np.argmax(scores))]
