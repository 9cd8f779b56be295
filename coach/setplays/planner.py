"""The set-play planner: ball paths and receiver runs an opponent model predicts are safe.

For a set play of ours (free kick, corner, kick-in) the planner searches the
two-pass template of :mod:`coach.setplays.plan`: the waypoint each receiver
runs to, the speed of each pass, who receives first and where ``B`` shoots.
Every timing comes from the soccer physics in the server's parameters
(:class:`~domains.soccer.params.ServerParams`, through
:mod:`coach.opponents.reach`): the ball's travel cycles under ``ball_decay``
for a kick speed, a receiver's run under its dash dynamics, the kickable
distance.  For each candidate:

1. the receivers' runs and the ball's path are laid out on the nominal
   schedule (the kick at the earliest, each receiver arriving as the ball does);
2. the opponent model (:class:`~coach.opponents.MovementModel`) predicts where
   every opponent is, cycle by cycle, from the kick on -- a mean from its
   targets and the opponents' dash dynamics, a spread that grows with their
   reach, as the model's own :meth:`~coach.opponents.MovementModel.predict` does;
3. the chance that no opponent comes within ``intercept_radius`` of the ball
   on each pass and shot, or within ``pressure_radius`` of a receiver as it
   takes the ball, is multiplied into the play's predicted success, with a
   shot quality that falls with the distance to goal;
4. the template's MASTN is built from the timings and each receiver's
   *safe window* -- the cycles before the model expects an opponent at its
   waypoint -- is added with :func:`coach.stn.tighten` (a candidate whose
   window contradicts the timings is dropped); a plan that would deadlock at
   the executors' news ``latency`` (:meth:`coach.mastn.MASTN.deadlocks`) is dropped.

The best candidate is the plan.  :meth:`SetPlayPlanner.fixed` is the same
template without the model: passes to the receivers' feet, the shot at the
far post.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from itertools import permutations

import numpy as np
from scipy.special import chndtr

from coach.mastn import MASTN, PlanError
from coach.opponents import MovementModel, PlayerDynamics, SetPlay
from coach.opponents.setplay import GOAL_X, HALF_WIDTH
from coach.setplays.plan import (
    GO_A,
    GO_B,
    KICK1,
    KICK2,
    RECV_A,
    RECV_B,
    START,
    Action,
    SetPlayPlan,
    Timing,
    pass_play,
)
from coach.stn import Inconsistent, minimal_network, tighten
from domains.soccer.params import ServerParams

GOAL = np.array([GOAL_X, 0.0])


@dataclass(frozen=True)
class Situation:
    """A set play of ours as the coach sees it, in the team's coordinates (attacking +x).

    ``kicker``/``receivers`` map unums to positions; ``opponents`` (n, 2).
    """

    ball: tuple[float, float]
    kicker: tuple[int, tuple[float, float]]
    receivers: tuple[tuple[int, tuple[float, float]], ...]
    opponents: np.ndarray
    kind: str = "free_kick"


@dataclass
class PlannerConfig:
    """The search's knobs (distances in metres, speeds in m/cycle)."""

    first_speeds: tuple[float, ...] = (1.4, 1.8)  #: the set-play kick: one kick, so not too fast
    pass_speeds: tuple[float, ...] = (1.6, 2.1)
    shot_speed: float = 2.7
    radii: tuple[float, ...] = (4.0, 7.0)  #: waypoint distances from a receiver's start
    directions: int = 6
    keep: int = 2  #: first passes kept for the second stage
    intercept_radius: float = 2.0
    pressure_radius: float = 2.5
    max_arrival_speed: float = 1.3
    min_arrival_speed: float = 0.2
    latency: int = 3
    timing: dict = field(default_factory=dict)  #: Timing fields other than the physics'


def ball_cycles(distance: float, speed: float, decay: float) -> int | None:
    """Cycles a ball kicked at ``speed`` takes to cover ``distance`` (None: it stops short)."""
    reach = speed / (1.0 - decay)
    if distance >= reach:
        return None
    if distance <= 0.0:
        return 1
    return max(1, math.ceil(math.log(1.0 - distance / reach) / math.log(decay)))


def run_cycles(distance: float, dyn: PlayerDynamics, tolerance: float = 0.5, turn: int = 1) -> int:
    """Cycles a player standing still takes to run ``distance`` (``turn`` cycles to face first)."""
    need = distance - tolerance
    if need <= 0:
        return 0
    steps = np.cumsum(dyn.steps(200))
    return int(np.searchsorted(steps, need)) + 1 + turn


def _line(start: np.ndarray, end: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """Positions along a straight run from ``start`` to ``end`` with per-cycle ``steps``."""
    gap = end - start
    d = float(np.hypot(*gap))
    covered = np.minimum(np.concatenate([[0.0], np.cumsum(steps)]), d)
    return start + (gap / d if d > 0 else gap)[None, :] * covered[:, None]


class SetPlayPlanner:
    """Plans set plays against ``model`` with the physics of ``params``."""

    def __init__(self, model: MovementModel, params: ServerParams | None = None,
                 config: PlannerConfig | None = None) -> None:
        self.model = model
        self.params = params or ServerParams()
        self.config = config or PlannerConfig()
        self.dyn = PlayerDynamics.from_params(self.params)
        p = self.params
        self.kickable = p.player_size + p.ball_size + p.kickable_margin

    # ---- physics ------------------------------------------------------------------------------

    def _ball(self, start: np.ndarray, end: np.ndarray, speed: float, cycles: int) -> np.ndarray:
        """(cycles + 1, 2) the ball from ``start`` toward ``end`` at ``speed``."""
        d = float(np.hypot(*(end - start)))
        unit = (end - start) / d if d > 0 else np.zeros(2)
        decay = self.params.ball_decay
        dist = speed * (1.0 - decay ** np.arange(cycles + 1)) / (1.0 - decay)
        return start + unit[None, :] * dist[:, None]

    def _pass(self, start: np.ndarray, end: np.ndarray, speed: float) -> int | None:
        """The ball's travel cycles from ``start`` to ``end`` at ``speed``, if it arrives
        controllably (not stopped short, not too fast)."""
        c = self.config
        d = float(np.hypot(*(end - start)))
        n = ball_cycles(d, speed, self.params.ball_decay)
        if n is None:
            return None
        arrival = speed * self.params.ball_decay ** (n - 1)
        if not c.min_arrival_speed <= arrival <= c.max_arrival_speed:
            return None
        return n

    # ---- the model's prediction ----------------------------------------------------------------

    def predict(self, opponents: np.ndarray, attackers: np.ndarray, ball: np.ndarray,
                attacker_path: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each opponent's predicted mean position ``(T + 1, n, 2)`` and spread ``(T + 1, n)``
        for a ball path ``(T + 1, 2)`` that starts at the kick."""
        m = self.model
        n = len(opponents)
        play = SetPlay(opponents=opponents, attackers=attackers, ball=ball, goal=GOAL,
                       attacker_path=attacker_path, dynamics=(self.dyn,) * n)
        targets = m.targets(play)
        steps = play.steps()
        pos = opponents.astype(float).copy()
        mean = np.empty((len(ball), n, 2))
        mean[0] = pos
        for k in range(targets.shape[0]):
            gap = targets[k] - pos
            dist = np.hypot(gap[:, 0], gap[:, 1])
            move = np.minimum(m.pace * steps[:, k], dist)
            pos = pos + gap * (move / np.maximum(dist, 1e-12))[:, None]
            mean[k + 1] = pos
        reach = np.concatenate([np.zeros((n, 1)), np.cumsum(steps, axis=1)], axis=1).T
        sigma = np.sqrt(m.sigma0**2 + (m.growth * reach) ** 2)
        return mean, sigma

    @staticmethod
    def near(mean: np.ndarray, sigma: np.ndarray, points: np.ndarray, radius: float) -> np.ndarray:
        """P(each opponent within ``radius`` of ``points[k]`` at each cycle ``k``): ``(T + 1, n)``."""
        d2 = np.sum((mean - points[:, None, :]) ** 2, axis=2)
        return chndtr((radius / sigma) ** 2, 2, d2 / sigma**2)  # the non-central chi-square CDF

    @staticmethod
    def safe(near: np.ndarray, cycles: slice) -> float:
        """P(no opponent comes near over ``cycles``), from :meth:`near`'s ``(T + 1, n)``."""
        p = near[cycles]
        if p.size == 0:
            return 1.0
        return float(np.prod(1.0 - p.max(axis=0)))

    # ---- the search ----------------------------------------------------------------------------

    def _waypoints(self, start: np.ndarray) -> list[np.ndarray]:
        c = self.config
        out = [start]
        for r in c.radii:
            for k in range(c.directions):
                a = 2 * math.pi * k / c.directions
                out.append(start + r * np.array([math.cos(a), math.sin(a)]))
        lim = np.array([GOAL_X - 1.0, HALF_WIDTH - 1.0])
        return [w for w in out if (np.abs(w) <= lim).all()]

    def _shot_targets(self) -> list[np.ndarray]:
        edge = self.params.goal_width / 2 - 1.0
        return [np.array([GOAL_X + 0.5, y]) for y in (-edge, 0.0, edge)]

    def plan(self, situation: Situation, plan_id: str = "p") -> SetPlayPlan:
        """The plan the model predicts most likely to succeed (:class:`PlanError` if none fits)."""
        candidates = [cand for a, b in permutations(situation.receivers, 2)
                      for cand in self._search(situation, a, b)]
        candidates.sort(key=lambda cand: -cand[0])
        for cand in candidates:  # the best whose MASTN holds together
            plan = self._build(situation, plan_id, *cand)
            if plan is not None:
                return plan
        raise PlanError("no set play fits: every candidate is unsafe or out of time")

    def fixed(self, situation: Situation, plan_id: str = "p") -> SetPlayPlan:
        """The template without the model: to the receivers' feet (nearest first), the shot at
        the far post; the kick speeds are the slowest that arrive."""
        ball = np.asarray(situation.ball, dtype=float)
        recv = sorted(situation.receivers,
                      key=lambda r: float(np.hypot(*(np.asarray(r[1]) - ball))))
        (ua, pa), (ub, pb) = recv[0], recv[1]
        w1, w2 = np.asarray(pa, dtype=float), np.asarray(pb, dtype=float)
        edge = self.params.goal_width / 2 - 1.0
        goal = np.array([GOAL_X + 0.5, -math.copysign(edge, w2[1] or 1.0)])
        c = self.config
        v1 = next((v for v in c.first_speeds if self._pass(ball, w1, v)), c.first_speeds[-1])
        v2 = next((v for v in c.pass_speeds if self._pass(w1, w2, v)), c.pass_speeds[-1])
        n1 = self._pass(ball, w1, v1) or ball_cycles(float(np.hypot(*(w1 - ball))), v1,
                                                      self.params.ball_decay) or 20
        n2 = self._pass(w1, w2, v2) or ball_cycles(float(np.hypot(*(w2 - w1))), v2,
                                                    self.params.ball_decay) or 20
        timing = Timing(pass1=n1, pass2=n2, run_a=0, run_b=0, **self.config.timing)
        agents = (f"p{situation.kicker[0]}", f"p{ua}", f"p{ub}")
        mastn = pass_play(agents, timing, plan_id)
        actions = self._actions(ball, w1, w2, goal, v1, v2)
        return SetPlayPlan(mastn, actions, {"kind": "fixed", "waypoints": [w1.tolist(), w2.tolist()],
                                            "receivers": [ua, ub]})

    def predicted(self, situation: Situation, plan: SetPlayPlan) -> float:
        """The model's success estimate for ``plan`` (any plan of the template) in ``situation``,
        its shot taken at the best of the goal points, as the search scores candidates."""
        acts = plan.actions
        w1, w2 = np.array([acts[KICK1].x, acts[KICK1].y]), np.array([acts[KICK2].x, acts[KICK2].y])
        v1, v2 = acts[KICK1].speed, acts[KICK2].speed
        ball = np.asarray(situation.ball, dtype=float)
        pos = dict(situation.receivers)
        a0 = np.asarray(pos[int(plan.mastn.owners[GO_A][1:])], dtype=float)
        b0 = np.asarray(pos[int(plan.mastn.owners[GO_B][1:])], dtype=float)
        decay = self.params.ball_decay
        n1 = ball_cycles(float(np.hypot(*(w1 - ball))), v1, decay)
        n2 = ball_cycles(float(np.hypot(*(w2 - w1))), v2, decay)
        if n1 is None or n2 is None:
            return 0.0
        run_a = run_cycles(float(np.hypot(*(w1 - a0))), self.dyn)
        cand = self._evaluate(ball, np.asarray(situation.kicker[1], dtype=float), a0, b0,
                              np.asarray(situation.opponents, dtype=float), self.dyn.steps(200),
                              w1, v1, n1, run_a, w2, v2, n2)
        return 0.0 if cand is None else float(cand[0])

    def _actions(self, ball, w1, w2, goal, v1, v2) -> tuple[Action, ...]:
        return (Action("start"), Action("kick", *w1, v1), Action("go", *w1), Action("receive"),
                Action("kick", *w2, v2), Action("go", *w2), Action("receive"),
                Action("kick", *goal, self.config.shot_speed))

    def _search(self, situation: Situation, a, b):
        """Yields the candidates for receivers ``a`` then ``b``, each with its predicted success."""
        c = self.config
        ball = np.asarray(situation.ball, dtype=float)
        kicker = np.asarray(situation.kicker[1], dtype=float)
        a0, b0 = np.asarray(a[1], dtype=float), np.asarray(b[1], dtype=float)
        opp = np.asarray(situation.opponents, dtype=float)
        steps = self.dyn.steps(200)
        first: list[tuple[float, np.ndarray, float, int, int]] = []
        for w1 in self._waypoints(a0):
            for v1 in c.first_speeds:
                n1 = self._pass(ball, w1, v1)
                if n1 is None:
                    continue
                run_a = run_cycles(float(np.hypot(*(w1 - a0))), self.dyn)
                path_a = self._schedule(a0, w1, run_a, n1, steps, n1 + 1)
                ball_path = self._ball(ball, w1, v1, n1)
                att = np.stack([kicker, a0, b0])
                att_path = np.stack([np.broadcast_to(kicker, (n1 + 1, 2)), path_a,
                                     np.broadcast_to(b0, (n1 + 1, 2))], axis=1)
                mean, sigma = self.predict(opp, att, ball_path, att_path)
                lane = self.near(mean, sigma, ball_path, c.intercept_radius)
                press = self.near(mean, sigma, ball_path, c.pressure_radius)
                score = self.safe(lane, slice(1, n1)) * self.safe(press, slice(n1, n1 + 1))
                first.append((score, w1, v1, n1, run_a))
        first.sort(key=lambda f: -f[0])
        for _, w1, v1, n1, run_a in first[: c.keep]:
            for w2 in self._waypoints(b0):
                for v2 in c.pass_speeds:
                    n2 = self._pass(w1, w2, v2)
                    if n2 is None:
                        continue
                    cand = self._evaluate(ball, kicker, a0, b0, opp, steps, w1, v1, n1, run_a,
                                          w2, v2, n2)
                    if cand is not None:
                        yield (cand[0], a, b, *cand[1:])

    def _schedule(self, start, end, run, arrive, steps, length) -> np.ndarray:
        """(length, 2) a receiver's positions from the kick on: it leaves ``run`` cycles before
        ``arrive`` (cycles after the kick; before the kick if negative) and then stands."""
        go = arrive - run
        full = _line(start, end, steps[:max(run, 1)])  # run + 1 positions from the start
        out = np.empty((length, 2))
        for k in range(length):
            i = min(max(k - go, 0), len(full) - 1)
            out[k] = full[i]
        return out

    def _evaluate(self, ball, kicker, a0, b0, opp, steps, w1, v1, n1, run_a, w2, v2, n2):
        """(predicted success, ...) of one candidate and its best shot target, or None.

        The opponents are predicted once, for the ball path that ends with a shot at the
        goal's centre; each target's shot lane is checked against that prediction.
        """
        c = self.config
        run_b = run_cycles(float(np.hypot(*(w2 - b0))), self.dyn)
        t_kick2 = n1 + 1  # cycles after the kick
        t_recv_b = t_kick2 + n2
        t_shot = t_recv_b + 1
        targets = self._shot_targets()
        n3 = max(ball_cycles(float(np.hypot(*(g - w2))), c.shot_speed, self.params.ball_decay)
                 or 0 for g in targets)
        if n3 == 0:
            return None
        total = t_shot + n3
        head = np.concatenate([self._ball(ball, w1, v1, n1), np.broadcast_to(w1, (1, 2)),
                               self._ball(w1, w2, v2, n2)[1:], np.broadcast_to(w2, (1, 2))])
        path_a = self._schedule(a0, w1, run_a, n1, steps, total + 1)
        path_b = self._schedule(b0, w2, run_b, t_recv_b, steps, total + 1)
        att = np.stack([kicker, a0, b0])
        att_path = np.stack([np.broadcast_to(kicker, (total + 1, 2)), path_a, path_b], axis=1)
        centre = np.concatenate([head, self._ball(w2, targets[1], c.shot_speed, n3)[1:]])
        mean, sigma = self.predict(opp, att, centre, att_path)
        lane = self.near(mean[:len(head)], sigma[:len(head)], head, c.intercept_radius)
        press = self.near(mean[:len(head)], sigma[:len(head)], head, c.pressure_radius)
        passes = (self.safe(lane, slice(1, n1)) * self.safe(press, slice(n1, t_kick2 + 1))
                  * self.safe(lane, slice(t_kick2 + 1, t_recv_b))
                  * self.safe(press, slice(t_recv_b, t_shot + 1)))
        dist = float(np.hypot(*(GOAL - w2)))
        quality = min(1.0, max(0.05, 1.0 - (dist - 8.0) / 25.0))
        best = None
        for goal in targets:
            shot = np.concatenate([head, self._ball(w2, goal, c.shot_speed, n3)[1:]])
            s = self.safe(self.near(mean, sigma, shot, c.intercept_radius),
                          slice(t_shot + 1, total + 1))
            if best is None or s > best[0]:
                best = (s, goal)
        score = passes * best[0] * quality
        return score, w1, v1, n1, run_a, w2, v2, n2, run_b, best[1], mean, sigma

    def _build(self, situation, plan_id, score, a, b, w1, v1, n1, run_a, w2, v2, n2, run_b, goal,
               mean, sigma) -> SetPlayPlan | None:
        """The candidate's plan, or None if its MASTN does not hold together."""
        c = self.config
        timing = Timing(pass1=n1, pass2=n2, run_a=run_a, run_b=run_b, **c.timing)
        agents = (f"p{situation.kicker[0]}", f"p{a[0]}", f"p{b[0]}")
        try:
            mastn = pass_play(agents, timing, plan_id)
        except PlanError:
            return None
        mastn = self._safe_windows(mastn, mean, sigma, w1, w2)
        if mastn is None or mastn.deadlocks(c.latency):
            return None
        ball = np.asarray(situation.ball, dtype=float)
        actions = self._actions(ball, w1, w2, goal, v1, v2)
        info = {"kind": "mastn", "model": self.model.name, "predicted": round(float(score), 4),
                "waypoints": [w1.round(2).tolist(), w2.round(2).tolist()],
                "receivers": [a[0], b[0]], "speeds": [v1, v2]}
        return SetPlayPlan(mastn, actions, info)

    def _safe_windows(self, mastn: MASTN, mean, sigma, w1, w2) -> MASTN | None:
        """``mastn`` with each reception before the model expects an opponent at its waypoint
        (:func:`coach.stn.tighten`); ``None`` if that contradicts the timings."""
        c = self.config
        try:
            d = minimal_network(mastn.stn)
        except Inconsistent:
            return None
        stn = mastn.stn
        added = []
        for recv, w in ((RECV_A, w1), (RECV_B, w2)):
            p = self.near(mean, sigma, np.broadcast_to(w, (mean.shape[0], 2)),
                          c.pressure_radius).max(axis=1)
            late = np.flatnonzero(p > 0.5)
            if late.size == 0:
                continue
            deadline = int(late[0])  # cycles after the kick, when the model's clock starts
            d = tighten(d, KICK1, recv, -math.inf, deadline)
            if d is None:
                return None
            added.append((KICK1, recv, -math.inf, deadline))
        if not added:
            return mastn
        for i, j, lo, hi in added:
            stn.add(i, j, lo, hi)
        return MASTN(stn, mastn.owners, mastn.observable, plan_id=mastn.plan_id, origin=START)


def situation_from_positions(ball: Sequence[float], ours: dict[int, Sequence[float]],
                             opponents: np.ndarray, kicker: int | None = None,
                             receivers: Sequence[int] | None = None, kind: str = "free_kick"
                             ) -> Situation:
    """A :class:`Situation`: the kicker is ``kicker`` or our player nearest the ball, the
    receivers ``receivers`` or the next two nearest."""
    b = np.asarray(ball, dtype=float)
    order = sorted(ours, key=lambda u: (float(np.hypot(*(np.asarray(ours[u]) - b))), u))
    k = kicker if kicker is not None else order[0]
    rest = [u for u in (receivers or [u for u in order if u != k][:2])]
    if len(rest) != 2:
        raise PlanError(f"a pass play needs two receivers besides the kicker, got {rest}")
    return Situation(tuple(b.tolist()), (k, tuple(map(float, ours[k]))),
                     tuple((u, tuple(map(float, ours[u]))) for u in rest),
                     np.asarray(opponents, dtype=float), kind)


__all__ = ["PlannerConfig", "SetPlayPlanner", "Situation",
           "ball_cycles", "run_cycles", "situation_from_positions"]
