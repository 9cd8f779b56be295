"""Classifying a team's behaviour from windows of observation with a decision tree.

An observation :class:`Window` is a short stretch of a game: the team's
positions over ``length + 1`` shows, the ball's and the other team's, the
goal it defends and, if known, its formation's home positions.
:func:`window_features` turns a window into a fixed vector of interpretable
team-level features (:data:`FEATURE_NAMES`): where the team is and how
spread it is, how high its line stands, how fast it moves, and -- most
telling -- how its movement lines up with the ball, its goal, the nearest
attacker and its home positions.  A scikit-learn decision tree
(:class:`BehaviourClassifier`) learns behaviour labels from such vectors;
:meth:`BehaviourClassifier.rules` prints the tree it learned.

Windows come from synthetic teams of known behaviour
(:func:`synthetic_windows`, the movement models of
:mod:`coach.opponents.models` played out with the server's update) or from
a game log (:func:`windows_from_log`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from sklearn.metrics import confusion_matrix
from sklearn.model_selection import train_test_split
from sklearn.tree import DecisionTreeClassifier, export_text

from coach.opponents.models import MovementModel
from coach.opponents.setplay import GOAL_X
from coach.opponents.synthetic import DEFENDING_442, random_set_play, simulate_behaviour
from domains.soccer.rcg_reader import RcgLog

FEATURE_NAMES = (
    "centroid_goal_distance",  # mean position: the centroid's distance to the defended goal, end
    "spread",                  # RMS distance of the players to their centroid, end
    "spread_change",           # ... end minus start
    "line_height_change",      # change in the distance to goal of the player farthest from it
    "mean_speed",              # mean distance moved per cycle
    "displacement",            # mean distance from start to end
    "ball_distance",           # mean distance to the ball, end
    "ball_distance_change",    # ... end minus start
    "attacker_distance_change",  # mean distance to the attacker nearest at the start, change
    "home_distance_change",    # mean distance to the formation home, change (0 without home)
    "toward_ball",             # mean cosine between each move and the direction to the ball
    "toward_goal",             # ... to the defended goal
    "toward_attacker",         # ... to the attacker nearest at the start
    "toward_home",             # ... to the formation home (0 without home)
)


@dataclass(frozen=True, eq=False)
class Window:
    """``positions`` (L + 1, n, 2) of the team, ``ball`` (L + 1, 2), ``attackers`` (L + 1, m, 2),
    the defended ``goal`` and optionally the team's ``home`` (n, 2) positions."""

    positions: np.ndarray
    ball: np.ndarray
    attackers: np.ndarray
    goal: np.ndarray
    home: np.ndarray | None = None

    def __post_init__(self) -> None:
        p, b, a = self.positions, self.ball, self.attackers
        if p.ndim != 3 or p.shape[0] < 2 or p.shape[2] != 2:
            raise ValueError(f"window: positions must be (L + 1 >= 2, n, 2), got {p.shape}")
        if b.shape != (p.shape[0], 2) or a.ndim != 3 or a.shape[0] != p.shape[0]:
            raise ValueError(f"window: ball {b.shape} and attackers {a.shape} do not match "
                             f"{p.shape[0]} shows")
        if self.home is not None and np.asarray(self.home).shape != p.shape[1:]:
            raise ValueError(f"window: home must be {p.shape[1:]}, got "
                             f"{np.asarray(self.home).shape}")


def _dist(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.linalg.norm(a - b, axis=-1)


def _alignment(moves: np.ndarray, toward: np.ndarray) -> float:
    """Mean cosine between moves (L, n, 2) and directions (L, n, 2), over moves longer than 5 cm."""
    m = np.linalg.norm(moves, axis=-1)
    t = np.linalg.norm(toward, axis=-1)
    ok = (m > 0.05) & (t > 1e-9)
    if not ok.any():
        return 0.0
    cos = np.sum(moves * toward, axis=-1)[ok] / (m[ok] * t[ok])
    return float(cos.mean())


def window_features(w: Window) -> np.ndarray:
    """The :data:`FEATURE_NAMES` of ``w`` as a float vector."""
    p, ball, att, goal = w.positions, w.ball, w.attackers, np.asarray(w.goal, dtype=float)
    moves = np.diff(p, axis=0)
    before = p[:-1]
    centroid = p.mean(axis=1)
    spread = np.sqrt(np.mean(np.sum((p - centroid[:, None]) ** 2, axis=2), axis=1))
    goal_d = _dist(p, goal)
    if att.shape[1]:
        nearest = np.argmin(_dist(p[0][:, None], att[0][None]), axis=1)
        marked = att[:, nearest]
        att_change = float(np.mean(_dist(p[-1], marked[-1]) - _dist(p[0], marked[0])))
        toward_att = _alignment(moves, marked[1:] - before)
    else:
        att_change = toward_att = 0.0
    if w.home is not None:
        home = np.asarray(w.home, dtype=float)
        home_change = float(np.mean(_dist(p[-1], home) - _dist(p[0], home)))
        toward_home = _alignment(moves, home[None] - before)
    else:
        home_change = toward_home = 0.0
    return np.array([
        float(_dist(centroid[-1], goal)),
        float(spread[-1]),
        float(spread[-1] - spread[0]),
        float(goal_d[-1].max() - goal_d[0].max()),
        float(np.linalg.norm(moves, axis=-1).mean()),
        float(_dist(p[-1], p[0]).mean()),
        float(_dist(p[-1], ball[-1]).mean()),
        float(np.mean(_dist(p[-1], ball[-1]) - _dist(p[0], ball[0]))),
        att_change,
        home_change,
        _alignment(moves, ball[1:, None] - before),
        _alignment(moves, goal - before),
        toward_att,
        toward_home,
    ])


def feature_matrix(windows: Sequence[Window]) -> np.ndarray:
    """(len(windows), len(FEATURE_NAMES)) the features of each window."""
    return np.array([window_features(w) for w in windows]).reshape(-1, len(FEATURE_NAMES))


@dataclass(frozen=True)
class Evaluation:
    """Held-out accuracy of a classifier, with its confusion matrix (rows: truth, in ``labels``)."""

    accuracy: float
    train_size: int
    test_size: int
    labels: tuple[str, ...]
    confusion: np.ndarray


class BehaviourClassifier:
    """A decision tree over window features (scikit-learn ``DecisionTreeClassifier``).

    ``max_depth`` and ``min_samples_leaf`` bound the tree so it stays
    readable and does not learn the noise; ``seed`` fixes its tie-breaking.
    """

    def __init__(self, max_depth: int | None = 6, min_samples_leaf: int = 5, seed: int = 0) -> None:
        self.tree = DecisionTreeClassifier(max_depth=max_depth, min_samples_leaf=min_samples_leaf,
                                           random_state=seed)

    def fit(self, windows: Sequence[Window], labels: Sequence[str]) -> BehaviourClassifier:
        """Learn from labelled windows."""
        if len(windows) != len(labels) or not windows:
            raise ValueError(f"behaviour classifier: {len(windows)} windows and {len(labels)} "
                             "labels (need as many, and at least one)")
        self.tree.fit(feature_matrix(windows), np.asarray(labels))
        return self

    def predict(self, windows: Sequence[Window]) -> list[str]:
        """The behaviour label of each window."""
        return [str(v) for v in self.tree.predict(feature_matrix(windows))]

    def rules(self) -> str:
        """The learned tree as indented text rules over the feature names."""
        return export_text(self.tree, feature_names=list(FEATURE_NAMES))

    def importances(self) -> dict[str, float]:
        """Each feature's share of the tree's impurity decrease, largest first."""
        pairs = zip(FEATURE_NAMES, self.tree.feature_importances_.tolist(), strict=True)
        return dict(sorted(pairs, key=lambda kv: -kv[1]))


def evaluate(windows: Sequence[Window], labels: Sequence[str], *, test_fraction: float = 0.3,
             seed: int = 0, **tree_args: int | None) -> tuple[BehaviourClassifier, Evaluation]:
    """Train on a stratified ``1 - test_fraction`` of the windows, score on the rest."""
    idx = np.arange(len(windows))
    train, test = train_test_split(idx, test_size=test_fraction, random_state=seed,
                                   stratify=np.asarray(labels))
    clf = BehaviourClassifier(seed=seed, **tree_args).fit([windows[i] for i in train],
                                                          [labels[i] for i in train])
    truth = [labels[i] for i in test]
    guess = clf.predict([windows[i] for i in test])
    names = tuple(sorted(set(labels)))
    acc = float(np.mean([g == t for g, t in zip(guess, truth, strict=True)]))
    return clf, Evaluation(acc, len(train), len(test), names,
                           confusion_matrix(truth, guess, labels=list(names)))


def synthetic_windows(models: Sequence[MovementModel], per_model: int, rng: np.random.Generator,
                      *, length: tuple[int, int] = (10, 20), deviation: float = 0.2,
                      noise: float = 0.5, home: np.ndarray = DEFENDING_442
                      ) -> tuple[list[Window], list[str]]:
    """``per_model`` windows of a team following each model, and their labels (model names).

    Each window is a synthetic set play (:func:`~coach.opponents.synthetic.random_set_play`,
    all eleven opponents, ``length`` cycles) played out with the server's
    update (:func:`~coach.opponents.synthetic.simulate_behaviour`); each
    opponent follows another of ``models`` with probability ``deviation``;
    positions are seen with ``noise`` metres of Gaussian noise.
    """
    windows, labels = [], []
    for j, model in enumerate(models):
        others = [m for k, m in enumerate(models) if k != j]
        for _ in range(per_model):
            play = random_set_play(rng, home=home, delta=length)
            targets = np.array(model.targets(play))  # a writable copy
            if deviation > 0 and others:
                for i in np.flatnonzero(rng.random(play.n_opponents) < deviation):
                    targets[:, i] = others[int(rng.integers(len(others)))].targets(play)[:, i]
            path = simulate_behaviour(targets, play, rng)
            path = path + rng.normal(0.0, noise, path.shape)
            windows.append(Window(path, play.ball, play.attacker_path, play.goal,
                                  home[play.roles]))
            labels.append(model.name)
    return windows, labels


def windows_from_log(log: RcgLog, side: str, length: int, step: int | None = None,
                     home: np.ndarray | None = None) -> list[Window]:
    """Windows of ``length`` cycles of the ``side`` team in the ``play_on`` stretches of ``log``.

    A window starts every ``step`` shows (default ``length``) inside a run
    of consecutive ``play_on`` shows; coordinates are the log's (global),
    with the defended goal at ``(-GOAL_X, 0)`` for the left side and
    ``(GOAL_X, 0)`` for the right; ``home`` are global home positions.
    """
    if side not in ("l", "r"):
        raise ValueError(f"side must be 'l' or 'r', got {side!r}")
    if length < 1:
        raise ValueError(f"window length must be >= 1, got {length}")
    step = step or length
    a = log.arrays()
    on = np.append(a["play_mode"] == "play_on", False)
    team, other = (slice(0, 11), slice(11, 22)) if side == "l" else (slice(11, 22), slice(0, 11))
    goal = np.array([-GOAL_X if side == "l" else GOAL_X, 0.0])
    out, k = [], 0
    while k < len(on) - 1:
        if not on[k]:
            k += 1
            continue
        end = k
        while on[end + 1]:
            end += 1
        for s in range(k, end - length + 1, step):
            sl = slice(s, s + length + 1)
            out.append(Window(a["pos"][sl, team], a["ball"][sl, 0:2], a["pos"][sl, other],
                              goal, home))
        k = end + 1
    return out
