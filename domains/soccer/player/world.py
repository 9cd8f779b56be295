"""The world model: what one player believes, built from its sensations only.

:meth:`WorldModel.update` takes one sensation (the list of messages of one
cycle, text or structured data) and keeps

* **self** (:attr:`WorldModel.me`): position and face from each ``see``
  (:mod:`~domains.soccer.player.localize`), otherwise dead-reckoned from the
  velocity ``sense_body`` reports and the turns and moves this player sent;
  neck, stamina, effort, speed from ``sense_body``; its player type from the
  ``change_player_type`` messages;
* **the ball** (:attr:`WorldModel.ball`): position when seen, velocity from the
  distance/direction change the server shows when near, otherwise from two
  sightings, and between sightings predicted with ``ball_decay`` and the
  kicks this player sent; :meth:`Ball.age` says how old the sighting is;
* **players** (:attr:`WorldModel.players`): one track per player seen, with
  team and unum when the server shows them (unum only within about 20-40 m);
  a sighting without unum updates the nearest track of that team; tracks that
  should have been seen but were not are dropped;
* **the game**: play mode (:class:`~domains.soccer.player.playmode.Mode`),
  score, the server's time and a step count that also runs in stoppages.

Everything is in team coordinates (own goal at x = -52.5), angles in degrees.
The model never reads the world's state: it is what a networked client could
know.
"""

from __future__ import annotations

import math
from typing import Any

from domains.soccer.player.field import landmarks_for
from domains.soccer.player.geom import DEG, RAD, norm_deg
from domains.soccer.player.localize import localize
from domains.soccer.player.motion import ball_path
from domains.soccer.player.params import PlayerType, Rules
from domains.soccer.player.playmode import Mode, read_referee
from domains.soccer.protocol.parse import parse

#: a track whose predicted position is this far inside the view cone must have been seen
_VIEW_MARGIN = 8.0
#: tracks older than this many steps are forgotten
_FORGET = 60
#: players seen without a number are kept this many steps (they cannot be told apart later)
_FORGET_ANONYMOUS = 12


class Me:
    """This player: position, velocity, body/neck/face (degrees), stamina, type."""

    __slots__ = ("x", "y", "vx", "vy", "body", "neck", "stamina", "effort", "speed",
                 "ptype", "sigma", "seen_at", "tackle_expires", "collided", "catch_ban")

    def __init__(self, ptype: PlayerType) -> None:
        self.x = self.y = self.vx = self.vy = 0.0
        self.body = self.neck = 0.0
        self.stamina = 8000.0
        self.effort = 1.0
        self.speed = 0.0
        self.ptype = ptype
        self.sigma = 100.0  #: expected position error (m)
        self.seen_at = -1  #: step of the last localisation
        self.tackle_expires = 0
        self.collided = False
        self.catch_ban = 0

    @property
    def pos(self) -> tuple[float, float]:
        return self.x, self.y

    @property
    def face(self) -> float:
        return norm_deg(self.body + self.neck)


class Ball:
    """The ball as last seen and since predicted; ``seen_at`` is a step (-1: never)."""

    __slots__ = ("x", "y", "vx", "vy", "seen_at", "vel_at", "dist", "lost")

    def __init__(self) -> None:
        self.x = self.y = self.vx = self.vy = 0.0
        self.seen_at = -1
        self.vel_at = -1  #: step of the last velocity observation
        self.dist = 1000.0  #: distance from me when last updated
        self.lost = True  #: not where we believed it (looked there, not seen)

    @property
    def pos(self) -> tuple[float, float]:
        return self.x, self.y


class Track:
    """One player seen: ``ours`` (teammate), ``unum`` (None until shown), position, velocity,
    body (None unless shown), ``seen_at`` step, ``kicked`` (shown kicking/tackling then)."""

    __slots__ = ("ours", "unum", "goalie", "x", "y", "vx", "vy", "body", "seen_at", "kicked")

    def __init__(self, ours: bool | None, unum: int | None, x: float, y: float, step: int) -> None:
        self.ours, self.unum, self.goalie = ours, unum, False
        self.x, self.y = x, y
        self.vx = self.vy = 0.0
        self.body: float | None = None
        self.seen_at = step
        self.kicked = False

    @property
    def pos(self) -> tuple[float, float]:
        return self.x, self.y

    def __repr__(self) -> str:
        who = "our" if self.ours else "opp" if self.ours is False else "?"
        return f"Track({who} {self.unum}, {self.x:.1f}, {self.y:.1f}, seen {self.seen_at})"


class WorldModel:
    """One player's beliefs (see the module docstring).  ``team`` is its team's name."""

    def __init__(self, team: str, goalie: bool = False) -> None:
        self.team = team
        self.goalie = goalie
        self.side = "l"
        self.unum = 0
        self.rules = Rules()
        self.types: dict[int, PlayerType] = {0: PlayerType().derive(self.rules)}
        self.teammate_types: dict[int, int] = {}
        self.me = Me(self.types[0])
        self.ball = Ball()
        self.players: list[Track] = []
        self._known: dict[tuple[bool | None, int], Track] = {}  # by (ours, unum)
        self._anon: list[Track] = []  # tracks without a number yet
        self.mode = Mode("before_kick_off", "l")
        self.score = [0, 0]  # ours, theirs
        self.time = 0  #: the server's game time (stands in stoppages)
        self.step = 0  #: sense_body messages received (runs in stoppages too)
        self.see_step = -1  #: step of the last see
        self.view_width = "normal"
        self.last_kicker_ours: bool | None = None  #: who touched the ball last, as far as seen
        self.last_kick_step = -1
        self._flags, self._lines = landmarks_for("l")
        self._sent_turn = 0.0
        self._sent_kick: tuple[float, float] | None = None
        self._sent_move: tuple[float, float] | None = None
        self.heard: list[dict[str, Any]] = []  #: this cycle's hear messages other than the referee's
        self._ball_seen_x = self._ball_seen_y = 0.0
        self._path_key: tuple[int, int, float, float] | None = None
        self._path: list[tuple[float, float]] = []
        #: results skills keep between cycles (e.g. who is first to the ball, per see)
        self.cache: dict[str, Any] = {}

    # ---- derived ------------------------------------------------------------------------------

    @property
    def ready(self) -> bool:
        """Whether this player knows its side and unum (after ``init``)."""
        return self.unum > 0

    def kickable(self) -> bool:
        """Whether the ball is within this player's kickable area (by the model)."""
        me = self.me
        return (self.ball.seen_at >= 0 and not self.ball.lost
                and math.hypot(self.ball.x - me.x, self.ball.y - me.y) <= me.ptype.kickable_area - 0.03)

    def ball_age(self) -> int:
        """Steps since the ball was last seen (a large number if never)."""
        return self.step - self.ball.seen_at if self.ball.seen_at >= 0 else 10**6

    def ball_path(self, cycles: int = 40) -> list[tuple[float, float]]:
        """The ball's predicted positions now and after 1..``cycles`` cycles rolling freely
        (computed once per cycle)."""
        key = (self.step, cycles, self.ball.x, self.ball.vx)
        if key != self._path_key:
            b = self.ball
            self._path = ball_path(b.x, b.y, b.vx, b.vy, self.rules.ball_decay, cycles)
            self._path_key = key
        return self._path

    def teammates(self, max_age: int = 20) -> list[Track]:
        """Teammate tracks seen within ``max_age`` steps."""
        limit = self.step - max_age
        return [t for t in self.players if t.ours and t.seen_at >= limit]

    def opponents(self, max_age: int = 20) -> list[Track]:
        """Opponent tracks (and players of unknown team) seen within ``max_age`` steps."""
        limit = self.step - max_age
        return [t for t in self.players if not t.ours and t.seen_at >= limit]

    def type_of_teammate(self, unum: int | None) -> PlayerType:
        """The player type of teammate ``unum`` (type 0 when unknown)."""
        if unum is None:
            return self.types[0]
        return self.types.get(self.teammate_types.get(unum, 0), self.types[0])

    # ---- what the player sent -------------------------------------------------------------------

    def sent(self, turn: float = 0.0, kick: tuple[float, float] | None = None,
             move: tuple[float, float] | None = None, catch: bool = False) -> None:
        """Tell the model the body command sent this cycle (turn moment, kick power and
        direction, move target, or a catch), so it predicts its effect until the next see."""
        self._sent_turn = turn
        self._sent_kick = kick
        self._sent_move = move
        if catch:
            self.me.catch_ban = self.rules.catch_ban_cycle

    # ---- sensations -------------------------------------------------------------------------------

    def update(self, sensation: list[Any] | None) -> None:
        """Take one cycle's messages (text or structured data), in the order sent."""
        self.heard = []
        for msg in sensation or ():
            m = parse(msg) if isinstance(msg, str) else msg
            kind = m["type"]
            if kind == "see":
                self._see(m)
            elif kind == "sense_body":
                self._sense_body(m)
            elif kind == "hear":
                if m["sender"] == "referee":
                    self._referee(m["message"])
                else:
                    self.heard.append(m)
            elif kind == "init":
                self._init(m)
            elif kind == "change_player_type":
                self._change_type(m)
            elif kind == "player_type":
                p = m["params"]
                self.types[p["id"]] = PlayerType.from_message(p).derive(self.rules)
            elif kind == "server_param":
                self.rules.update(m["params"])
                for t in self.types.values():
                    t.derive(self.rules)

    def _init(self, m: dict[str, Any]) -> None:
        if m["unum"] is None:
            return
        self.side, self.unum = m["side"], m["unum"]
        self._flags, self._lines = landmarks_for(self.side)
        self.mode = Mode(m["play_mode"], self.side, self.step)
        # Player::Player puts a new player at (-3 unum, -37) in the server's coordinates
        sign = 1.0 if self.side == "l" else -1.0
        self.me.x, self.me.y = -3.0 * self.unum, -37.0 * sign
        self.me.body = 0.0 if self.side == "l" else 180.0

    def _change_type(self, m: dict[str, Any]) -> None:
        if m["side"] is not None or m["type_id"] is None:
            return  # an opponent's substitution: the type is not told
        self.teammate_types[m["unum"]] = m["type_id"]
        if m["unum"] == self.unum:
            self.me.ptype = self.types.get(m["type_id"], self.types[0])

    def _referee(self, message: str) -> None:
        read = read_referee(message)
        if read is None:
            return
        name, goals = read
        self.mode = Mode(name, self.side, self.step)
        if goals is not None:
            self.score[0 if self.mode.ours else 1] = goals
        if self.mode.kind in ("kick_off", "before_kick_off", "goal"):
            self.last_kicker_ours = None

    def _sense_body(self, m: dict[str, Any]) -> None:
        self.step += 1
        self.time = m["time"]
        me = self.me
        pt = me.ptype
        # the turn sent last cycle took effect; commit it before reading the face-relative speed
        if self._sent_turn:
            me.body = norm_deg(me.body + pt.effective_turn(self._sent_turn, me.speed))
        me.neck = float(m["head_angle"])
        me.stamina = m["stamina"]
        me.effort = m["effort"]
        speed = m["speed"]
        me.speed = speed
        t = (me.body + me.neck + m["speed_dir"]) * DEG
        me.vx, me.vy = speed * math.cos(t), speed * math.sin(t)
        me.collided = bool(m["collision"])
        ball_hit = "ball" in m["collision"]
        me.tackle_expires = m["tackle"]["expires"]
        if me.catch_ban > 0:
            me.catch_ban -= 1
        if self._sent_move is not None:
            me.x, me.y = self._sent_move
        elif not self.mode.before_kick_off or me.speed > 0:
            me.x += me.vx / pt.player_decay
            me.y += me.vy / pt.player_decay
        me.sigma += 0.1 * speed
        self._predict_ball()
        if ball_hit:  # the server turned the ball back: vel *= -0.1 after the collision
            self.ball.vx *= -0.1
            self.ball.vy *= -0.1
        decay = 0.4
        for p in self.players:
            p.x += p.vx
            p.y += p.vy
            p.vx *= decay
            p.vy *= decay
        self._sent_turn = 0.0
        self._sent_kick = None
        self._sent_move = None

    def _predict_ball(self) -> None:
        b, rules = self.ball, self.rules
        if self._sent_kick is not None and self.kickable():
            power, direction = self._sent_kick
            me = self.me
            rel = math.atan2(b.y - me.y, b.x - me.x) * RAD - me.body
            rate = me.ptype.kick_rate(math.hypot(b.x - me.x, b.y - me.y), norm_deg(rel), rules)
            a = min(power * rate, rules.ball_accel_max)
            t = (me.body + direction) * DEG
            b.vx += a * math.cos(t)
            b.vy += a * math.sin(t)
            s = math.hypot(b.vx, b.vy)
            if s > rules.ball_speed_max:
                b.vx *= rules.ball_speed_max / s
                b.vy *= rules.ball_speed_max / s
            self.last_kicker_ours = True
            self.last_kick_step = self.step
        if self.mode.before_kick_off or self.mode.kind == "goal":
            return
        b.x += b.vx
        b.y += b.vy
        b.vx *= rules.ball_decay
        b.vy *= rules.ball_decay

    # ---- see ------------------------------------------------------------------------------------

    def _see(self, m: dict[str, Any]) -> None:
        me = self.me
        objects = m["objects"]
        fix = localize(objects, self._flags, self._lines, (me.x, me.y, me.face))
        if fix is not None:
            me.x, me.y = fix.x, fix.y
            me.body = norm_deg(fix.face - me.neck)
            me.sigma = fix.sigma
            me.seen_at = self.step
        self.see_step = self.step
        face = me.face
        ball_seen = False
        updated: set[int] = set()
        anonymous: list[Track] = []
        for o in objects:
            c = o["name"][0]
            if c == "b" or c == "B":
                self._see_ball(o, face)
                ball_seen = True
            elif c == "p" or c == "P":
                self._see_player(o, face, updated, anonymous)
        half = {"narrow": 30.0, "normal": 60.0, "wide": 90.0}.get(self.view_width, 60.0)
        self._forget(face, half, ball_seen, updated, anonymous)

    def _see_ball(self, o: dict[str, Any], face: float) -> None:
        me, b, rules = self.me, self.ball, self.rules
        d = o["dist"]
        t = (face + o["dir"]) * DEG
        c, s = math.cos(t), math.sin(t)
        x, y = me.x + d * c, me.y + d * s
        if o["dist_chg"] is not None:
            tangential = o["dir_chg"] * DEG * d
            b.vx = me.vx + o["dist_chg"] * c - tangential * s
            b.vy = me.vy + o["dist_chg"] * s + tangential * c
            b.vel_at = self.step
        else:
            age = self.step - b.seen_at if b.seen_at >= 0 else 99
            if 0 < age <= 3 and not b.lost and self.last_kick_step < b.seen_at:
                # two sightings of a freely rolling ball: p2 - p1 = v1 (1 - d^k) / (1 - d)
                dk = rules.ball_decay ** age
                scale = dk * (1.0 - rules.ball_decay) / (1.0 - dk)
                vx, vy = (x - self._ball_seen_x) * scale, (y - self._ball_seen_y) * scale
                if d < 10.0:
                    b.vx, b.vy = 0.5 * (b.vx + vx), 0.5 * (b.vy + vy)
                else:
                    b.vx, b.vy = vx, vy
            elif math.hypot(x - b.x, y - b.y) > 1.5:
                b.vx = b.vy = 0.0
        b.x, b.y = x, y
        self._ball_seen_x, self._ball_seen_y = x, y
        b.seen_at = self.step
        b.dist = d
        b.lost = False

    def _see_player(self, o: dict[str, Any], face: float, updated: set[int],
                    anonymous: list[Track]) -> None:
        me = self.me
        d = o["dist"]
        if d is None:
            return
        t = (face + o["dir"]) * DEG
        c, s = math.cos(t), math.sin(t)
        x, y = me.x + d * c, me.y + d * s
        team = o.get("team")
        ours = None if team is None else team == self.team
        unum = o.get("unum")
        step = self.step
        if unum is None:
            track = Track(ours, None, x, y, step)
            anonymous.append(track)
        else:
            key = (ours, unum)
            track = self._known.get(key)
            if track is None:
                track = self._known[key] = Track(ours, unum, x, y, step)
            track.x, track.y = x, y
            track.seen_at = step
            updated.add(id(track))
        if o.get("goalie"):
            track.goalie = True
        track.kicked = o.get("action") is not None
        if o["dist_chg"] is not None:
            tangential = o["dir_chg"] * DEG * d
            track.vx = me.vx + o["dist_chg"] * c - tangential * s
            track.vy = me.vy + o["dist_chg"] * s + tangential * c
        if o.get("body") is not None:
            track.body = norm_deg(face + o["body"])
        if track.kicked and abs(self.ball.x - x) + abs(self.ball.y - y) < 2.5:
            self.last_kicker_ours = bool(ours)
            self.last_kick_step = step

    def _forget(self, face: float, half: float, ball_seen: bool, updated: set[int],
                anonymous: list[Track]) -> None:
        """Match what was seen without a number to numbered tracks that should have been
        seen; drop what should have been seen and was not; forget old tracks."""
        me = self.me
        limit = half - _VIEW_MARGIN
        b = self.ball
        if not ball_seen and b.seen_at >= 0:
            d = math.hypot(b.x - me.x, b.y - me.y)
            rel = norm_deg(math.atan2(b.y - me.y, b.x - me.x) * RAD - face)
            if d < 3.0 or (abs(rel) < limit and d < 40.0):
                b.lost = True
        step = self.step
        old = step - _FORGET
        known = self._known
        for key, p in list(known.items()):
            if id(p) in updated:
                continue
            if p.seen_at < old:
                del known[key]
                continue
            if not self._in_view(p, face, limit):
                continue
            # in view but not seen by number: the nearest unnumbered sighting of its team
            gate = 2.0 + 0.8 * (step - p.seen_at)
            best, match = gate, None
            for a in anonymous:
                if a.ours == p.ours or a.ours is None:
                    e = abs(a.x - p.x) + abs(a.y - p.y)
                    if e < best:
                        best, match = e, a
            if match is None:
                del known[key]
                continue
            anonymous.remove(match)
            p.x, p.y, p.vx, p.vy, p.seen_at = match.x, match.y, match.vx, match.vy, step
            if match.body is not None:
                p.body = match.body
        recent = step - _FORGET_ANONYMOUS
        kept = [p for p in self._anon if p.seen_at >= recent and not self._in_view(p, face, limit)]
        self._anon = kept + anonymous
        self.players = list(known.values()) + self._anon

    def _in_view(self, p: Track, face: float, limit: float) -> bool:
        """Whether ``p`` at its believed position is well inside the view cone, 3-40 m away."""
        me = self.me
        dx, dy = p.x - me.x, p.y - me.y
        d = math.hypot(dx, dy)
        if not 3.0 < d < 40.0:
            return False
        return abs(norm_deg(math.atan2(dy, dx) * RAD - face)) < limit
