"""Hearing: what players and online coaches hear (``audio.cpp``, ``AudioSenderPlayerv8``).

The world calls, as the server does:

* :meth:`Audio.say` when a player's ``(say MSG)`` arrives: a message longer than
  ``say_msg_size`` (10) is silently dropped; otherwise the say count goes up,
  the online coaches hear it at once (``(hear T (p "TEAM" UNUM) "MSG")``), and
  every enabled player within ``audio_cut_dist`` (50 m) whose ear is on for the
  speaker's side keeps it for the next cycle (the speaker keeps it as ``self``);
* :meth:`Audio.referee` when the referee speaks (heard at once by everybody);
* :meth:`Audio.coach_message` when the online coach's channel delivers a
  message (freeform or CLang) to its team (heard at once; a player that did not
  announce a CLang version range containing the message's gets
  ``(unsupported_clang)``); :meth:`Audio.trainer_say` for the trainer's ``(say MSG)``
  (players hear ``coach`` at the next cycle, online coaches ``referee`` at once);
* :meth:`Audio.update_capacity` in the step (``Player::updateCapacity``);
* :meth:`Audio.deliver` after the step for each player: messages heard at once
  since the last call, then — the ``newCycle`` of the v8 sender, sent right after
  ``sense_body`` on the server — the trainer's, its own, and the other players'
  cached messages.  Players' messages are taken one at a time, the ``attentionto``
  target's first, otherwise a random one; each is heard in full while the
  capacity from that team (``hear_max``/``hear_inc``/``hear_decay``, separate for
  teammates and opponents) lasts and the ear is ``complete`` for that side, else
  in the partial form ``(hear T our UNUM)`` / ``(hear T opp)`` when the ear is
  ``partial`` for it (off by default);
* :meth:`Audio.deliver_coach` for each online coach (set ``coach_listening[side]`` while
  that coach is connected: nothing is kept for an absent coach).

The structured hear messages are documented in :mod:`domains.soccer.protocol.parse`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.server.angles import RAD2DEG, normalize
from domains.soccer.server.state import C_SAY, LEFT, N_PLAYERS, N_TEAM, RIGHT, GameState

__all__ = ["Audio", "clang_supported", "message_versions"]


def message_versions(payload: str) -> tuple[int, int]:
    """(min, max) CLang versions of a coach message, as the server's parser sets them.

    Freeform and define messages are ``(8, 7)`` (heard by clients supporting 7 or 8),
    meta/info/advice ``7``, everything else (rule, delete) ``8``.  The server refines this
    by the constructs inside a message; this takes the message's kind only.
    """
    head = payload.lstrip("( ").split(None, 1)[0].rstrip(")") if payload.strip() else ""
    if head in ("freeform", "define", "unsupported_clang"):
        return 8, 7
    if head in ("meta", "info", "advice"):
        return 7, 7
    return 8, 8


def clang_supported(msg: tuple[int, int], client: tuple[int, int]) -> bool:
    """``clang::Msg::isSupported``: can a client announcing ``(clang (ver MIN MAX))`` hear it?"""
    m_min, m_max = msg
    c_min, c_max = client
    if m_min >= m_max:
        return (c_min <= m_max <= c_max) or (c_min <= m_min <= c_max)
    return c_min <= m_min and c_max >= m_max


@dataclass
class _Ear:
    """One listener's ear settings (``AudioSenderPlayerv8``: complete on, partial off)."""

    complete: dict[int, bool] = field(default_factory=lambda: {LEFT: True, RIGHT: True})
    partial: dict[int, bool] = field(default_factory=lambda: {LEFT: False, RIGHT: False})


class Audio:
    """Every player's and online coach's hearing (see the module docstring)."""

    def __init__(self, params: ServerParams, state: GameState, rng: np.random.Generator) -> None:
        self.params = params
        self.state = state
        self.rng = rng
        hear_max = params.hear_max
        #: hear capacity per player from teammates and from opponents
        self.capacity_our = np.full(N_PLAYERS, hear_max, dtype=np.int64)
        self.capacity_opp = np.full(N_PLAYERS, hear_max, dtype=np.int64)
        self.ears = [_Ear() for _ in range(N_PLAYERS)]
        #: announced CLang version range per player ((0, 0) until ``(clang (ver MIN MAX))``)
        self.clang = [(0, 0)] * N_PLAYERS
        self._now: list[list[dict[str, Any]]] = [[] for _ in range(N_PLAYERS)]
        self._trainer: list[list[str]] = [[] for _ in range(N_PLAYERS)]
        self._self: list[list[str]] = [[] for _ in range(N_PLAYERS)]
        self._players: list[list[tuple[int, str]]] = [[] for _ in range(N_PLAYERS)]
        self._coach: dict[int, list[dict[str, Any]]] = {LEFT: [], RIGHT: []}
        #: whether each side's online coach is connected (only then is anything kept for it)
        self.coach_listening = {LEFT: False, RIGHT: False}

    # ---- settings ----------------------------------------------------------------------------

    def ear(self, i: int, on: bool, side: int | None = None, mode: str | None = None) -> None:
        """``(ear (on|off[ TEAM][ partial|complete]))``: ``side`` is the absolute side the
        TEAM names (``None``: both), ``mode`` ``"partial"``, ``"complete"`` or ``None`` (both)."""
        if mode not in (None, "partial", "complete"):
            raise ValueError(f"ear: mode must be partial, complete or None, got {mode!r}")
        ear = self.ears[i]
        for s in (LEFT, RIGHT) if side is None else (side,):
            if mode != "partial":
                ear.complete[s] = on
            if mode != "complete":
                ear.partial[s] = on

    def set_clang(self, i: int, min_ver: int, max_ver: int) -> None:
        """``(clang (ver MIN MAX))``: the CLang versions player ``i`` understands."""
        self.clang[i] = (min_ver, max_ver)

    # ---- what is said -----------------------------------------------------------------------------

    def say(self, i: int, message: str) -> bool:
        """Player ``i`` says ``message`` now; False (and nothing happens) when it is too long."""
        s = self.state
        if len(message) > self.params.say_msg_size:
            return False
        s.counts[i, C_SAY] += 1
        side = LEFT if i < N_TEAM else RIGHT
        for coach_side, queue in self._coach.items():
            if not self.coach_listening[coach_side]:
                continue
            team = self._team_name(i, coach_side)
            queue.append({"type": "hear", "time": s.time, "sender": "player", "team": team,
                          "unum": i % N_TEAM + 1, "goalie": bool(s.goalie[i]), "message": message})
        cut2 = self.params.audio_cut_dist ** 2
        d = s.pos[:N_PLAYERS] - s.pos[i]
        near = (d[:, 0] ** 2 + d[:, 1] ** 2 <= cut2) & s.enabled
        for j in np.flatnonzero(near).tolist():
            if j == i:
                self._self[j].append(message)
            elif self.ears[j].complete[side] or self.ears[j].partial[side]:
                self._players[j].append((i, message))
        return True

    def referee(self, message: str) -> dict[str, Any]:
        """The referee says ``message`` (a play mode, ``goal_l_1``, ``yellow_card_l_5`` ...):
        every enabled player and both online coaches hear it at once.  Returns the hear."""
        s = self.state
        hear = {"type": "hear", "time": s.time, "sender": "referee", "message": message}
        for j in np.flatnonzero(s.enabled).tolist():
            self._now[j].append(hear)
        for coach_side, queue in self._coach.items():
            if self.coach_listening[coach_side]:
                queue.append(hear)
        return hear

    def trainer_say(self, message: str) -> None:
        """The trainer's ``(say MSG)``: players hear ``coach`` next cycle, coaches ``referee`` now."""
        for j in np.flatnonzero(self.state.enabled).tolist():
            self._trainer[j].append(message)
        for coach_side, queue in self._coach.items():
            if self.coach_listening[coach_side]:
                queue.append({"type": "hear", "time": self.state.time, "sender": "referee", "message": message})

    def coach_message(self, side: int, payload: str) -> None:
        """The online coach of ``side`` is heard by its team: ``payload`` is the CLang
        message as delivered (``(freeform "text")``, ``(info ...)``, ...)."""
        s = self.state
        sender = "online_coach_left" if side == LEFT else "online_coach_right"
        versions = message_versions(payload)
        text = payload.strip()
        if text.startswith("(freeform"):
            start, end = text.index('"') + 1, text.rindex('"')
            heard = {"type": "hear", "time": s.time, "sender": sender, "kind": "freeform",
                     "message": text[start:end]}
        else:
            heard = {"type": "hear", "time": s.time, "sender": sender, "kind": "clang", "message": text}
        unsupported = {"type": "hear", "time": s.time, "sender": sender, "kind": "unsupported_clang",
                       "message": None}
        team = range(N_TEAM) if side == LEFT else range(N_TEAM, N_PLAYERS)
        for j in team:
            if s.enabled[j]:
                self._now[j].append(heard if clang_supported(versions, self.clang[j]) else unsupported)

    # ---- the cycle ---------------------------------------------------------------------------------

    def update_capacity(self) -> None:
        """``Player::updateCapacity`` in the step: capacities grow by hear_inc up to hear_max."""
        hear_max, inc = self.params.hear_max, self.params.hear_inc
        np.minimum(self.capacity_our + inc, hear_max, out=self.capacity_our)
        np.minimum(self.capacity_opp + inc, hear_max, out=self.capacity_opp)

    def deliver(self, i: int) -> list[dict[str, Any]]:
        """What player ``i`` hears now (call once per cycle after the step), in the server's order."""
        s = self.state
        out, self._now[i] = self._now[i], []
        t = s.time
        if not s.enabled[i]:
            self._trainer[i], self._self[i], self._players[i] = [], [], []
            return out
        for message in self._trainer[i]:
            out.append({"type": "hear", "time": t, "sender": "coach", "message": message})
        for message in self._self[i]:
            out.append({"type": "hear", "time": t, "sender": "self", "message": message})
        self._trainer[i], self._self[i] = [], []
        pending, self._players[i] = self._players[i], []
        focus = int(s.attention[i])
        decay = self.params.hear_decay
        my_side = LEFT if i < N_TEAM else RIGHT
        ear = self.ears[i]
        partial = ear.partial[LEFT] or ear.partial[RIGHT]
        while pending:
            if not partial and self.capacity_our[i] < decay and self.capacity_opp[i] < decay:
                break  # nothing more can be heard, in full or in part
            k = self._pick(pending, focus)
            j, message = pending.pop(k)
            side = LEFT if j < N_TEAM else RIGHT
            ours = side == my_side
            capacity = self.capacity_our if ours else self.capacity_opp
            if capacity[i] >= decay:
                if ear.complete[side]:
                    dx, dy = (s.pos[j] - s.pos[i]).tolist()
                    th = 0.0 if dx == 0.0 and dy == 0.0 else math.atan2(dy, dx)
                    direction = int(normalize(th - float(s.body_committed[i])) * RAD2DEG)
                    if ours:
                        out.append({"type": "hear", "time": t, "sender": "our", "dir": direction,
                                    "unum": j % N_TEAM + 1, "message": message})
                    else:
                        out.append({"type": "hear", "time": t, "sender": "opp", "dir": direction,
                                    "message": message})
                    capacity[i] -= decay
            elif ear.partial[side]:
                if ours:
                    out.append({"type": "hear", "time": t, "sender": "our", "dir": None,
                                "unum": j % N_TEAM + 1, "message": None})
                else:
                    out.append({"type": "hear", "time": t, "sender": "opp", "dir": None, "message": None})
        return out

    def deliver_coach(self, side: int) -> list[dict[str, Any]]:
        """What the online coach of ``side`` heard since the last call."""
        out, self._coach[side] = self._coach[side], []
        return out

    # ---- helpers --------------------------------------------------------------------------------------

    def _pick(self, pending: list[tuple[int, str]], focus: int) -> int:
        """The next message: one of the attention target's if any, else a random one."""
        if focus >= 0:
            mine = [k for k, (j, _) in enumerate(pending) if j == focus]
            if mine:
                return mine[0] if len(mine) == 1 else mine[int(self.rng.random() * len(mine))]
        return 0 if len(pending) == 1 else int(self.rng.random() * len(pending))

    def _team_name(self, i: int, coach_side: int) -> str | None:
        """Player ``i``'s team name as the coach of ``coach_side`` hears it (fixed for opponents)."""
        k = 0 if i < N_TEAM else 1
        name = self.state.team_names[k]
        if (LEFT if k == 0 else RIGHT) != coach_side:
            fixed = self.params.fixed_teamname_l if k == 0 else self.params.fixed_teamname_r
            name = fixed or name
        return name
