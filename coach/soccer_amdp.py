"""The ``amdp`` online coach (study S2 in soccer) and ``mpades soccer advise``.

:class:`AmdpCoach` learns the soccer abstract MDP (:mod:`coach.amdp.soccer`) before the
game from stored logs (``logs``: paths or glob patterns of .rcg files; ``corpus``: learning
games played on demand and cached, :mod:`coach.soccer_corpus`) and, unless ``online`` is
false, during the game from what its ``see_global`` has shown it so far; every ``relearn`` cycles it solves again
and sends the advice (:mod:`coach.amdp.soccer_clang`) that changed: new or changed rules
defined and turned on, rules no longer advised turned off, the most valuable first.  It
sends one message at a time and lets the server's channel pace it: a message refused
because its type's window allowance is used up is sent again in the next window.

``mpades soccer advise LOG.rcg [LOG.rcg ...] [--team NAME] [--out FILE]`` prints, one per
line, the CLang messages this coach would send after learning from those logs, each parsed
and pushed through the coach channel's accept logic first -- the channel as the first log's
header describes it (its ``clang_*`` server parameters).
"""

from __future__ import annotations

import argparse
import glob
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from coach.amdp.soccer import SoccerAbstraction, SoccerLearner, count_game
from coach.amdp.soccer_clang import check_messages, pack_messages, rules
from coach.soccer_corpus import Corpus, corpus_logs
from domains.soccer.clang.channel import ChannelLimits, limits_from_params
from domains.soccer.teams.coach_sensing import SensingCoach
from mpades.agent import AgentSetup, ThinkContext


def _log_paths(logs: str | Sequence[str]) -> list[str]:
    patterns = [logs] if isinstance(logs, str) else list(logs)
    out: list[str] = []
    for pattern in patterns:
        found = sorted(glob.glob(pattern))
        out += found if found else [pattern]  # a missing file is reported by the reader
    return out


class AmdpCoach(SensingCoach):
    """Learns from stored logs and from the game it watches; advises at the channel's pace."""

    def __init__(self, team: str | None = None, logs: str | Sequence[str] = (),
                 log_team: str | None = None, columns: int = 6, rows: int = 3,
                 gamma: float = 0.95, relearn: int = 300, min_gain: float = 0.0,
                 max_rules: int | None = None, corpus: dict[str, Any] | None = None,
                 online: bool = True, **params: Any) -> None:
        self.team = team
        self.log_paths = _log_paths(logs)
        self.corpus = Corpus(**corpus) if corpus is not None else None
        self.online = bool(online)
        self.log_team = log_team
        self.learner = SoccerLearner(SoccerAbstraction(columns=columns, rows=rows), gamma=gamma)
        self.relearn, self.min_gain, self.max_rules = int(relearn), float(min_gain), max_rules
        self.limits = ChannelLimits()
        self.eye_sent = False
        self.rows: list[tuple[int, np.ndarray, np.ndarray, str]] = []
        self.queue: list[str] = []
        self.waiting: str | None = None  # sent, no reply yet
        self.hold_until = 0
        self.last_learn: int | None = None
        self.sent_rules: dict[str, str] = {}  # rule id -> its definerule token, as said
        self.defined: set[int] = set()
        self.stats = {"accepted": 0, "refused": 0, "relearned": 0, "observed": 0, "rules": 0,
                      "games": 0}

    def setup(self, ctx: AgentSetup) -> None:
        super().setup(ctx)
        from domains.soccer.rcg_reader import read_rcg_tracks

        paths = list(self.log_paths)
        if self.corpus is not None:
            paths += corpus_logs(self.corpus)
        for path in paths:
            tracks = read_rcg_tracks(path)
            name = self.log_team or self.team
            self.learner.add_tracks(tracks, name if name in tracks.teams else None)

    # ---- sensing ----------------------------------------------------------------------------
    def _see(self, msg: dict[str, Any]) -> None:
        ball = np.zeros(2)
        pos = np.full((22, 2), 1e3)  # players not seen are far from everything
        for obj in msg["objects"]:
            if obj["name"] == "b":
                ball[:] = obj["x"], obj["y"]
            elif obj["name"] == "p":
                k = obj["unum"] - 1 + (0 if obj["team"] == self.team else 11)
                pos[k] = obj["x"], obj["y"]
        if self.side == "r":  # see_global is in the left team's frame, like the logs
            ball, pos = -ball, np.where(pos < 1e3, -pos, pos)
        self.rows.append((int(msg["time"]), ball, pos, self.play_mode))
        self.stats["observed"] += 1

    def server_params(self, params: dict[str, Any]) -> None:
        """Take the coach channel's limits from the server's parameters."""
        self.limits = limits_from_params(params)

    def _reply(self, msg: dict[str, Any], now: int) -> None:
        if msg["type"] == "ok" and msg.get("what") == "say" and self.waiting is not None:
            self.stats["accepted"] += 1
            self.waiting = None
        elif msg["type"] == "error" and self.waiting is not None:
            reason = str(msg.get("message", ""))
            if reason.startswith("said_too_many_"):
                self.queue.insert(0, self.waiting)
                window = (now - self.limits.window_start) // self.limits.window + 1
                self.hold_until = self.limits.window_start + window * self.limits.window
            else:
                self.stats["refused"] += 1
            self.waiting = None

    # ---- learning and advising ------------------------------------------------------------------
    def _observed_states(self) -> np.ndarray:
        times = np.array([r[0] for r in self.rows], dtype=np.int64)
        ball = np.array([r[1] for r in self.rows])
        pos = np.array([r[2] for r in self.rows])
        modes = np.array([r[3] for r in self.rows], dtype=object)
        return self.learner.abstraction.abstract_sequence(ball, pos, modes, times, self.side or "l")

    def _advise(self) -> None:
        a = self.learner.abstraction
        extra = count_game(a, self._observed_states()) if self.rows and self.online else None
        model = self.learner.model(extra)
        chosen = [r for r in rules(model) if r.gain > self.min_gain][:self.max_rules]
        wanted = {r.rule_id: r.definerule for r in chosen}
        changed = [r for r in chosen if self.sent_rules.get(r.rule_id) != r.definerule]
        dropped = sorted(set(self.sent_rules) - set(wanted))
        self.queue = pack_messages(a, changed, self.limits, defined=self.defined, off=dropped)
        self.sent_rules = {k: v for k, v in {**self.sent_rules, **wanted}.items()
                           if k not in dropped}
        self.stats["relearned"] += 1
        self.stats["rules"] = len(self.sent_rules)
        self.stats["games"] = self.learner.games

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        now = self.rows[-1][0] if self.rows else 0
        for msg in self.sensed(sensation):
            kind = msg.get("type")
            if kind == "see_global":
                self._see(msg)
                now = int(msg["time"])
            elif kind in ("ok", "error"):
                self._reply(msg, now)
        if not self.eye_sent:
            ctx.act("(eye on)")
            self.eye_sent = True
        if self.last_learn is None or (self.online and now - self.last_learn >= self.relearn):
            if self.last_learn is None or self.play_mode == "play_on":
                self._advise()
                self.last_learn = now
        if self.waiting is None and self.queue and now >= self.hold_until:
            self.waiting = self.queue.pop(0)
            ctx.act(f"(say {self.waiting})")
        for name, value in self.stats.items():
            ctx.metric(name, value)


# ---- mpades soccer advise --------------------------------------------------------------------
def register_advise(ssub: argparse._SubParsersAction) -> None:
    """Add ``advise`` to ``mpades soccer``."""
    p = ssub.add_parser("advise", help="learn the abstract MDP from game logs and print the "
                        "CLang advice the amdp coach would send, one message per line")
    p.add_argument("logs", nargs="+", metavar="LOG.rcg", help="game logs (rcg v4-v6, ours or "
                   "rcssserver's, plain or gzipped)")
    p.add_argument("--team", help="the team to advise (default: each game's left team)")
    p.add_argument("--out", help="write the messages to FILE instead of printing them")
    p.add_argument("--png", help="also draw the advice on the field (region arrows) to FILE")
    p.add_argument("--columns", type=int, default=6, help="grid columns (default 6)")
    p.add_argument("--rows", type=int, default=3, help="grid rows (default 3)")
    p.add_argument("--gamma", type=float, default=0.95, help="discount (default 0.95)")
    p.add_argument("--min-gain", type=float, default=0.0,
                   help="leave out advice whose value gain is at most this (default 0)")
    p.set_defaults(func=cmd_advise)


def cmd_advise(args: argparse.Namespace) -> int:
    """``mpades soccer advise``: learn from the logs, check the messages, print them."""
    from domains.soccer.rcg_reader import RcgError, read_rcg_tracks
    from mpades.cli import UserError

    try:
        learner = SoccerLearner(SoccerAbstraction(columns=args.columns, rows=args.rows),
                                gamma=args.gamma)
        limits: ChannelLimits | None = None
        for path in args.logs:
            tracks = read_rcg_tracks(path)
            learner.add_tracks(tracks, args.team)
            if limits is None:  # the channel of the first game's server
                limits = limits_from_params(tracks.server_params)
        model = learner.model()
    except (RcgError, ValueError) as exc:
        raise UserError(str(exc)) from None
    assert limits is not None
    chosen = [r for r in rules(model) if r.gain > args.min_gain]
    messages = pack_messages(model.abstraction, chosen, limits)
    check_messages(messages, limits)
    if args.png:
        from coach.amdp.soccer_figure import render_advice

        render_advice(model, args.png, advice=chosen)
    text = "".join(m + "\n" for m in messages)
    if args.out:
        Path(args.out).write_text(text)
        print(f"{len(messages)} messages ({len(chosen)} rules from {learner.games} games) "
              f"-> {args.out}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0
