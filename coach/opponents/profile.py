"""Profiles of soccer teams from their game logs: what the coach's opponent models see.

::

    python -m coach.opponents.profile short_pass long_ball ... [--games 10] [--against base]
        [--first-seed 1] [--set half_time=50 ...] [--free-kicks 200] [--workers 2]
        [--log-dir DIR] [--json]
    python -m coach.opponents.profile --logs DIR [--json]

Plays ``--games`` seeded games of each team (on the left) against
``--against`` (default ``base``), keeps every ``.rcg``, and reads from the
logs alone, as a coach would (:func:`profile_log`):

* **formation**: each player's mean own-frame position over ``play_on``
  (:func:`~coach.opponents.formation.learn_formation`), and the team's
  centroid;
* **pass length**: the ball's travel from a player's last kick to the next
  kick by a teammate, if at least :data:`MIN_PASS` (kicks are the players'
  kick counters in the log);
* **possession**: the share of ``play_on`` shows in which the team kicked
  the ball last;
* **line height**: the mean own-frame x of the deepest outfield player
  during ``play_on`` (metres from the centre line; own goal at -52.5);
* **set-play movement**: at the other side's set plays (kick-off excluded),
  how the defenders' outfield players moved in the ``delta`` cycles after the
  kick (:func:`~coach.opponents.setplay.set_plays_from_log`): metres toward
  their own goal and toward the ball, and the share then within
  :data:`MARKING` of an attacker; and the S3 movement model the naive-Bayes posterior picks over the
  pooled set plays (:func:`~coach.opponents.recognition.recognise`);
* **goals** for and against.

In open play ``base`` earns about one set play in 1000 cycles, too few to
see a team's set-play movement; ``--free-kicks N`` has the trainer give
``--against`` a free kick every ``N`` steps at :data:`FREE_KICK_SPOTS` in turn
(:func:`free_kick_script`), so each team defends some ten set plays a game.

``--logs DIR`` profiles the games a previous run left in ``DIR`` (one
sub-directory per game, named ``TEAM-SEED``).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from coach.opponents.formation import assign_roles, learn_formation, own_frame
from coach.opponents.models import standard_models
from coach.opponents.recognition import recognise
from coach.opponents.setplay import SET_PLAY_MODES, SetPlay, set_plays_from_log
from domains.soccer.rcg_reader import RcgLog, read_rcg

#: a ball kicked on to a teammate travels at least this far (m) to count as a pass: shorter
#: ones are balls contested or handed over at close quarters
MIN_PASS = 5.0
#: a defender this near an attacker (m) is marking him
MARKING = 3.0
#: the set plays profiled: all but the kick-off (its defenders stand outside the centre circle)
PROFILED_SET_PLAYS = tuple(m for m in SET_PLAY_MODES if m != "kick_off")
#: where the trainer puts the ball for the other side's scripted free kicks (``--free-kicks``):
#: metres in the profiled team's own frame (its goal at x = -52.5), midfield and its third in turn
FREE_KICK_SPOTS = ((-30.0, -12.0), (-12.0, -8.0), (-26.0, 0.0), (-20.0, 20.0), (-34.0, 10.0),
                   (-8.0, 8.0), (-36.0, -20.0), (-16.0, -24.0))
#: the first scripted free kick comes this many steps into the game (after the kick-off)
FIRST_FREE_KICK = 150


@dataclass
class GameProfile:
    """One team in one game (see the module docstring); lengths in metres, own frame."""

    side: str
    team: str
    formation: list[list[float]]
    centroid: list[float]
    passes: list[float]
    possession: float
    line_height: float
    set_play_goal: list[float] = field(default_factory=list)
    set_play_ball: list[float] = field(default_factory=list)
    set_play_marking: list[float] = field(default_factory=list)
    goals_for: int = 0
    goals_against: int = 0


def _side_slice(side: str) -> slice:
    return slice(0, 11) if side == "l" else slice(11, 22)


def kicks(log: RcgLog) -> list[tuple[int, int, np.ndarray]]:
    """(show index, player 0..21, ball position before the kick) for every kick in ``log``,
    from the players' kick counters."""
    counts = np.array([[p.counts[0] for p in show.players] for show in log.shows])
    ball = np.array([show.ball[0:2] for show in log.shows])
    out = []
    for k, i in zip(*np.nonzero(np.diff(counts, axis=0) > 0), strict=True):
        out.append((int(k) + 1, int(i), ball[k]))
    return out


def _passes_and_possession(log: RcgLog, modes: np.ndarray, side: str) -> tuple[list[float], float]:
    team = _side_slice(side)
    passes: list[float] = []
    runs: list[list[Any]] = []  # a player's kicks in a row: first show, last show, kicker, point
    for k, i, at in kicks(log):
        if runs and runs[-1][2] == i:
            runs[-1][1], runs[-1][3] = k, at
        else:
            runs.append([k, k, i, at])
    last = np.full(len(modes), -1)
    for (_, end_a, a, at_a), (start_b, _, b, at_b) in zip(runs, runs[1:], strict=False):
        if team.start <= a < team.stop and team.start <= b < team.stop and (modes[end_a + 1:start_b + 1] == "play_on").all():
            length = float(np.hypot(*(at_b - at_a)))
            if length >= MIN_PASS:
                passes.append(length)
    for k, _, a, _ in runs:
        last[k:] = a
    on = (modes == "play_on") & (last >= 0)
    mine = on & (last >= team.start) & (last < team.stop)
    return passes, float(mine.sum() / on.sum()) if on.any() else float("nan")


def _set_play_movement(play: SetPlay) -> tuple[float, float, float]:
    """Mean over the outfield defenders: (m toward own goal, m toward the ball at the
    observation, the share within :data:`MARKING` of an attacker at the observation)."""
    assert play.observed is not None
    start, end = play.opponents[1:], play.observed[1:]
    move = end - start

    def toward(points: np.ndarray) -> float:
        d = points - start
        n = np.linalg.norm(d, axis=1, keepdims=True)
        unit = np.divide(d, n, out=np.zeros_like(d), where=n > 1e-6)
        return float(np.mean(np.sum(move * unit, axis=1)))

    goal = np.broadcast_to(play.goal, start.shape)
    ball = np.broadcast_to(play.ball[-1], start.shape)
    apart = np.linalg.norm(end[:, None] - play.attacker_path[-1][None], axis=2).min(axis=1)
    return toward(goal), toward(ball), float(np.mean(apart < MARKING))


def profile_log(log: RcgLog, side: str, delta: int = 10) -> tuple[GameProfile, list[SetPlay]]:
    """The ``side`` team's profile in one game, and the other side's set plays it defended."""
    a = log.arrays()
    modes = a["play_mode"]
    form = learn_formation(log, side)
    on = modes == "play_on"
    pos = own_frame(a["pos"][on][:, _side_slice(side)], side)
    line = float(np.mean(np.min(pos[:, 1:, 0], axis=1))) if on.any() else float("nan")
    passes, possession = _passes_and_possession(log, modes, side)
    plays = set_plays_from_log(log, side, delta, PROFILED_SET_PLAYS)
    moves = [_set_play_movement(p) for p in plays]
    team = log.teams[-1] if log.teams else None
    names = (team.left, team.right) if team else ("?", "?")
    score = (team.score_l, team.score_r) if team else (0, 0)
    me = 0 if side == "l" else 1
    prof = GameProfile(
        side=side, team=names[me], formation=form.home.round(2).tolist(),
        centroid=np.nanmean(form.home[1:], axis=0).round(2).tolist(), passes=passes,
        possession=possession, line_height=line,
        set_play_goal=[m[0] for m in moves], set_play_ball=[m[1] for m in moves],
        set_play_marking=[m[2] for m in moves], goals_for=score[me], goals_against=score[1 - me])
    return prof, plays


def nearest_shape(home: np.ndarray, shapes: Sequence[str] = ("4-4-2", "4-3-3", "3-5-2", "5-3-2")
                  ) -> tuple[str, dict[str, float]]:
    """Which of the player library's formations the outfield players' mean positions
    ``home[1:]`` (own frame) resemble most: both centred on their centroids and matched
    role to player (:func:`~coach.opponents.formation.assign_roles`); the name and every
    formation's RMS distance (m)."""
    from domains.soccer.player.formation import formation

    players = np.asarray(home, dtype=float)[1:]
    players = players - players.mean(axis=0)
    rms = {}
    for name in shapes:
        f = formation(name)
        template = np.array([f.home(u, 0.0, 0.0) for u in range(2, 12)])
        rms[name] = round(assign_roles(players, template - template.mean(axis=0)).rms, 2)
    return min(rms, key=rms.__getitem__), rms


def summarise(games: Sequence[GameProfile], plays: Sequence[SetPlay]) -> dict[str, Any]:
    """One team over several games: means (pass length and set-play movement pooled over
    all passes and set plays), the S3 model recognised from the pooled set plays."""
    def mean(xs: Sequence[float]) -> float:
        return round(float(np.mean(xs)), 3) if len(xs) else float("nan")

    passes = [p for g in games for p in g.passes]
    formation = np.mean([g.formation for g in games], axis=0)
    side = games[0].side
    out: dict[str, Any] = {
        "team": games[0].team, "games": len(games),
        "formation": formation.round(2).tolist(),
        "centroid": np.mean([g.centroid for g in games], axis=0).round(2).tolist(),
        "shape": nearest_shape(formation)[0], "shape_rms": nearest_shape(formation)[1],
        "passes": len(passes), "pass_length": mean(passes),
        "possession": mean([g.possession for g in games]),
        "line_height": mean([g.line_height for g in games]),
        "set_plays": len(plays),
        "set_play_goal": mean([x for g in games for x in g.set_play_goal]),
        "set_play_ball": mean([x for g in games for x in g.set_play_ball]),
        "set_play_marking": mean([x for g in games for x in g.set_play_marking]),
        "goals_for": mean([g.goals_for for g in games]),
        "goals_against": mean([g.goals_against for g in games]),
    }
    if plays:
        post = recognise(standard_models(own_frame(formation, side)), plays)
        out["recognised"] = post.recognised
        out["posterior"] = {k: round(v, 4) for k, v in post.posterior.items()}
    else:
        out["recognised"], out["posterior"] = None, {}
    return out


def free_kick_script(every: int, steps: int, taker: str = "r") -> str:
    """A trainer script (JSON lines, :mod:`domains.soccer.script`) that gives side ``taker``
    a free kick every ``every`` steps from :data:`FIRST_FREE_KICK` to ``steps``, the ball
    stopped at :data:`FREE_KICK_SPOTS` in turn (in the defending side's own frame)."""
    if every < 1:
        raise ValueError(f"free kicks every {every} steps: must be at least 1")
    flip = 1.0 if taker == "r" else -1.0  # the defenders' own frame to the server's
    lines = []
    for k, cycle in enumerate(range(FIRST_FREE_KICK, steps, every)):
        x, y = FREE_KICK_SPOTS[k % len(FREE_KICK_SPOTS)]
        lines.append(json.dumps({"cycle": cycle, "trainer": [
            f"(move (ball) {flip * x:g} {flip * y:g} 0 0 0)", f"(change_mode free_kick_{taker})"]}))
    return "".join(line + "\n" for line in lines)


def play_and_log(team: str, against: str, seed: int, world: dict[str, Any], log_dir: str
                 ) -> str:
    """One game of ``team`` (left) against ``against``, logged in ``log_dir``; the rcg's path."""
    from domains.soccer.cli import match_config
    from mpades.config import parse_config
    from mpades.runner import run

    out = Path(log_dir)
    out.mkdir(parents=True, exist_ok=True)
    run(parse_config(match_config(team, against, seed=seed,
                                  world={**world, "log_dir": str(out)})), out)
    return str(next(out.glob("*.rcg*")))


def profile_teams(teams: Sequence[str], games: int, log_dir: str | Path, *, against: str = "base",
                  first_seed: int = 1, world: dict[str, Any] | None = None, workers: int = 1,
                  delta: int = 10, free_kicks: int = 0) -> dict[str, dict[str, Any]]:
    """Play ``games`` seeded games of each team against ``against`` (logs kept under
    ``log_dir/TEAM-SEED``) and summarise each team from its logs; ``free_kicks`` > 0 gives
    ``against`` a scripted free kick every that many steps (:func:`free_kick_script`)."""
    world = dict(world or {})
    if free_kicks:
        cycles = 2 * 10 * int(world.get("half_time", 300))  # 100 ms cycles, two halves
        script = Path(log_dir) / "free_kicks.jsonl"
        script.parent.mkdir(parents=True, exist_ok=True)
        script.write_text(free_kick_script(free_kicks, 2 * cycles), encoding="utf-8")
        world["script"] = str(script.resolve())
    jobs = [(t, s) for t in teams for s in range(first_seed, first_seed + games)]
    args = ([t for t, _ in jobs], [against] * len(jobs), [s for _, s in jobs],
            [world] * len(jobs), [str(Path(log_dir) / f"{t}-{s}") for t, s in jobs])
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            paths = list(pool.map(play_and_log, *args))
    else:
        paths = [play_and_log(*job) for job in zip(*args, strict=True)]
    by_team: dict[str, list[str]] = {}
    for (t, _), path in zip(jobs, paths, strict=True):
        by_team.setdefault(t, []).append(path)
    return {t: profile_paths(p, "l", delta) for t, p in by_team.items()}


def profile_paths(paths: Sequence[str | Path], side: str, delta: int = 10) -> dict[str, Any]:
    """Summarise the ``side`` team over the games logged in ``paths``."""
    games, plays = [], []
    for path in paths:
        g, p = profile_log(read_rcg(path), side, delta)
        games.append(g)
        plays += p
    return summarise(games, plays)


def profile_dir(root: str | Path, side: str = "l", delta: int = 10) -> dict[str, dict[str, Any]]:
    """Summaries of the games under ``root`` (sub-directories ``TEAM-SEED``), by team."""
    by_team: dict[str, list[Path]] = {}
    for d in sorted(Path(root).iterdir()):
        logs = sorted(d.glob("*.rcg*")) if d.is_dir() else []
        if logs:
            by_team.setdefault(d.name.rpartition("-")[0] or d.name, []).append(logs[0])
    if not by_team:
        raise ValueError(f"{root}: no game directories with an .rcg log")
    return {t: profile_paths(p, side, delta) for t, p in by_team.items()}


def table(profiles: dict[str, dict[str, Any]]) -> str:
    """A Markdown table of the summaries."""
    rows = ["| team | games | nearest shape | centroid x, y | pass length (m) | passes | possession | line height |"
            " set plays | to own goal (m) | to ball (m) | marking | recognised | goals for - against |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for t, p in profiles.items():
        rows.append(
            f"| `{t}` | {p['games']} | {p['shape']} | {p['centroid'][0]:+.1f}, {p['centroid'][1]:+.1f} | "
            f"{p['pass_length']:.1f} | {p['passes']} | {100 * p['possession']:.0f} % | "
            f"{p['line_height']:+.1f} | {p['set_plays']} | {p['set_play_goal']:+.2f} | "
            f"{p['set_play_ball']:+.2f} | {100 * p['set_play_marking']:.0f} % | {p['recognised']} | "
            f"{p['goals_for']:.1f} - {p['goals_against']:.1f} |")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    from domains.soccer.params import ParamError, parse_assignments

    p = argparse.ArgumentParser(prog="python -m coach.opponents.profile",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("teams", nargs="*")
    p.add_argument("--against", default="base")
    p.add_argument("--games", type=int, default=10)
    p.add_argument("--first-seed", type=int, default=1)
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--delta", type=int, default=10, help="cycles from a set play's kick to its observation")
    p.add_argument("--set", action="append", default=[], metavar="K=V")
    p.add_argument("--free-kicks", type=int, default=0, metavar="N",
                   help="the trainer gives --against a free kick every N steps (0: none)")
    p.add_argument("--log-dir", default="profile-logs", help="where the games' logs go")
    p.add_argument("--logs", help="profile the games already logged under this directory")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    if args.games < 1 or args.delta < 1 or args.free_kicks < 0:
        p.error("--games and --delta must be at least 1, --free-kicks at least 0")
    if not args.teams and not args.logs:
        p.error("name the teams to play, or --logs DIR")
    try:
        world = parse_assignments(args.set)
        out = (profile_dir(args.logs, delta=args.delta) if args.logs else
               profile_teams(args.teams, args.games, args.log_dir, against=args.against,
                             first_seed=args.first_seed, world=world, workers=args.workers,
                             delta=args.delta, free_kicks=args.free_kicks))
    except (ParamError, ValueError) as exc:
        p.error(str(exc))
    print(json.dumps(out, indent=2) if args.json else table(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())

