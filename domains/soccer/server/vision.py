"""Vision: the ``see`` each player gets.

What the server computes (``visualsenderplayer.cpp``, spec §3 "Vision"), here
vectorised with numpy over every viewer due this cycle and all 78 objects
(55 landmarks, the ball, 22 players) at once:

* **schedule** (synch see, every v18+ client): a per-player send counter is
  increased every cycle and the see is sent when it reaches the view's
  interval (narrow 1, normal 2, wide 3 cycles), then reset, as
  ``VisualSenderPlayerV1::sendVisual`` does; visible angle narrow 60°,
  normal 120°, wide 180° (``visible_angle`` × 2/3, 4/3, 2);
* **visibility**: ``|dir| < visible_angle/2`` and ``dist < 125.096``
  (max observation length of every v18 type), else within
  ``visible_distance`` 3 m the object is named ``(F)``/``(G)``/``(B)``/``(P)``;
* **distance** with the focus point ``pos + polar(focus_dist, face + focus_dir)``:
  ``q(x) = exp(Quantize(log(x + EPS), qstep))``,
  ``obs = max(0, d - ((f - q(f)) + (d - q(d))) / 2)``, shown ``Quantize(obs, 0.1)``
  (qstep ``quantize_step_l`` for flags and goals, ``quantize_step`` otherwise);
* **direction** ``rint(deg(normalize(normalize(th - body) - neck)))``;
* **change info** ``dist_chg = obs * Quantize(v·e / d, 0.02)``,
  ``dir_chg = Quantize(deg((v.y e.x - v.x e.y) / d), 0.1)``, shown unless
  ``decide((obs - 20) / (40 - 20))`` says it is too far (flags, ball, and the unum
  of players use the same lengths 20/40 in every v18 type); team names are always
  shown (``team_far_length = team_too_far_length = 125.096``);
* players with unum get ``BODY HEAD``; a pointing player ``POINTDIR`` with noise
  ``N(0, σ)``, ``σ = (d / 125.096)^4 (π - 1.25°) + 1.25°``; ``t`` when tackling,
  else ``k`` when it kicked in the last step;
* **lines**: one when the viewer is inside the pitch, up to two outside, in
  the order ``l l, l r, l t, l b``.

The result is structured data (layout in :mod:`domains.soccer.protocol.parse`, the
reference for agent authors) whose numbers are the values the text shows, so
``parse(render(see)) == see``; :mod:`domains.soccer.protocol.render` prints it.
The dicts, or straight the text for text clients, are built from the numbers by
:mod:`~domains.soccer.server.see_text`.
The online coach's view is :mod:`~domains.soccer.server.global_view`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.protocol.render import as_shown
from domains.soccer.server.angles import DEG2RAD, EPS, RAD2DEG, normalize, normalize_array
from domains.soccer.server.body import arm_rel_dir, arm_state
from domains.soccer.server.field import (
    LANDMARK_POS,
    MAX_OBSERVATION_LENGTH,
    PITCH_HALF_LENGTH,
    PITCH_HALF_WIDTH,
)
from domains.soccer.server.global_view import global_view
from domains.soccer.server.see_text import I_BALL, I_P0, N_LAND, N_OBJ, Batch, see_messages
from domains.soccer.server.state import (
    BALL,
    C_CHANGE_FOCUS,
    C_CHANGE_VIEW,
    LEFT,
    N_PLAYERS,
    N_TEAM,
    QUALITY_HIGH,
    SIDES,
    VIEW_NARROW,
    VIEW_NORMAL,
    VIEW_WIDE,
    VIEW_WIDTH_NAMES,
    GameState,
)

__all__ = ["Vision"]

# v18 observation lengths, the same in every heterogeneous type (HeteroPlayer::setDefaultObservationParams):
# unum 20/40 m, and ball and flag change info 20/40 m too; team names to the longest distance.
UNUM_FAR, UNUM_TOO_FAR = 20.0, 40.0
TEAM_FAR = TEAM_TOO_FAR = MAX_OBSERVATION_LENGTH
MAX_OBS = MAX_OBSERVATION_LENGTH
#: half the minimum pointing noise, radians (calcPointDir)
POINT_MIN_NOISE = 2.5 * DEG2RAD * 0.5

#: synch-see interval (cycles) and visible-angle factor by view width (Player::synch_see)
SYNCH_INTERVAL = {VIEW_NARROW: 1, VIEW_NORMAL: 2, VIEW_WIDE: 3}
SYNCH_ANGLE_FACTOR = {VIEW_NARROW: 2.0 / 3.0, VIEW_NORMAL: 4.0 / 3.0, VIEW_WIDE: 6.0 / 3.0}
WIDTH_BY_NAME = {name: k for k, name in enumerate(VIEW_WIDTH_NAMES)}

_LINE_NAMES = ("l l", "l r", "l t", "l b")
_LINE_LIMITS = np.array([PITCH_HALF_WIDTH, PITCH_HALF_WIDTH, PITCH_HALF_LENGTH, PITCH_HALF_LENGTH])


def _decide(p: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``decide(p)``: true when p >= 1, false when p <= 0 (or NaN), else a Bernoulli(p) draw."""
    return (p >= 1.0) | ((p > 0.0) & (u < p))


def _g6(values: np.ndarray) -> list[float]:
    """Each value rounded to the 6 significant digits ``%g`` prints."""
    return [as_shown(v) for v in values.tolist()]


class Vision:
    """The visual sensor of every player and the online coach's global view.

    Per-player bookkeeping beyond :class:`GameState` lives here: the synch-see
    send counter and whether the player asked for ``(gaussian_see)``.
    """

    def __init__(self, params: ServerParams, state: GameState, rng: np.random.Generator) -> None:
        self.params = params
        self.state = state
        self.rng = rng
        self.send_count = np.zeros(N_PLAYERS, dtype=np.int64)
        self.gaussian = np.zeros(N_PLAYERS, dtype=bool)
        self._qstep = np.full(N_OBJ, float(params.quantize_step))
        self._qstep[:N_LAND] = params.quantize_step_l
        self._default_angle = params.visible_angle * DEG2RAD  # Deg2Rad(visibleAngleDegree())
        self._cache_key: tuple[int, int] | None = None
        self._cache: list[dict[str, Any] | None] = [None] * N_PLAYERS

    # ---- view settings ------------------------------------------------------------------

    def visible_angle(self, i: int) -> float:
        """Player ``i``'s visible angle in radians (synch see: 60°, 120°, 180°)."""
        return self._default_angle * SYNCH_ANGLE_FACTOR[int(self.state.view_width[i])]

    def interval(self, i: int) -> int:
        """Cycles between two sees of player ``i`` (synch see: 1, 2, 3)."""
        return SYNCH_INTERVAL[int(self.state.view_width[i])]

    def change_view(self, i: int, width: str, quality: str | None = None) -> bool:
        """``(change_view WIDTH[ QUALITY])`` as ``Player::change_view`` does it in synch mode.

        Low quality is refused (synch see allows only high); with no quality the
        focus direction is bounded to the new half view angle (the one-argument
        form).  Returns whether the view changed (and the count increased).
        """
        s = self.state
        if quality is not None and quality != "high":
            return False
        if width not in WIDTH_BY_NAME:
            raise ValueError(f"change_view: unknown view width {width!r}")
        s.view_width[i] = WIDTH_BY_NAME[width]
        s.view_quality[i] = QUALITY_HIGH
        if quality is None:
            half = self.visible_angle(i) * 0.5
            s.focus_dir[i] = min(max(-half, float(s.focus_dir[i])), half)
        s.counts[i, C_CHANGE_VIEW] += 1
        return True

    def change_focus(self, i: int, dist: float, dir_deg: float) -> None:
        """``(change_focus DIST DIR)``: moments added, bounded to [0, 40] m and ±visible_angle/2."""
        s = self.state
        half = self.visible_angle(i) * 0.5
        s.focus_dist[i] = min(max(0.0, float(s.focus_dist[i]) + dist), 40.0)
        s.focus_dir[i] = min(max(-half, normalize(float(s.focus_dir[i]) + dir_deg * DEG2RAD)), half)
        s.counts[i, C_CHANGE_FOCUS] += 1

    def gaussian_see(self, i: int) -> None:
        """``(gaussian_see)``: player ``i``'s distances become Gaussian (v19 opt-in)."""
        self.gaussian[i] = True

    # ---- the schedule ------------------------------------------------------------------------

    def advance(self) -> np.ndarray:
        """Count one cycle for every enabled player; returns who is due a see now."""
        s = self.state
        counting = s.enabled
        self.send_count[counting] += 1
        interval = np.array([SYNCH_INTERVAL[w] for w in s.view_width.tolist()])
        due = counting & (self.send_count >= interval)
        self.send_count[due] = 0
        return due

    def see_all(self, text: list[bool] | None = None) -> list[dict[str, Any] | str | None]:
        """This cycle's see of every player (``None`` when not due or not enabled).

        Players whose ``text`` entry is true get the see's text (as
        :func:`~domains.soccer.protocol.render.render` prints the dict), the others
        the structured dict.  Call once per cycle, right after the step: it
        advances the schedule.
        """
        due = self.advance()
        out: list[dict[str, Any] | str | None] = [None] * N_PLAYERS
        viewers = np.flatnonzero(due).tolist()
        if not viewers:
            return out
        as_text = [False] * len(viewers) if text is None else [text[i] for i in viewers]
        for i, see in zip(viewers, self.observe(viewers, as_text), strict=True):
            out[i] = see
        return out

    def see(self, i: int) -> dict[str, Any] | None:
        """Player ``i``'s see this cycle, or ``None`` when not due.

        The first call after a step advances the schedule of every player and
        computes all due sees in one batch (:meth:`see_all`); later calls in the
        same cycle return from that batch.
        """
        key = (self.state.time, self.state.stoppage)
        if key != self._cache_key:
            self._cache = self.see_all()
            self._cache_key = key
        return self._cache[i]

    # ---- the computation ------------------------------------------------------------------------

    def observe(self, viewers: np.ndarray | list[int], as_text: list[bool] | None = None
                ) -> list[dict[str, Any] | str]:
        """The sees of ``viewers`` now, regardless of the schedule (one batch).

        Each as the structured dict, or as its text where ``as_text`` says so.
        """
        s, prm = self.state, self.params
        v = np.asarray(viewers, dtype=np.int64)
        nv = len(v)
        if nv == 0:
            return []
        obj_pos = np.concatenate((LANDMARK_POS, s.pos[BALL:BALL + 1], s.pos[:N_PLAYERS]))
        me = s.pos[v]  # (V, 2)
        body = s.body_committed[v]
        neck = s.neck_committed[v]
        face = body + neck

        # visibility over every (viewer, object)
        dx = obj_pos[None, :, 0] - me[:, 0:1]
        dy = obj_pos[None, :, 1] - me[:, 1:2]
        d = np.sqrt(dx * dx + dy * dy)
        th = np.arctan2(dy, dx)
        th[(dx == 0.0) & (dy == 0.0)] = 0.0
        ang = normalize_array(normalize_array(th - body[:, None]) - neck[:, None])
        half = self._default_angle * 0.5 * np.array(
            [SYNCH_ANGLE_FACTOR[w] for w in s.view_width[v].tolist()])
        exists = np.ones((nv, N_OBJ), dtype=bool)
        exists[:, I_P0:] = s.enabled[None, :]
        exists[np.arange(nv), I_P0 + v] = False
        seen = exists & (np.abs(ang) < half[:, None]) & (d < MAX_OBS)
        shown = seen | (exists & (d <= prm.visible_distance))

        # everything else only for the shown (viewer, object) pairs, viewer-major, object order
        # (flat indices and take: several times faster than indexing with (jj, oo))
        flat = np.flatnonzero(shown)
        jj, oo = np.divmod(flat, N_OBJ)
        dS, dxS, dyS = d.take(flat), dx.take(flat), dy.take(flat)
        qs = self._qstep.take(oo)
        qd = np.exp(np.rint(np.log(dS + EPS) / qs) * qs)
        if s.focus_dist[v].any():  # focus point: pos + polar(focus_dist, face + focus_dir)
            fdir = normalize_array(face + s.focus_dir[v])
            fx = me[:, 0] + s.focus_dist[v] * np.cos(fdir)
            fy = me[:, 1] + s.focus_dist[v] * np.sin(fdir)
            gx, gy = obj_pos[oo, 0] - fx[jj], obj_pos[oo, 1] - fy[jj]
            f = np.sqrt(gx * gx + gy * gy)
            qf = np.exp(np.rint(np.log(f + EPS) / qs) * qs)
        else:  # focus point = own position: f == d bit for bit
            f, qf = dS, qd
        obs = np.maximum(0.0, dS - ((f - qf) + (dS - qd)) / 2.0)
        k = np.rint(obs / 0.1)  # shown distance = k * 0.1
        noisy = k * 0.1

        # change info (QuantizeObservation::calcVel); flags do not move
        obj_vel = np.zeros((N_OBJ, 2))
        obj_vel[I_BALL] = s.vel[BALL]
        obj_vel[I_P0:] = s.vel[:N_PLAYERS]
        viewer_vel = s.vel[v]
        ovx = obj_vel[:, 0].take(oo) - viewer_vel[:, 0].take(jj)
        ovy = obj_vel[:, 1].take(oo) - viewer_vel[:, 1].take(jj)
        with np.errstate(invalid="ignore", divide="ignore"):
            ex, ey = dxS / dS, dyS / dS
            radial = ovx * ex + ovy * ey
            dirc = (ovy * ex - ovx * ey) / dS * RAD2DEG
            zero = dS == 0.0
            m = np.where(zero, 0.0, np.rint(radial / dS / 0.02))  # Quantize(v.e / d, 0.02) = m * 0.02
            kc = np.where(zero | (dirc == 0.0), 0.0, np.rint(dirc / 0.1))  # dir_chg = kc * 0.1

        # Structured numbers are the values the text shows.  k * 0.1 prints as the decimal
        # k / 10; dist_chg = (k * 0.1) * (m * 0.02) prints as the decimal 2 k m / 1000 and
        # dir_chg = kc * 0.1 as kc / 10, whenever these have at most 6 digits (always in
        # play; larger ones take the slow exact path).
        dist = k / 10.0
        dchg = k * m * 2.0 / 1000.0
        achg = kc / 10.0
        big = np.flatnonzero((np.abs(dchg) >= 1000.0) | (np.abs(achg) >= 1e5))
        for n in big.tolist():
            dchg[n] = as_shown(noisy[n] * (m[n] * 0.02))
            achg[n] = as_shown(kc[n] * 0.1)
        gauss = self.gaussian[v][jj]
        if gauss.any():  # Gaussian see (v19 opt-in)
            noisy, dist, dchg = self._gaussian(gauss, oo, dS, f, radial, noisy, dist, dchg)

        # P(no change info) for flags and ball, P(no unum) for players: the same
        # 20/40 lengths in every v18 type; team names are always shown (far = too far).
        far = (noisy - UNUM_FAR) / (UNUM_TOO_FAR - UNUM_FAR)
        no_chg = _decide(far, self.rng.random(len(oo)))
        no_team = noisy >= TEAM_TOO_FAR  # decide((d - 125.096) / 0): +inf from there on

        # players' body, head and arm, relative to the viewer's face
        is_player = oo >= I_P0
        pl = np.maximum(oo - I_P0, 0)
        rel_body = np.zeros(len(oo), dtype=np.int64)
        rel_head = np.zeros(len(oo), dtype=np.int64)
        point = np.zeros(len(oo), dtype=np.int64)
        pointing = arm_state(self.params, s)[0]
        point_of = pointing[pl] & is_player
        if is_player.any():
            pp, fp = pl[is_player], face[jj[is_player]]
            rel_body[is_player] = np.rint(normalize_array(s.body_committed[pp] - fp) * RAD2DEG)
            rel_head[is_player] = np.rint(normalize_array(s.body_committed[pp] + s.neck_committed[pp] - fp)
                                          * RAD2DEG)
            if point_of.any():
                point[point_of] = self._point_dirs(face[jj[point_of]], pl[point_of], dS[point_of])

        names = s.team_names
        fixed = (prm.fixed_teamname_l or names[0], prm.fixed_teamname_r or names[1])
        own = [names[0]] * N_TEAM + [fixed[1]] * N_TEAM, [fixed[0]] * N_TEAM + [names[1]] * N_TEAM
        b = Batch(
            viewer=jj.tolist(), obj=oo.tolist(), seen=seen.take(flat).tolist(), no_chg=no_chg.tolist(),
            no_team=no_team.tolist(), dist=dist.tolist(),
            dist_k=None if gauss.any() else k.astype(np.int64).tolist(), deg=np.rint(ang.take(flat) * RAD2DEG).astype(np.int64).tolist(),
            dchg=dchg.tolist(), achg=achg.tolist(), body=rel_body.tolist(), head=rel_head.tolist(),
            point=point.tolist(), point_of=point_of.tolist(),
            action=["t" if t > 0 else "k" if kk >= 0 else None
                    for t, kk in zip(s.tackle_cycles.tolist(), s.kick_cycles.tolist(), strict=True)],
            goalie=s.goalie.tolist(),
            teams=[own[0] if SIDES[i] == LEFT else own[1] for i in v.tolist()],
        )
        return see_messages(b, nv, self._lines(me, face), s.time, as_text)

    def _gaussian(self, rows, oo, d, f, radial, noisy, dist, dchg):
        """Gaussian see (v19 ``(gaussian_see)``) for the pairs ``rows``: distance
        ``max(0, N(d, d*rate + f*focus_rate))`` shown unrounded, and
        ``dist_chg = Quantize(v.e * obs / d, 0.01)``."""
        prm = self.params
        land = oo[rows] < N_LAND
        rate = np.where(land, prm.land_dist_noise_rate, prm.dist_noise_rate)
        frate = np.where(land, prm.land_focus_dist_noise_rate, prm.focus_dist_noise_rate)
        dr, fr = d[rows], (f[rows] if np.ndim(f) else f)
        obs = np.maximum(0.0, dr + (dr * rate + fr * frate) * self.rng.standard_normal(len(dr)))
        with np.errstate(invalid="ignore", divide="ignore"):
            kg = np.where(dr == 0.0, 0.0, np.rint(radial[rows] * (obs / dr) / 0.01))
        noisy, dist, dchg = noisy.copy(), dist.copy(), dchg.copy()
        noisy[rows] = obs
        dist[rows] = _g6(obs)
        shown_chg = kg / 100.0  # Quantize(., 0.01) = kg * 0.01 prints as kg / 100 up to 6 digits
        for n in np.flatnonzero(np.abs(kg) >= 1e6).tolist():
            shown_chg[n] = as_shown(kg[n] * 0.01)
        dchg[rows] = shown_chg
        return noisy, dist, dchg

    def _point_dirs(self, face: np.ndarray, players: np.ndarray, d: np.ndarray) -> np.ndarray:
        """POINTDIR of ``players`` seen by viewers facing ``face`` at distances ``d``
        (``calcPointDir``): the relative arm direction plus N(0, sigma), sigma growing with
        the 4th power of the distance; rint degrees."""
        s = self.state
        base = arm_rel_dir(s)[players] + ((s.neck_committed + s.body_committed)[players] - face)
        sigma = (d / TEAM_TOO_FAR) ** 4 * (math.pi - POINT_MIN_NOISE) + POINT_MIN_NOISE
        noisy = base + sigma * self.rng.standard_normal(len(base))
        return np.rint(normalize_array(noisy) * RAD2DEG).astype(np.int64)

    def _lines(self, me: np.ndarray, face: np.ndarray) -> list[list[tuple[str, float, int]]]:
        """The lines each viewer sees (``VisualSenderPlayerV1::sendLines``), as (name, dist, dir)."""
        L, W = PITCH_HALF_LENGTH, PITCH_HALF_WIDTH
        px, py = me[:, 0], me[:, 1]
        nv = len(px)
        # (columns filled in place: np.stack and np.concatenate cost more than the arithmetic)
        normal = np.empty((nv, 4))
        normal[:, 0] = np.where(px < -L, 0.0, math.pi)
        normal[:, 1] = np.where(px > L, math.pi, 0.0)
        normal[:, 2] = np.where(py < -W, math.pi * 0.5, -math.pi * 0.5)
        normal[:, 3] = np.where(py > W, -math.pi * 0.5, math.pi * 0.5)
        p2l = np.empty((nv, 4))
        np.subtract(-L, px, out=p2l[:, 0])
        np.subtract(L, px, out=p2l[:, 1])
        np.subtract(-W, py, out=p2l[:, 2])
        np.subtract(W, py, out=p2l[:, 3])
        sight = normalize_array(normal - face[:, None])
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            cross = p2l * np.tan(sight)
            inter = np.empty((nv, 4))
            np.subtract(py[:, None], cross[:, :2], out=inter[:, :2])
            np.add(cross[:, 2:], px[:, None], out=inter[:, 2:])
            ok = (np.abs(sight) < math.pi * 0.5) & (inter >= -_LINE_LIMITS) & (inter <= _LINE_LIMITS)
            qs = self.params.quantize_step_l
            kd = np.rint(np.exp(np.rint(np.log(np.abs(p2l / np.cos(sight)) + EPS) / qs) * qs) / 0.1)
        ldir = np.rint(np.where(sight > 0, sight - math.pi * 0.5, sight + math.pi * 0.5) * RAD2DEG)
        inside = ((np.abs(px) < L) & (np.abs(py) < W)).tolist()
        out = []
        okl, kdl, ldl = ok.tolist(), (kd / 10.0).tolist(), ldir.astype(np.int64).tolist()
        for j, (oks, dists, dirs) in enumerate(zip(okl, kdl, ldl, strict=True)):
            row = [(_LINE_NAMES[n], dists[n], dirs[n]) for n in range(4) if oks[n]]
            out.append(row[:1] if inside[j] else row[:2])
        return out

    # ---- the online coach ---------------------------------------------------------------------------

    def see_global(self, t: int | None = None, side: int = 0) -> dict[str, Any]:
        """The online coach's ``(see_global T ...)`` (:func:`~.global_view.global_view`)."""
        return global_view(self.params, self.state, "see_global", t, side)

    def look(self, t: int | None = None, side: int = 0) -> dict[str, Any]:
        """The reply to a coach's ``(look)``: ``(ok look T ...)``, same objects as see_global."""
        return global_view(self.params, self.state, "look", t, side)

