"""Synthetic set plays of known truth, and the recognition learning curve measured on them.

:func:`random_set_play` draws a set-play situation in the attacking third
(the opponents defend the right-hand goal): a formation of opponents
displaced from their home positions, attackers near the ball, and a pass
from the set-play spot with the server's ball physics.  Opponents then move
by a *true* model in one of two ways:

* ``"sample"`` -- a draw from the model's own distribution
  (:meth:`~coach.opponents.models.MovementModel.predict`): the models are
  exactly right;
* ``"simulate"`` -- a cycle-by-cycle run of the model's behaviour that the
  model only approximates: each opponent reacts after 0..``max_reaction``
  cycles, dashes at a random fraction of full power, and its velocity gets
  the server's movement noise (``player_rand``).

:func:`recognition_curve` measures, over seeds, how often the naive-Bayes
posterior recognises the true model after 0, 1, 2, ... observed set plays.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from scipy.stats import binomtest

from coach.opponents.models import MovementModel, standard_models
from coach.opponents.reach import ball_path, kick_velocity
from coach.opponents.recognition import ModelPosterior
from coach.opponents.setplay import GOAL_X, HALF_WIDTH, SetPlay
from domains.soccer.params import ServerParams
from domains.soccer.teams.formation import KICK_OFF_442

Generator = Literal["sample", "simulate"]

#: A 4-4-2 defending the right-hand goal: the kick-off formation, mirrored as the server does.
DEFENDING_442 = -np.array(KICK_OFF_442)
RIGHT_GOAL = np.array([GOAL_X, 0.0])
#: The hard setting of the README's learning curve: only the 3 opponents nearest the ball are
#: observed, 5..15 cycles after the kick, each deviates to another model with probability 0.3,
#: and the coach sees positions with 0.5 m of noise.
HARD_SETTING: dict[str, Any] = {"n_observed": 3, "delta": (5, 15), "deviation": 0.3, "noise": 0.5}


def random_set_play(rng: np.random.Generator, *, home: np.ndarray = DEFENDING_442,
                    n_attackers: int = 5, delta: tuple[int, int] = (10, 30),
                    displacement: float = 6.0, n_observed: int | None = None,
                    params: ServerParams | None = None) -> SetPlay:
    """A set-play situation without observations (see the module docstring).

    The ball starts in the attacking third and is passed toward one of
    ``n_attackers`` attackers (offset by up to 3 m) to arrive in ``delta``
    cycles (drawn in the given range); opponents stand at ``home`` displaced
    by a Gaussian of ``displacement`` metres (kept on the pitch), attackers
    uniformly within 15 m of the ball.  With ``n_observed`` only that many
    opponents, the nearest to the ball, are in the set play (their
    ``roles`` say which rows of ``home`` they are).
    """
    p = params if params is not None else ServerParams()
    d = int(rng.integers(delta[0], delta[1] + 1))
    spot = np.array([rng.uniform(15.0, 42.0), rng.uniform(-30.0, 30.0)])
    attackers = spot + rng.uniform(-15.0, 15.0, (n_attackers, 2))
    attackers = np.clip(attackers, [-GOAL_X + 1, 1 - HALF_WIDTH], [GOAL_X - 1, HALF_WIDTH - 1])
    receiver = attackers[rng.integers(n_attackers)] + rng.uniform(-3.0, 3.0, 2)
    ball = ball_path(spot, kick_velocity(spot, receiver, d, p), d, p)
    start = home + rng.normal(0.0, displacement, home.shape)
    start = np.clip(start, [-GOAL_X, -HALF_WIDTH], [GOAL_X, HALF_WIDTH])
    roles = np.arange(len(home))
    if n_observed is not None:
        roles = np.sort(np.argsort(np.linalg.norm(start - spot, axis=1), kind="stable")[:n_observed])
    return SetPlay(opponents=start[roles], attackers=attackers, ball=ball, goal=RIGHT_GOAL,
                   roles=roles)


def simulate_behaviour(targets: np.ndarray, play: SetPlay, rng: np.random.Generator, *,
                       max_reaction: int = 2, power: tuple[float, float] = (0.7, 1.0),
                       params: ServerParams | None = None) -> np.ndarray:
    """(delta + 1, n, 2) the paths of opponents running at ``targets`` (delta, n, 2).

    Row 0 is the start, row ``k`` the positions after ``k`` cycles.
    Each opponent waits 0..``max_reaction`` cycles, then each cycle
    accelerates toward its target at a fraction of full power drawn from
    ``power`` (never overshooting), its speed capped, gets the server's
    velocity noise (``player_rand``) and decays -- the server's update
    rather than the model's idealised pursuit.
    """
    p = params if params is not None else ServerParams()
    n = play.n_opponents
    accel = np.array([dyn.accel for dyn in play.dynamics]) * rng.uniform(*power, n)
    speed_max = np.array([dyn.speed_max for dyn in play.dynamics])
    decay = np.array([dyn.decay for dyn in play.dynamics])
    react = rng.integers(0, max_reaction + 1, n)
    pos, vel = play.opponents.copy(), np.zeros((n, 2))
    path = np.empty((play.delta + 1, n, 2))
    path[0] = pos
    for k in range(play.delta):
        gap = targets[k] - pos
        dist = np.hypot(gap[:, 0], gap[:, 1])
        # accelerate toward the target, but not past it (a player brakes on arrival)
        want = np.clip(dist - np.sum(gap * vel, axis=1) / np.maximum(dist, 1e-12), 0.0, None)
        a = np.where(k >= react, np.minimum(accel, want), 0.0)
        vel = vel + gap / np.maximum(dist, 1e-12)[:, None] * a[:, None]
        speed = np.hypot(vel[:, 0], vel[:, 1])
        vel *= np.minimum(1.0, speed_max / np.maximum(speed, 1e-12))[:, None]
        noise = rng.uniform(0.0, p.player_rand * np.hypot(vel[:, 0], vel[:, 1]))
        angle = rng.uniform(-np.pi, np.pi, n)
        vel = vel + noise[:, None] * np.column_stack([np.cos(angle), np.sin(angle)])
        pos = pos + vel
        path[k + 1] = pos
        vel *= decay[:, None]
    return path


def observe(model: MovementModel, play: SetPlay, rng: np.random.Generator,
            generator: Generator = "simulate", *, deviation: float = 0.0,
            others: Sequence[MovementModel] = (), noise: float = 0.0,
            params: ServerParams | None = None) -> SetPlay:
    """``play`` with the opponents' positions after ``play.delta`` cycles under ``model``.

    With ``deviation`` > 0 each opponent follows, with that probability, a
    model drawn uniformly from ``others`` instead (a team that mostly
    follows one model); ``noise`` (m) is the standard deviation of Gaussian
    noise on what the coach sees.
    """
    if generator not in ("sample", "simulate"):
        raise ValueError(f"unknown generator {generator!r} (sample, simulate)")
    n = play.n_opponents
    chosen = [model] * n
    if deviation > 0.0 and others:
        for i in np.flatnonzero(rng.random(n) < deviation):
            chosen[i] = others[int(rng.integers(len(others)))]
    used = {id(m): m for m in chosen}
    if generator == "sample":
        draws = {k: m.predict(play).sample(rng) for k, m in used.items()}
        pos = np.array([draws[id(m)][i] for i, m in enumerate(chosen)])
    else:
        targets = {k: m.targets(play) for k, m in used.items()}
        mixed = np.stack([targets[id(m)][:, i] for i, m in enumerate(chosen)], axis=1)
        pos = simulate_behaviour(mixed, play, rng, params=params)[-1]
    if noise > 0.0:
        pos = pos + rng.normal(0.0, noise, pos.shape)
    return play.with_observed(pos)


@dataclass
class RecognitionCurve:
    """Recognition accuracy after ``n = 0..max_plays`` observed set plays, per true model.

    ``correct[name][n]`` counts the seeds whose MAP model after ``n`` set
    plays is ``name`` when ``name`` is the truth, out of ``seeds``.
    """

    models: tuple[str, ...]
    seeds: int
    max_plays: int
    generator: str
    settings: dict[str, Any] = field(default_factory=dict)
    correct: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def plays(self) -> np.ndarray:
        return np.arange(self.max_plays + 1)

    def accuracy(self, name: str | None = None) -> np.ndarray:
        """Accuracy per ``n``, for the true model ``name`` or over all of them (``None``)."""
        if name is None:
            return sum(self.correct.values()) / (self.seeds * len(self.models))
        return self.correct[name] / self.seeds

    def interval(self, name: str | None = None, confidence: float = 0.95
                 ) -> tuple[np.ndarray, np.ndarray]:
        """Wilson score interval of :meth:`accuracy`, per ``n``."""
        k = self.correct[name] if name else sum(self.correct.values())
        trials = self.seeds if name else self.seeds * len(self.models)
        ci = [binomtest(int(c), trials).proportion_ci(confidence, "wilson") for c in k]
        return np.array([c.low for c in ci]), np.array([c.high for c in ci])

    def plays_to_reach(self, level: float, name: str | None = None) -> int | None:
        """The fewest set plays from which accuracy stays >= ``level``, or ``None``."""
        acc = self.accuracy(name)
        for n in range(len(acc)):
            if (acc[n:] >= level).all():
                return n
        return None

    def table(self) -> str:
        """A plain-text table: accuracy per true model and overall, per number of set plays."""
        head = ["n"] + list(self.models) + ["all"]
        rows = [" ".join(f"{h:>19}" if i else f"{h:>3}" for i, h in enumerate(head))]
        for n in self.plays:
            vals = [self.accuracy(m)[n] for m in self.models] + [self.accuracy()[n]]
            rows.append(f"{n:>3} " + " ".join(f"{v:>19.3f}" for v in vals))
        return "\n".join(rows)


def recognition_curve(true_models: Sequence[MovementModel] | None = None, *, seeds: int = 50,
                      max_plays: int = 8, generator: Generator = "simulate", root_seed: int = 0,
                      library: Callable[[], Sequence[MovementModel]] | None = None,
                      situation: Callable[[np.random.Generator], SetPlay] | None = None,
                      deviation: float = 0.0, noise: float = 0.0,
                      params: ServerParams | None = None, **situation_args: Any
                      ) -> RecognitionCurve:
    """Recognition accuracy against the number of observed set plays, over ``seeds``.

    For each true model (default: the five standard models on
    :data:`DEFENDING_442`) and each seed, ``max_plays`` situations are
    drawn (``situation(rng)``, default :func:`random_set_play` with
    ``situation_args``), the opponents move by the true model
    (``generator``, each opponent deviating to another true model with
    probability ``deviation``, seen with ``noise``; see :func:`observe`),
    and a posterior over ``library()`` (default: the same five models,
    uniform prior) is updated after each.  Seed ``s`` of true
    model ``j`` uses the stream spawned from ``root_seed`` at ``(j, s)``.
    """
    truth = list(true_models) if true_models is not None else standard_models(DEFENDING_442)
    make_library = library or (lambda: standard_models(DEFENDING_442))
    draw = situation or (lambda rng: random_set_play(rng, params=params, **situation_args))
    names = tuple(m.name for m in make_library())
    curve = RecognitionCurve(names, seeds, max_plays, generator,
                             {"deviation": deviation, "noise": noise, **situation_args})
    for j, model in enumerate(truth):
        if model.name not in names:
            raise ValueError(f"true model {model.name!r} is not in the library {names}")
        others = [m for m in truth if m is not model]
        hits = np.zeros(max_plays + 1, dtype=np.int64)
        for s in range(seeds):
            rng = np.random.default_rng(np.random.SeedSequence(root_seed, spawn_key=(j, s)))
            post = ModelPosterior(make_library())
            hits[0] += post.recognised == model.name
            for n in range(1, max_plays + 1):
                post.update(observe(model, draw(rng), rng, generator, deviation=deviation,
                                    others=others, noise=noise, params=params))
                hits[n] += post.recognised == model.name
        curve.correct[model.name] = hits
    return curve
