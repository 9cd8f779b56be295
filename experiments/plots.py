"""PNG figures of a report: bar charts per condition and learning curves with bands.

Figures are drawn on :class:`matplotlib.figure.Figure` objects with the Agg
canvas directly (no pyplot), so no global state, GUI backend or display is
involved and reports can be rendered from any process.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from experiments.stats import Band, Described

DPI = 120


def save_figure(fig: Figure, path: Path) -> Path:
    """Write ``fig`` as a PNG at the reports' resolution (Agg canvas); returns ``path``."""
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=DPI)
    return path


#: above this many conditions the bars lie horizontally, one labelled row each
HORIZONTAL_FROM = 9


def bar_chart(path: Path, title: str, ylabel: str, conditions: Sequence[str],
              described: Sequence[Described], samples: Sequence[Sequence[float]],
              confidence: float = 0.95) -> Path:
    """Bars of each condition's mean with its CI, and every run as a dot.

    Up to :data:`HORIZONTAL_FROM` - 1 conditions stand side by side, their labels
    under them; more lie in rows, top to bottom in the given order, so long
    condition names stay readable."""
    n = len(conditions)
    horizontal = n >= HORIZONTAL_FROM
    size = (9.0, 0.32 * n + 1.6) if horizontal else (max(5.0, 1.2 * n + 2.0), 4.2)
    fig = Figure(figsize=size, layout="constrained")
    ax = fig.add_subplot()
    x = np.arange(n)
    means = np.array([d.mean for d in described])
    low = np.array([d.ci_low for d in described])
    high = np.array([d.ci_high for d in described])
    err = np.vstack([np.nan_to_num(means - low), np.nan_to_num(high - means)])
    label = f"mean, {confidence:.0%} CI"
    if horizontal:
        ax.barh(x, means, color="#9ecae1", edgecolor="#3182bd", zorder=1, label=label)
        ax.errorbar(means, x, xerr=err, fmt="none", ecolor="black", capsize=3, zorder=3)
    else:
        ax.bar(x, means, color="#9ecae1", edgecolor="#3182bd", zorder=1, label=label)
        ax.errorbar(x, means, yerr=err, fmt="none", ecolor="black", capsize=5, zorder=3)
    for i, values in enumerate(samples):
        if len(values):
            # Spread the dots evenly (not randomly) so the figure is reproducible.
            offsets = np.linspace(-0.25, 0.25, len(values)) if len(values) > 1 else [0.0]
            at = i + np.asarray(offsets)
            xy = (values, at) if horizontal else (at, values)
            ax.scatter(*xy, s=9, color="#08306b", alpha=0.6, zorder=2,
                       label="runs" if i == 0 else None)
    if horizontal:
        ax.set_yticks(x, list(conditions))
        ax.invert_yaxis()  # the first condition on top
        ax.set_xlabel(ylabel)
    else:
        ax.set_xticks(x, [c.replace(",", "\n") for c in conditions])
        ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(loc="best", fontsize="small")
    return save_figure(fig, path)


def curve_figure(title: str, ylabel: str, bands: dict[str, Band], *, xlabel: str = "episode",
                 logy: bool = False, legend_title: str | None = None) -> Figure:
    """One line per entry of ``bands`` (its mean over runs per episode) with its CI band.

    The keys of ``bands`` are the legend entries; an empty band draws nothing.
    """
    fig = Figure(figsize=(7.5, 4.5), layout="constrained")
    ax = fig.add_subplot()
    for label, band in bands.items():
        if band.episode.size == 0:
            continue
        (line,) = ax.plot(band.episode, band.mean, label=label, linewidth=1.5)
        ok = np.isfinite(band.low) & np.isfinite(band.high)
        ax.fill_between(band.episode, band.low, band.high, where=ok, alpha=0.2,
                        color=line.get_color(), linewidth=0)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    if ax.lines:
        ax.legend(loc="best", fontsize="small", title=legend_title, title_fontsize="small")
    return fig


def learning_curves(path: Path, title: str, ylabel: str, bands: dict[str, Band],
                    confidence: float = 0.95) -> Path:
    """Every condition's learning curve (mean over runs per episode) with its CI band."""
    fig = curve_figure(f"{title} (mean and {confidence:.0%} CI over runs)", ylabel, bands)
    return save_figure(fig, path)
