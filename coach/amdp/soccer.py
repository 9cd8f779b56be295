"""The soccer abstraction of study S2: ball region x ball owner, plus the two goal states.

A coach learns the soccer MDP from what it observes -- game logs read with
:func:`domains.soccer.rcg_reader.read_rcg_tracks`, or the ``see_global`` it is
sent -- never from the players' actions.

**Abstract states.** The field (105 x 68 m, in *our* frame: x toward the
opponent goal, as CLang's coach frame is) is cut into ``columns x rows``
rectangular regions ``G{c}{r}`` (column 0 at our goal line, row 0 at y = -34;
a ball outside the field counts in the nearest region).  Each region is
crossed with the ball's owner -- ``ours``, ``theirs`` or ``nobody`` -- and two
terminal states follow: ``we_scored`` and ``they_scored``.

**The owner rule** (from positions only):

1. in ``play_on``, a player *controls* the ball when it is within
   ``control_radius`` of him (default 1.085 m: the standard player's kickable
   distance, player_size + kickable_margin + ball_size); if players of both
   teams do, the nearest one's team;
2. a set play belongs to a team: the kicking side of ``kick_off``, ``kick_in``,
   ``free_kick``, ``corner_kick``, ``goal_kick``, ``indirect_free_kick`` and
   ``goalie_catch_ball``; the side *not* named by a fault (``offside``,
   ``foul_charge``, ``foul_push``, ``back_pass``, ``free_kick_fault``,
   ``catch_fault``, ``illegal_defense``, ...);
3. otherwise, for ``keep`` cycles after the last control (default 30), the
   abstract state stays what it was at that control -- the region where the
   ball was controlled, the team that controlled it: a pass in flight is still
   the passer's state, so a pass goes straight from the passer's region to
   the receiver's, while a dribble, controlled again and again, moves through
   neighbouring regions; after that, ``nobody`` in the ball's region;
4. ``goal_l`` / ``goal_r`` are the goal states; ``before_kick_off``,
   ``time_over`` and the half-time breaks are no abstract state (they break
   the observation sequence), and so is the time after a goal until play
   restarts.

**Abstract actions** (templates; the coach infers their outcome
probabilities, :mod:`coach.amdp.learn`), for a state ``ours`` in region R:

* ``dribble G..`` to a neighbouring region R' (8-neighbourhood): primary
  ``ours@R'``; secondary ``theirs``/``nobody`` in R or R';
* ``pass G..`` to a region R' further away: primary ``ours@R'``; secondary
  ``theirs@R'``, ``nobody@R'``;
* ``shoot`` from the last ``shoot_columns`` columns: primary ``we_scored``;
  secondary ``theirs``/``nobody`` in the last column (saved, wide);
* ``clear`` from our half: primary ``nobody`` two or more columns ahead;
  secondary ``theirs`` there;
* ``hold``: no observable primary outcome (staying is not a change of
  state); secondary ``theirs@R``, ``nobody@R`` -- so it is advised only when
  everything else is worse.

In ``theirs`` and ``nobody`` states the team does not choose; a passive
``play`` action with every change as its primary outcome carries the
observed dynamics, and is never advised.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from coach.amdp.abstraction import NO_STATE, Abstraction
from coach.amdp.learn import AbstractMDP, Share, TransitionCounts, count_transitions, infer_mdp
from coach.amdp.solve import Solution, solve
from coach.amdp.templates import ActionTemplate, CompiledTemplates, compile_templates
from domains.soccer.rcg_reader import RcgTracks

HALF_LENGTH, HALF_WIDTH = 52.5, 34.0
OWNERS = ("ours", "theirs", "nobody")
OURS, THEIRS, NOBODY = 0, 1, 2
PLAY = "play"

#: set plays taken by the side their name ends with
_TAKEN_BY = ("kick_off", "kick_in", "free_kick", "corner_kick", "goal_kick",
             "indirect_free_kick", "goalie_catch_ball", "penalty_kick", "penalty_setup",
             "penalty_ready", "penalty_taken")
#: faults of the side their name ends with: the other side has the ball
_FAULT_OF = ("offside", "foul_charge", "foul_push", "foul_multiple_attack", "foul_ballout",
             "back_pass", "free_kick_fault", "catch_fault", "illegal_defense",
             "penalty_miss", "penalty_score", "penalty_foul")


def mode_owner(mode: str, our_side: str) -> int | None:
    """The owner a play mode gives the ball (:data:`OURS`/:data:`THEIRS`), else ``None``."""
    base, _, side = mode.rpartition("_")
    if side not in ("l", "r"):
        return None
    if base in _TAKEN_BY:
        return OURS if side == our_side else THEIRS
    if base in _FAULT_OF:
        return THEIRS if side == our_side else OURS
    return None


#: modes that are no abstract state: the clock stands, nobody plays
_PAUSES = frozenset({"", "before_kick_off", "time_over", "first_half_over", "half_time",
                     "time_up", "time_up_without_a_team", "time_extended", "pause"})


@dataclass(frozen=True)
class SoccerAbstraction(Abstraction):
    """Ball region x owner plus the goal states; see the module docstring."""

    columns: int = 6
    rows: int = 3
    control_radius: float = 1.085
    keep: int = 30
    shoot_columns: int = 2

    def __post_init__(self) -> None:
        if self.columns < 2 or self.rows < 1:
            raise ValueError(f"a grid of {self.columns} x {self.rows}: need >= 2 columns, >= 1 row")
        if self.control_radius <= 0 or self.keep < 0:
            raise ValueError("control_radius must be > 0 and keep >= 0")

    # ---- states ------------------------------------------------------------------------
    @property
    def n_regions(self) -> int:
        """Number of field regions."""
        return self.columns * self.rows

    @property
    def we_scored(self) -> int:
        """The abstract state "we scored"."""
        return 3 * self.n_regions

    @property
    def they_scored(self) -> int:
        """The abstract state "they scored"."""
        return 3 * self.n_regions + 1

    @property
    def labels(self) -> Sequence[str]:
        return tuple(f"{owner}@{self.region_name(g)}" for g in range(self.n_regions)
                     for owner in OWNERS) + ("we_scored", "they_scored")

    def state(self, region: int, owner: int) -> int:
        """The abstract state of ``owner`` with the ball in ``region``."""
        return 3 * region + owner

    def region_of_state(self, state: int) -> int:
        """The region of a non-goal abstract state."""
        return state // 3

    def owner_of_state(self, state: int) -> int:
        """The owner of a non-goal abstract state."""
        return state % 3

    def region_name(self, region: int) -> str:
        """``G{c}{r}`` (``G{c}_{r}`` on grids of 10 or more columns or rows) -- a CLang name."""
        c, r = divmod(region, self.rows)
        return f"G{c}{r}" if self.columns <= 10 and self.rows <= 10 else f"G{c}_{r}"

    def region_box(self, region: int) -> tuple[float, float, float, float]:
        """``(x0, y0, x1, y1)`` of a region in our frame, metres."""
        c, r = divmod(region, self.rows)
        w, h = 2 * HALF_LENGTH / self.columns, 2 * HALF_WIDTH / self.rows
        return (-HALF_LENGTH + c * w, -HALF_WIDTH + r * h,
                -HALF_LENGTH + (c + 1) * w, -HALF_WIDTH + (r + 1) * h)

    def regions_at(self, xy: np.ndarray) -> np.ndarray:
        """The region of each point (..., 2) in our frame; outside points count in the nearest."""
        xy = np.asarray(xy, dtype=np.float64)
        c = np.floor((xy[..., 0] + HALF_LENGTH) / (2 * HALF_LENGTH) * self.columns)
        r = np.floor((xy[..., 1] + HALF_WIDTH) / (2 * HALF_WIDTH) * self.rows)
        c = np.clip(c, 0, self.columns - 1).astype(np.int64)
        r = np.clip(r, 0, self.rows - 1).astype(np.int64)
        return c * self.rows + r

    # ---- observations -> abstract states -------------------------------------------------
    def abstract(self, state: Any) -> int:
        """One observation ``(ball_xy, players_xy (22, 2), play_mode)`` in *our* frame with
        our players first; the owner rule needs history, so this sees control only."""
        ball, pos, mode = state
        return int(self.abstract_sequence(np.asarray([ball]), np.asarray([pos]),
                                          np.asarray([mode], dtype=object),
                                          np.zeros(1, dtype=np.int64), "l")[0])

    def abstract_sequence(self, ball: np.ndarray, pos: np.ndarray, modes: np.ndarray,
                          times: np.ndarray, our_side: str) -> np.ndarray:
        """Abstract states of a game's observations, in order.

        ``ball`` (N, 2) and ``pos`` (N, 22, 2) in our frame, players ``our 1..11`` then
        ``their 1..11``; ``modes`` (N,) play-mode names (sides as in the log: ``our_side``
        says which is ours); ``times`` (N,) cycles.
        """
        n = len(ball)
        out = np.full(n, NO_STATE, dtype=np.int64)
        if n == 0:
            return out
        d2 = ((pos - ball[:, None, :]) ** 2).sum(axis=2)
        nearest = np.argmin(d2, axis=1)
        close = d2[np.arange(n), nearest] <= self.control_radius ** 2
        control = np.where(close, np.where(nearest < 11, OURS, THEIRS), -1)
        modes = np.asarray(modes, dtype=object)
        play_on = modes == "play_on"
        control[~play_on] = -1
        by_mode = {m: mode_owner(m, our_side) for m in set(modes.tolist())}
        mode_own = np.array([by_mode[m] if by_mode[m] is not None else -1 for m in modes.tolist()],
                            dtype=np.int64)
        control = np.where(mode_own >= 0, mode_own, control)
        # the last control at or before each observation, and how old it is
        idx = np.arange(n)
        last = np.maximum.accumulate(np.where(control >= 0, idx, -1))
        seen = last >= 0
        fresh = seen.copy()
        fresh[seen] = times[seen] - times[last[seen]] <= self.keep
        regions = self.regions_at(ball)
        out[:] = 3 * regions + NOBODY
        out[fresh] = 3 * regions[last[fresh]] + control[last[fresh]]
        paused = np.fromiter((m in _PAUSES or m.startswith("goal_") for m in modes.tolist()),
                             dtype=bool, count=n)
        out[paused] = NO_STATE
        goal_ours, goal_theirs = f"goal_{our_side}", f"goal_{'r' if our_side == 'l' else 'l'}"
        goal = np.flatnonzero((modes == goal_ours) | (modes == goal_theirs))
        if goal.size:
            # the goal state once, at its first show; the stopped clock after it is no state
            first = goal[np.r_[True, np.diff(goal) > 1]]
            out[first] = np.where(modes[first] == goal_ours, self.we_scored, self.they_scored)
        return out


def our_side(tracks: RcgTracks, team: str | None) -> str:
    """``"l"`` or ``"r"``: the side ``team`` played on (default: left); ``ValueError`` if it
    did not play in that game."""
    if team is None:
        return "l"
    left, right = tracks.teams
    if team == left:
        return "l"
    if team == right:
        return "r"
    raise ValueError(f"{tracks.path}: team {team!r} did not play (teams: {left}, {right})")


def game_states(abstraction: SoccerAbstraction, tracks: RcgTracks,
                team: str | None = None) -> np.ndarray:
    """The abstract states of one game's log from ``team``'s point of view (default: left)."""
    side = our_side(tracks, team)
    ball, pos = tracks.ball, tracks.pos
    if side == "r":  # the right team's frame: the field turned half a turn, its players first
        ball, pos = -ball, -pos[:, list(range(11, 22)) + list(range(11))]
    return abstraction.abstract_sequence(ball, pos, tracks.play_mode, tracks.time, side)


def count_game(abstraction: SoccerAbstraction, states: np.ndarray) -> TransitionCounts:
    """The transitions of one game's abstract states; a goal ends a sequence."""
    goal = (states == abstraction.we_scored) | (states == abstraction.they_scored)
    segments = np.cumsum(np.r_[False, goal[:-1]]) if states.size else states
    return count_transitions(states, abstraction.n_states, segments=segments)


# ---- abstract actions ----------------------------------------------------------------------
def soccer_templates(a: SoccerAbstraction) -> list[ActionTemplate]:
    """The abstract actions of the module docstring, as templates over ``a``'s states."""
    cols, rows, nr = a.columns, a.rows, a.n_regions

    def cr(g: int) -> tuple[int, int]:
        return divmod(g, rows)

    def adjacent(g: int, h: int) -> bool:
        (c1, r1), (c2, r2) = cr(g), cr(h)
        return g != h and abs(c1 - c2) <= 1 and abs(r1 - r2) <= 1

    def ours(s: int) -> int | None:
        return a.region_of_state(s) if s < 3 * nr and a.owner_of_state(s) == OURS else None

    def move(target: int, dribble: bool):  # noqa: ANN202 - a template's outcome function
        def outcomes(s: int) -> tuple[list[int], list[int]]:
            g = ours(s)
            if g is None or adjacent(g, target) != dribble or g == target:
                return [], []
            lost = [a.state(target, THEIRS), a.state(target, NOBODY)]
            if dribble:
                lost += [a.state(g, THEIRS), a.state(g, NOBODY)]
            return [a.state(target, OURS)], lost
        return outcomes

    last_col = [g for g in range(nr) if cr(g)[0] == cols - 1]

    def shoot(s: int) -> tuple[list[int], list[int]]:
        g = ours(s)
        if g is None or cr(g)[0] < cols - a.shoot_columns:
            return [], []
        return [a.we_scored], [a.state(h, o) for h in last_col for o in (THEIRS, NOBODY)]

    def clear(s: int) -> tuple[list[int], list[int]]:
        g = ours(s)
        if g is None or cr(g)[0] >= cols // 2:
            return [], []
        far = [h for h in range(nr) if cr(h)[0] >= cr(g)[0] + 2]
        return [a.state(h, NOBODY) for h in far], [a.state(h, THEIRS) for h in far]

    def hold(s: int) -> tuple[list[int], list[int]]:
        g = ours(s)
        return ([], []) if g is None else ([], [a.state(g, THEIRS), a.state(g, NOBODY)])

    def play(s: int) -> tuple[list[int], list[int]]:
        if s >= 3 * nr or a.owner_of_state(s) == OURS:
            return [], []
        return [t for t in range(a.n_states) if t != s], []

    out = [ActionTemplate(f"dribble {a.region_name(g)}", move(g, True)) for g in range(nr)]
    out += [ActionTemplate(f"pass {a.region_name(g)}", move(g, False)) for g in range(nr)]
    out += [ActionTemplate("shoot", shoot), ActionTemplate("clear", clear),
            ActionTemplate("hold", hold), ActionTemplate(PLAY, play)]
    return out


# ---- learning and solving --------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class SoccerModel:
    """A learned and solved soccer MDP.

    ``behaviour_values[s]`` -- what the observed play was worth from ``s`` (the Markov chain
    of the logs, same rewards); ``gain[s]`` -- how much the advised action beats it there,
    ``Q_b(s, advised) - V_b(s)`` with ``Q_b`` valued by the observed play afterwards (NaN
    where nothing is advised).
    """

    abstraction: SoccerAbstraction
    mdp: AbstractMDP
    solution: Solution
    behaviour_values: np.ndarray
    gain: np.ndarray
    games: int

    def advised(self) -> list[tuple[int, str, float]]:
        """``(state, action label, gain)`` for each ``ours`` state with advice, best gain first
        (ties in state order)."""
        rows = [(s, self.mdp.action_labels[int(self.solution.policy[s])], float(self.gain[s]))
                for s in range(self.mdp.n_states) if np.isfinite(self.gain[s])]
        return sorted(rows, key=lambda row: (-row[2], row[0]))


def rewards(a: SoccerAbstraction, scored: float = 1.0, conceded: float = -1.0) -> np.ndarray:
    """Reward for entering each abstract state: ``scored`` for we_scored, ``conceded`` for
    they_scored, 0 elsewhere."""
    r = np.zeros(a.n_states)
    r[a.we_scored], r[a.they_scored] = scored, conceded
    return r


def solve_soccer(a: SoccerAbstraction, counts: TransitionCounts, *, gamma: float = 0.95,
                 share: Share = "primary", templates: CompiledTemplates | None = None,
                 games: int = 0) -> SoccerModel:
    """Infer the MDP from ``counts``, solve it for the goal rewards, and value the advice."""
    compiled = templates if templates is not None else compile_templates(soccer_templates(a),
                                                                          a.n_states)
    mdp = infer_mdp(counts, compiled, share=share, state_labels=a.labels)
    reward = rewards(a)
    terminal = [a.we_scored, a.they_scored]
    play = mdp.action_labels.index(PLAY)
    # a state never observed (or never left) is worth nothing: no evidence either way
    solution = solve(mdp, reward, gamma=gamma, terminal=terminal, dead_end_value=0.0)
    # the observed play as a Markov chain, valued with the same rewards
    N = counts.counts.astype(np.float64)
    out = N.sum(axis=1)
    P = np.where(out[:, None] > 0, N / np.where(out > 0, out, 1.0)[:, None], 0.0)
    P[terminal] = 0.0
    v_b = np.linalg.solve(np.eye(a.n_states) - gamma * P, P @ reward)
    q_b = (mdp.T * (reward[None, None, :] + gamma * v_b[None, None, :])).sum(axis=2)
    gain = np.full(a.n_states, np.nan)
    for s in range(3 * a.n_regions):
        act = int(solution.policy[s])
        if s % 3 == OURS and act >= 0 and act != play:
            gain[s] = q_b[act, s] - v_b[s]
    return SoccerModel(a, mdp, solution, v_b, gain, games)


class SoccerLearner:
    """Accumulates transition counts game by game; :meth:`model` solves what it has."""

    def __init__(self, abstraction: SoccerAbstraction | None = None, *, gamma: float = 0.95,
                 share: Share = "primary") -> None:
        self.abstraction = abstraction or SoccerAbstraction()
        self.gamma, self.share = gamma, share
        self.templates = compile_templates(soccer_templates(self.abstraction),
                                           self.abstraction.n_states)
        self.counts = count_transitions(np.zeros(0, dtype=np.int64), self.abstraction.n_states)
        self.games = 0

    def add_states(self, states: np.ndarray) -> None:
        """Count one observed game (or part of one), given as abstract states."""
        self.counts = self.counts + count_game(self.abstraction, states)
        self.games += 1

    def add_tracks(self, tracks: RcgTracks, team: str | None = None) -> None:
        """Count one game's log, from ``team``'s point of view."""
        self.add_states(game_states(self.abstraction, tracks, team))

    def model(self, counts: TransitionCounts | None = None) -> SoccerModel:
        """The solved MDP of everything counted (plus ``counts``, if given)."""
        total = self.counts if counts is None else self.counts + counts
        return solve_soccer(self.abstraction, total, gamma=self.gamma, share=self.share,
                            templates=self.templates, games=self.games)


def learn_from_logs(paths: Iterable[str], team: str | None = None,
                    abstraction: SoccerAbstraction | None = None, *, gamma: float = 0.95,
                    share: Share = "primary") -> SoccerModel:
    """Read each game log (:func:`~domains.soccer.rcg_reader.read_rcg_tracks`; an
    :class:`~domains.soccer.rcg_reader.RcgError` names a bad file and line), learn, solve."""
    from domains.soccer.rcg_reader import read_rcg_tracks

    learner = SoccerLearner(abstraction, gamma=gamma, share=share)
    for path in paths:
        learner.add_tracks(read_rcg_tracks(path), team)
    return learner.model()
