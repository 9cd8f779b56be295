"""The learned soccer advice drawn on the field: one arrow per advised region (matplotlib, Agg).

:func:`render_advice` draws the pitch in our frame (we attack to the right), the grid of
regions with their names, and for each rule of :func:`coach.amdp.soccer_clang.rules` an
arrow from its region's centre: a pass (solid) or a dribble (short, thick) to the target
region's centre, a shot to the goal's centre, a clearance (dashed) to where clears from
there ended; ``hold`` is a ring.  Arrows are shaded by the rule's gain over the observed
play (darker: worth more), and the first ``label_top`` rules carry their rank.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from coach.amdp.soccer import HALF_LENGTH, HALF_WIDTH, SoccerModel
from coach.amdp.soccer_clang import Rule, rules

_STYLE = {"pass": ("#1f5fbf", "-", 1.8), "dribble": ("#2a8f3a", "-", 3.2),
          "shoot": ("#c0392b", "-", 2.2), "clear": ("#7f5a1f", "--", 1.8)}


def _centre(box: tuple[float, float, float, float]) -> tuple[float, float]:
    x0, y0, x1, y1 = box
    return (x0 + x1) / 2, (y0 + y1) / 2


def render_advice(model: SoccerModel, path: str | Path, *, advice: Sequence[Rule] | None = None,
                  title: str | None = None, label_top: int = 5, dpi: int = 120) -> Path:
    """Write a PNG of ``model``'s advice (``advice``: these of its rules, default all) on the
    field to ``path``; returns the path."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle, FancyArrowPatch, Rectangle

    a = model.abstraction
    fig = Figure(figsize=(9.0, 6.4))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    ax.add_patch(Rectangle((-HALF_LENGTH, -HALF_WIDTH), 2 * HALF_LENGTH, 2 * HALF_WIDTH,
                           facecolor="#e9f3e4", edgecolor="#777777"))
    ax.plot([0, 0], [-HALF_WIDTH, HALF_WIDTH], color="#999999", lw=0.8)
    for side in (-1, 1):  # penalty areas and goals
        x = side * HALF_LENGTH
        ax.add_patch(Rectangle((x - side * 16.5 if side > 0 else x, -20.16), 16.5, 40.32,
                               fill=False, edgecolor="#999999", lw=0.8))
        ax.plot([x, x], [-7.01, 7.01], color="#333333", lw=4)
    for g in range(a.n_regions):
        x0, y0, x1, y1 = a.region_box(g)
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="#bbbbbb",
                               lw=0.6, ls=":"))
        ax.text(x0 + 0.8, y0 + 0.8, a.region_name(g), fontsize=7, color="#888888",
                ha="left", va="top")
    advice = list(rules(model) if advice is None else advice)
    gains = [r.gain for r in advice] or [1.0]
    top = max(gains) or 1.0
    for rank, r in enumerate(advice, start=1):
        start = _centre(a.region_box(r.regions[0]))
        verb = r.action.split(" ", 1)[0]
        shade = 0.35 + 0.65 * max(0.0, r.gain) / top
        if verb == "hold":
            ax.add_patch(Circle(start, 2.5, fill=False, edgecolor="#555555", lw=2, alpha=shade))
            end = start
        else:
            end = (HALF_LENGTH, 0.0) if verb == "shoot" else _centre(a.region_box(r.regions[-1]))
            colour, ls, lw = _STYLE[verb]
            ax.add_patch(FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=14,
                                         color=colour, ls=ls, lw=lw, alpha=shade,
                                         shrinkA=2, shrinkB=4))
        ax.plot(*start, "o", color="#333333", ms=3)
        if rank <= label_top:
            ax.text(start[0], start[1] - 2.2, f"{rank}", fontsize=8, ha="center", va="top",
                    color="#222222", fontweight="bold")
    ax.set_xlim(-HALF_LENGTH - 3, HALF_LENGTH + 3)
    ax.set_ylim(HALF_WIDTH + 3, -HALF_WIDTH - 3)  # y down, as the viewer and the server draw it
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title or f"advice learned from {model.games} game(s): {len(advice)} rules",
                 fontsize=11)
    fig.text(0.5, 0.01, "we attack to the right   blue: pass   green: dribble   red: shoot   "
             "brown dashed: clear   ring: hold   darker: larger gain over the observed play   "
             "digit: rank (sent first)", ha="center", va="bottom", fontsize=7, color="#555555")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    return path
