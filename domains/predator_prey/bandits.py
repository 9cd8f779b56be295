"""Two online learners over a few options: Exp3 (bandit feedback) and Hedge (full feedback).

Both are the textbook algorithms -- Exp3 of Auer, Cesa-Bianchi, Freund and
Schapire (2002), and Hedge / multiplicative weights of Freund and Schapire
(1997) -- over rewards in ``[0, 1]``.  Weights are kept as log-weights so
long runs cannot overflow.  They draw no randomness of their own: callers
pass a uniform number from their own seeded generator.
"""

from __future__ import annotations

import math
from collections.abc import Sequence


def _softmax(logw: Sequence[float]) -> list[float]:
    top = max(logw)
    w = [math.exp(x - top) for x in logw]
    total = sum(w)
    return [x / total for x in w]


def _pick(probs: Sequence[float], u: float) -> int:
    acc = 0.0
    for i, p in enumerate(probs):
        acc += p
        if u < acc:
            return i
    return len(probs) - 1


class _Weights:
    """Log-weights over ``n_arms`` options, uniform or from a ``prior`` (positive weights)."""

    def __init__(self, n_arms: int, prior: Sequence[float] | None) -> None:
        self.n = n_arms
        self.logw = [math.log(p) for p in prior] if prior else [0.0] * n_arms
        if len(self.logw) != n_arms:
            raise ValueError(f"{type(self).__name__} prior needs {n_arms} weights, "
                             f"got {len(self.logw)}")

    def probabilities(self) -> list[float]:
        """The current distribution over arms."""
        return _softmax(self.logw)

    def draw(self, u: float) -> int:
        """The arm that the uniform number ``u`` in ``[0, 1)`` selects."""
        return _pick(self.probabilities(), u)


class Exp3(_Weights):
    """Exp3 with exploration rate ``gamma``: ``draw``, then ``update`` the drawn arm's reward."""

    def __init__(self, n_arms: int, gamma: float = 0.1,
                 prior: Sequence[float] | None = None) -> None:
        if n_arms < 1 or not 0 < gamma <= 1:
            raise ValueError(f"Exp3 needs n_arms >= 1 and 0 < gamma <= 1, got {n_arms}, {gamma}")
        super().__init__(n_arms, prior)
        self.gamma = gamma

    def probabilities(self) -> list[float]:
        """The current distribution over arms (weights mixed with uniform exploration)."""
        g = self.gamma
        return [(1 - g) * p + g / self.n for p in _softmax(self.logw)]

    def update(self, arm: int, reward: float) -> None:
        """Credit ``reward`` (clipped to ``[0, 1]``) to ``arm``, importance-weighted."""
        r = min(1.0, max(0.0, reward))
        p = self.probabilities()[arm]
        self.logw[arm] += self.gamma * (r / p) / self.n


class Hedge(_Weights):
    """Multiplicative weights with learning rate ``eta``: every arm's reward each round."""

    def __init__(self, n_arms: int, eta: float = 0.5,
                 prior: Sequence[float] | None = None) -> None:
        if n_arms < 1 or eta <= 0:
            raise ValueError(f"Hedge needs n_arms >= 1 and eta > 0, got {n_arms}, {eta}")
        super().__init__(n_arms, prior)
        self.eta = eta

    def update(self, rewards: Sequence[float]) -> None:
        """Multiply each arm's weight by ``exp(eta * reward)`` (rewards clipped to [0, 1])."""
        if len(rewards) != self.n:
            raise ValueError(f"Hedge.update needs {self.n} rewards, got {len(rewards)}")
        for i, r in enumerate(rewards):
            self.logw[i] += self.eta * min(1.0, max(0.0, r))
