"""The moving maze: navigators walk a grid maze whose moving walls shift on a schedule.

Time runs in *steps* of ``step_ticks`` ticks.  At the start of step ``k``
(tick ``k * step_ticks``) a world event does the bookkeeping -- the wall
phase for step ``k``, ends of episodes, respawns, the observation log --
and then every agent is sensed.  A navigator's move realized in the window
``(k * step_ticks, (k + 1) * step_ticks]`` belongs to step ``k``; one move
per step counts, later ones in the same step are ignored.  A move goes in
the chosen direction, or with probability ``slip`` in one of the three
others, chosen uniformly; a move into a wall (or off the grid) leaves the
navigator in place.  A moving wall that appears on a navigator's cell does
not push it out; it only stops others from entering.

Each navigator plays ``episodes`` episodes on its own (navigators do not
block each other): it starts on a start cell, and the episode ends when it
reaches the goal (its steps-to-goal is the number of steps it used) or
after ``max_steps`` steps (recorded as ``max_steps``, not reached).  The
run is done when every navigator has finished its episodes.

Agents whose role is in ``coach_roles`` are coaches: they have no body,
sense a global view (the first one includes the layout and the world's
rules) and may send advice (see :mod:`domains.maze.advice`) to a navigator,
which the world delivers in the navigator's next sensation.  Any agent may
send ``{"report": {...}}``; the world keeps the latest values per agent and
reports them in ``metrics()["reports"]``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from domains.maze.advice import AdviceError, MazeAdvice
from domains.maze.agents import RandomWalkAgent, StaleGreedyAgent, WallFollowerAgent
from domains.maze.layout import MOVES, Cell, Layout, generate_layout, load_layout, parse_layout
from domains.maze.obslog import ObservationLog, ObservationRecorder, make_header
from mpades.canonical import encode
from mpades.config import ConfigError
from mpades.world import ActionError, NotSetUpError, SimTime, WorldContext, WorldModel

MOVE_NAMES = tuple(MOVES)
RULES_KEYS = ("slip", "step_ticks", "max_steps", "episodes", "start", "sense_radius",
              "plan_error", "phase_steps", "coach_roles", "max_message_bytes")


class MazeParams(BaseModel):
    """Parameters of the maze world (the ``[world]`` table of a run config)."""

    model_config = ConfigDict(extra="forbid")
    layout: str | None = Field(None, description="a layout file (text format); else generated")
    layout_text: str | None = Field(None, description="the layout itself, in the text format")
    width: int = Field(15, ge=5, description="generated maze: columns (odd)")
    height: int = Field(15, ge=5, description="generated maze: rows (odd)")
    maze_seed: int | Literal["run"] = Field(
        0, description="generated maze: its seed, or 'run' to draw it from the run's seed")
    loops: float = Field(0.1, ge=0, le=1, description="generated maze: share of extra openings")
    moving_walls: int = Field(0, ge=0, description="generated maze: number of moving walls")
    phases: int = Field(2, ge=1, le=10, description="generated maze: number of wall phases")
    phase_steps: int | list[int] = Field(25, description="steps each wall phase lasts")
    slip: float = Field(0.1, ge=0, lt=1, description="probability a move goes another way")
    step_ticks: int = Field(5, ge=2, description="ticks per step")
    max_steps: int = Field(1000, ge=1, description="an episode ends unreached after this")
    episodes: int = Field(10, ge=1, le=10**6, description="episodes per navigator")
    start: Literal["layout", "random"] = Field(
        "layout", description="start on a layout start cell, or on a random open cell")
    sense_radius: int = Field(1, ge=0, le=5, description="walls sensed up to this many cells")
    plan_error: float = Field(0.05, ge=0, le=1,
                              description="share of cells the posted floor plan has wrong")
    coach_roles: list[str] = Field(default_factory=lambda: ["coach"])
    observation_log: str | None = Field(
        None, description="write the observation log here: a relative path is under the "
        "run's output folder, an absolute one is used as given")
    observe_roles: list[str] | None = Field(None, description="log only these roles")
    keep_observations: bool = Field(False, description="keep the observation log in memory")
    max_message_bytes: int = Field(65536, ge=64, description="largest action a coach may send")

    @field_validator("phase_steps")
    @classmethod
    def _positive_steps(cls, v: int | list[int]) -> int | list[int]:
        steps = [v] if isinstance(v, int) else v
        if not steps or any(s < 1 for s in steps):
            raise ValueError("phase_steps must be a positive int or a non-empty list of them")
        return v

    @model_validator(mode="after")
    def _one_layout_source(self) -> MazeParams:
        if self.layout is not None and self.layout_text is not None:
            raise ValueError("give either 'layout' (a file) or 'layout_text', not both")
        if self.layout is None and self.layout_text is None and (
                self.width % 2 == 0 or self.height % 2 == 0):
            raise ValueError(f"a generated maze needs odd width and height, got "
                             f"{self.width} x {self.height}")
        return self


@dataclass
class _Navigator:
    name: str
    role: str
    cell: Cell = (0, 0)
    episode: int = -1
    start_step: int = 0
    in_episode: bool = False
    reached_steps: int | None = None
    moved_step: int = -1
    retired: bool = False
    send_plan: bool = False
    inbox: list[dict[str, Any]] = field(default_factory=list)
    results: list[tuple[int, bool]] = field(default_factory=list)
    advice: Any = None


class MazeWorld(WorldModel):
    """A grid maze with fixed and moving walls; navigators seek the goal, coaches advise."""

    tick_seconds = 0.01
    sense_latency = 1
    act_latency = 1
    min_sense_latency = 1
    min_act_latency = 1

    Params = MazeParams
    agent_types = {"random": RandomWalkAgent, "wall_follower": WallFollowerAgent,
                   "stale_greedy": StaleGreedyAgent}

    def __init__(self, **params: Any) -> None:
        self.params = MazeParams(**params)
        p = self.params
        self.layout: Layout | None = None
        if p.layout is not None:
            self.layout = load_layout(p.layout)
        elif p.layout_text is not None:
            self.layout = parse_layout(p.layout_text, "world.layout_text")
        elif p.maze_seed != "run":
            self.layout = self._generate(np.random.default_rng(p.maze_seed))
        if self.layout is not None:
            self._check_schedule(self.layout)
        self.ctx: WorldContext | None = None
        self._navs: dict[str, _Navigator] = {}
        self._coaches: list[str] = []
        self._described: set[str] = set()
        self.step = -1
        self.phase = 0
        self.counters = {"bumps": 0, "ignored_moves": 0, "advice_delivered": 0,
                         "advice_undelivered": 0, "slips": 0}
        self.reports: dict[str, dict[str, Any]] = {}
        self.recorder: ObservationRecorder | None = None
        self.finished: list[tuple[str, int, bool]] = []
        self._done = False

    # ---- construction -------------------------------------------------------------

    def _generate(self, rng: np.random.Generator) -> Layout:
        p = self.params
        return generate_layout(rng, p.width, p.height, loops=p.loops,
                               moving_walls=p.moving_walls, phases=p.phases)

    def _check_schedule(self, layout: Layout) -> None:
        steps = self.params.phase_steps
        if isinstance(steps, list) and len(steps) != layout.n_phases:
            raise ValueError(f"phase_steps lists {len(steps)} phases but the layout has "
                             f"{layout.n_phases}")
        per_phase = steps if isinstance(steps, list) else [steps] * layout.n_phases
        self._phase_of = np.repeat(np.arange(layout.n_phases), per_phase)

    def phase_at(self, step: int) -> int:
        """The wall phase during ``step``."""
        return int(self._phase_of[step % len(self._phase_of)])

    def setup(self, ctx: WorldContext) -> None:
        self.ctx = ctx
        p = self.params
        if self.layout is None:
            self.layout = self._generate(ctx.rng)
            self._check_schedule(self.layout)
        layout = self.layout
        self.plan = self._posted_plan(ctx.rng)
        for info in ctx.agents:
            if info.role in p.coach_roles:
                self._coaches.append(info.name)
            else:
                self._navs[info.name] = _Navigator(info.name, info.role)
        if p.observation_log is not None or p.keep_observations:
            logged = {n.name: n.role for n in self._navs.values() if self._logged(n)}
            header = make_header(layout.to_text(), logged, **self._rules(),
                                 width=layout.width, height=layout.height,
                                 goal=list(layout.goal), n_phases=layout.n_phases)
            self.recorder = ObservationRecorder(header, self._log_path(),
                                                keep=p.keep_observations)
        ctx.schedule(0, "step")
        ctx.sense_every([a.name for a in ctx.agents], p.step_ticks, first=0)

    def _log_path(self) -> Path | None:
        """Where the observation log goes: a relative name under the run's own folder
        (so two runs of a sweep never share a file), an absolute path as given."""
        name = self.params.observation_log
        if name is None:
            return None
        path = Path(name)
        if path.is_absolute():
            return path
        if ".." in path.parts:
            raise ConfigError(f"config error: world.observation_log: {name!r} leaves the run's "
                              "folder; give a name inside it, or an absolute path")
        if self.output_dir is None:
            raise ConfigError(f"config error: world.observation_log: {name!r} is relative, but "
                              "this run has no output folder; give an absolute path")
        return self.output_dir / path

    def _posted_plan(self, rng: np.random.Generator) -> list[str]:
        """The floor plan navigators are given: phase-0 walls, a share ``plan_error`` of
        the inner cells shown wrong (the maze was rebuilt after it was drawn)."""
        layout = self.layout
        assert layout is not None
        walls = layout.walls(0).copy()
        flip = rng.random(walls.shape) < self.params.plan_error
        flip[[0, -1], :] = False
        flip[:, [0, -1]] = False
        for x, y in (*layout.starts, layout.goal):
            flip[y, x] = False
        walls ^= flip
        return ["".join("#" if w else "." for w in row) for row in walls.tolist()]

    def _logged(self, nav: _Navigator) -> bool:
        roles = self.params.observe_roles
        return roles is None or nav.role in roles

    def _rules(self) -> dict[str, Any]:
        p = self.params.model_dump()
        assert self.layout is not None
        p["phase_steps"] = np.bincount(self._phase_of, minlength=self.layout.n_phases).tolist()
        return {k: p[k] for k in RULES_KEYS}

    # ---- the step clock -----------------------------------------------------------

    def on_event(self, payload: Any, t: SimTime) -> None:
        if payload != "step":
            return
        ctx, layout, p = self.ctx, self.layout, self.params
        assert ctx is not None and layout is not None
        k = t // p.step_ticks
        self.step = k
        self.phase = self.phase_at(k)
        for nav in self._navs.values():
            if nav.retired:
                continue
            if nav.in_episode:
                self._record(nav, k)
                if nav.reached_steps is not None:
                    self._finish(nav, nav.reached_steps, True)
                elif k - nav.start_step >= p.max_steps:
                    self._finish(nav, p.max_steps, False)
                else:
                    continue
            if len(nav.results) >= p.episodes:
                nav.retired = True
                continue
            self._start_episode(nav, k, ctx.rng)
            self._record(nav, k)
        ctx.schedule(t + p.step_ticks, "step")

    def _start_episode(self, nav: _Navigator, k: int, rng: np.random.Generator) -> None:
        layout = self.layout
        assert layout is not None
        if self.params.start == "random":
            cells = [c for c in layout.always_open if c != layout.goal]
        else:
            cells = list(layout.starts)
        nav.cell = cells[int(rng.integers(len(cells)))] if len(cells) > 1 else cells[0]
        nav.episode += 1
        nav.start_step = k
        nav.in_episode = True
        nav.reached_steps = None
        nav.send_plan = True

    def _finish(self, nav: _Navigator, steps: int, reached: bool) -> None:
        nav.in_episode = False
        nav.results.append((steps, reached))
        self.finished.append((nav.name, steps, reached))

    def _record(self, nav: _Navigator, k: int) -> None:
        if self.recorder is not None and self._logged(nav):
            self.recorder.add(nav.name, nav.episode, k, nav.cell[0], nav.cell[1],
                              self.phase_at(k))

    # ---- sensing --------------------------------------------------------------------

    def sense(self, agent: str, t: SimTime) -> Any:
        if self.ctx is None or self.layout is None:
            raise NotSetUpError("MazeWorld.sense called before setup")
        nav = self._navs.get(agent)
        if nav is None:
            return self._coach_view(agent)
        if nav.retired or not nav.in_episode:
            return None
        layout = self.layout
        x, y = nav.cell
        r = self.params.sense_radius
        walls = layout.walls(self.phase)
        near = [[cx, cy] for cy in range(max(0, y - r), min(layout.height, y + r + 1))
                for cx in range(max(0, x - r), min(layout.width, x + r + 1))
                if walls[cy, cx] and (cx, cy) != (x, y)]
        s: dict[str, Any] = {"step": self.step, "episode": nav.episode, "cell": [x, y],
                             "goal": list(layout.goal), "size": [layout.width, layout.height],
                             "phase": self.phase, "radius": r, "walls": near}
        if nav.send_plan:
            s["plan"] = self.plan
            nav.send_plan = False
        if nav.inbox:
            s["messages"] = nav.inbox
            nav.inbox = []
        return s

    def _coach_view(self, agent: str) -> dict[str, Any]:
        layout = self.layout
        assert layout is not None
        view: dict[str, Any] = {
            "step": self.step, "phase": self.phase,
            "agents": {n.name: [n.cell[0], n.cell[1], n.episode]
                       for n in self._navs.values() if n.in_episode},
        }
        if agent not in self._described:
            self._described.add(agent)
            view["world"] = {"layout": layout.to_text(), "rules": self._rules(),
                             "navigators": {n.name: n.role for n in self._navs.values()},
                             "coaches": list(self._coaches)}
        return view

    # ---- actions ------------------------------------------------------------------

    def parse_action(self, agent: str, raw: Any) -> Any:
        if isinstance(raw, str):
            if agent in self._navs and raw in MOVES:
                return raw
            who = "a navigator" if agent in self._navs else "a coach"
            raise ActionError(f"{who} cannot send {raw!r}"
                              + (" (moves are N, E, S, W)" if agent in self._navs else ""))
        if not isinstance(raw, dict):
            raise ActionError(f"a maze action is a move or an object, got {type(raw).__name__}")
        try:
            size = len(encode(raw))
        except (TypeError, ValueError) as exc:
            raise ActionError(f"an action must be JSON data: {exc}") from None
        if size > self.params.max_message_bytes:
            raise ActionError(f"action of {size} bytes exceeds max_message_bytes "
                              f"{self.params.max_message_bytes}")
        if set(raw) == {"report"}:
            if not isinstance(raw["report"], dict) or not all(
                    isinstance(k, str) for k in raw["report"]):
                raise ActionError("a report is an object with string keys")
            return raw
        if set(raw) == {"to", "advice"}:
            if agent not in self._coaches:
                raise ActionError(f"only coaches may send advice ({agent!r} is not one)")
            if raw["to"] not in self._navs:
                raise ActionError(f"advice to {raw['to']!r}, which is not a navigator")
            layout = self.layout
            assert layout is not None
            try:
                MazeAdvice.from_json(raw["advice"], layout.width, layout.height)
            except AdviceError as exc:
                raise ActionError(str(exc)) from None
            return raw
        raise ActionError(f"unknown action with keys {sorted(raw)} (expected a move, "
                          "{'report': ...} or {'to': ..., 'advice': ...})")

    def realize(self, agent: str, action: Any, t: SimTime) -> None:
        if isinstance(action, str):
            self._move(self._navs[agent], action, t)
        elif "report" in action:
            self.reports.setdefault(agent, {}).update(action["report"])
        else:
            nav = self._navs[action["to"]]
            if nav.retired:
                self.counters["advice_undelivered"] += 1
                return
            nav.inbox.append({"from": agent, "advice": action["advice"]})
            nav.advice = action["advice"]
            self.counters["advice_delivered"] += 1

    def _move(self, nav: _Navigator, move: str, t: SimTime) -> None:
        layout, p = self.layout, self.params
        assert layout is not None and self.ctx is not None
        j = (t - 1) // p.step_ticks
        if (not nav.in_episode or nav.reached_steps is not None or nav.moved_step == j
                or j < nav.start_step or j - nav.start_step >= p.max_steps):
            self.counters["ignored_moves"] += 1
            return
        nav.moved_step = j
        if p.slip and self.ctx.rng.random() < p.slip:
            others = [m for m in MOVE_NAMES if m != move]
            move = others[int(self.ctx.rng.integers(3))]
            self.counters["slips"] += 1
        dx, dy = MOVES[move]
        x, y = nav.cell[0] + dx, nav.cell[1] + dy
        if layout.is_wall(x, y, self.phase_at(j)):
            self.counters["bumps"] += 1
            return
        nav.cell = (x, y)
        if nav.cell == layout.goal:
            nav.reached_steps = j - nav.start_step + 1

    def agent_lost(self, agent: str, reason: str) -> None:
        nav = self._navs.get(agent)
        if nav is not None:
            nav.retired = True
            nav.in_episode = False

    def done(self) -> bool:
        if not self._done and self.ctx is not None:
            self._done = all(n.retired for n in self._navs.values())
        return self._done

    def finish(self) -> None:
        """The run ended: write out the observation log."""
        if self.recorder is not None:
            self.recorder.flush()

    def sample_action(self, agent: str, rng: np.random.Generator) -> Any:
        """A random valid action: a move for a navigator; a report or advice for a coach."""
        if agent in self._navs:
            return MOVE_NAMES[int(rng.integers(4))]
        if not self._navs or self.layout is None or rng.random() < 0.5:
            return {"report": {"sample": int(rng.integers(100))}}
        names = list(self._navs)
        w, h = self.layout.width, self.layout.height
        whole = [0, 0, 0, w - 1, h - 1]
        return {"to": names[int(rng.integers(len(names)))],
                "advice": {"regions": [whole], "rules": [[0, None, 0]]}}

    # ---- results --------------------------------------------------------------------

    def observations(self) -> ObservationLog:
        """The observation log kept in memory (``keep_observations = true``)."""
        if self.recorder is None or not self.recorder.keep:
            raise RuntimeError("observations are kept only with keep_observations = true")
        return self.recorder.log()

    def advice_received(self, agent: str) -> Any:
        """The last advice delivered to navigator ``agent`` (JSON data), or ``None``."""
        return self._navs[agent].advice

    def snapshot(self) -> Any:
        return {
            "step": self.step, "phase": self.phase,
            "navigators": {n.name: {"cell": list(n.cell), "episode": n.episode,
                                    "in_episode": n.in_episode, "retired": n.retired,
                                    "finished": len(n.results)}
                           for n in self._navs.values()},
            "counters": dict(self.counters), "reports": self.reports,
        }

    def metrics(self) -> dict[str, Any]:
        """Steps-to-goal series (all navigators, by role, by agent) and counters.

        ``steps_to_goal`` lists every finished episode in the order they
        finished; an episode cut off at ``max_steps`` counts as ``max_steps``.
        """
        by_role: dict[str, list[tuple[int, bool]]] = {}
        for nav in self._navs.values():
            by_role.setdefault(nav.role, []).extend(nav.results)
        layout = self.layout
        out: dict[str, Any] = _summary([(s, r) for _, s, r in self.finished])
        out["by_role"] = {role: _summary(res) for role, res in by_role.items()}
        out["by_agent"] = {n.name: _summary(n.results) for n in self._navs.values()}
        out.update(self.counters)
        out["reports"] = self.reports
        if layout is not None:
            out["n_phases"] = layout.n_phases
            out["moving_walls"] = layout.n_moving
            out["shortest_path"] = self._shortest_path(layout)
        return out

    def _shortest_path(self, layout: Layout) -> float:
        """Mean over possible starts of the shortest moves to the goal, all walls open."""
        dist = layout.distances(layout.goal)
        cells = (layout.starts if self.params.start == "layout"
                 else [c for c in layout.always_open if c != layout.goal])
        return float(np.mean([dist[y, x] for x, y in cells]))


def _summary(results: list[tuple[int, bool]]) -> dict[str, Any]:
    steps = [s for s, _ in results]
    return {
        "steps_to_goal": steps,
        "reached": [r for _, r in results],
        "episodes": len(steps),
        "mean_steps": float(np.mean(steps)) if steps else None,
        "success_rate": float(np.mean([r for _, r in results])) if results else None,
    }

