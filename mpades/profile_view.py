"""Presenting think-time profiles: tables, JSON rows and histograms."""

from __future__ import annotations

import math
from typing import Any

from rich.console import Console
from rich.markup import escape
from rich.table import Table

_NUMBERS = ("mean_s", "p50_s", "p95_s", "max_s", "total_s", "cpu_s", "total_ticks", "share")


def _number(value: Any) -> bool:
    return (isinstance(value, int | float) and not isinstance(value, bool)
            and math.isfinite(value))


def summary_problem(summary: Any) -> str | None:
    """Why ``summary`` cannot be shown as a think-time profile (``None`` if it can).

    Checks every field the table, the JSON rows and the histogram read, so a
    damaged ``summary.json`` is a one-line error, never a traceback.
    """
    if not isinstance(summary, dict) or not isinstance(summary.get("think"), dict):
        return "not an mpades run summary (no 'think' section)"
    for key in ("sim_time", "tick_seconds"):
        if summary.get(key) is not None and not _number(summary[key]):
            return f"{key} must be a number, not {summary[key]!r:.40}"
    if summary.get("tick_seconds") is not None and summary["tick_seconds"] <= 0:
        return "tick_seconds must be > 0"
    for agent, st in summary["think"].items():
        if not isinstance(st, dict):
            return f"think.{agent}: not a table of statistics"
        cycles = st.get("cycles", 0)
        if isinstance(cycles, bool) or not isinstance(cycles, int) or cycles < 0:
            return f"think.{agent}.cycles must be a whole number >= 0, not {cycles!r:.40}"
        for key in _NUMBERS:
            if st.get(key) is not None and not _number(st[key]):
                return f"think.{agent}.{key} must be a number, not {st[key]!r:.40}"
        hist = st.get("histogram")
        if hist is not None:
            if not isinstance(hist, dict):
                return f"think.{agent}.histogram must map ticks to cycles"
            for k, v in hist.items():
                if not (str(k).lstrip("-").isdigit() and len(str(k)) < 20 and _number(v)):
                    return f"think.{agent}.histogram: bad entry {k!r:.20}: {v!r:.20}"
    return None


def profile_rows(summary: dict[str, Any]) -> list[dict[str, Any]]:
    """One row per agent: cycles, mean/p50/p95/max/total think time (s), share, and the
    CPU seconds its think calls took (``cpu_s``; ``cpu_mean_s`` per cycle: 0 unless measured)."""
    sim_time = summary.get("sim_time") or 0
    rows = []
    for agent, st in summary["think"].items():
        total = st.get("total_ticks", 0)
        rows.append({
            "agent": agent,
            "mode": st.get("mode"),
            "cycles": st.get("cycles", 0),
            "mean_s": st.get("mean_s", 0.0),
            "p50_s": st.get("p50_s", 0.0),
            "p95_s": st.get("p95_s", 0.0),
            "max_s": st.get("max_s", 0.0),
            "total_s": st.get("total_s", 0.0),
            "cpu_s": st.get("cpu_s", 0.0),
            "cpu_mean_s": st.get("cpu_s", 0.0) / st["cycles"] if st.get("cycles") else 0.0,
            "share": st.get("share", total / sim_time if sim_time else 0.0),
            "lost": st.get("lost"),
        })
    return rows


def render_think_table(summary: dict[str, Any], console: Console | None = None) -> None:
    """Print the per-agent think-time table (times in milliseconds); measured agents also
    show the mean CPU time of a cycle (``cpu``), which a cycle's whole ticks round up."""
    console = console or Console(width=120)
    table = Table(title="think time per agent (ms of simulated time)")
    rows = profile_rows(summary)
    measured = any(r["mode"] == "measured" for r in rows)
    cols = ("agent", "mode", "cycles", "mean", "p50", "p95", "max", "total", "share")
    for col in cols + (("cpu",) if measured else ()):
        table.add_column(col, justify="left" if col in ("agent", "mode") else "right")
    shown = rows if len(rows) <= 40 else rows[:20] + rows[-20:]
    for r in shown:
        name = r["agent"] + (" (lost)" if r["lost"] else "")
        table.add_row(
            escape(name), escape(str(r["mode"])), str(r["cycles"]),
            *(f"{r[k] * 1000:.2f}" for k in ("mean_s", "p50_s", "p95_s", "max_s", "total_s")),
            f"{r['share'] * 100:.1f}%",
            *((f"{r['cpu_mean_s'] * 1000:.3f}" if r["mode"] == "measured" else "-",)
              if measured else ()),
        )
    console.print(table)
    if len(rows) > len(shown):
        console.print(f"({len(rows) - len(shown)} agents not shown; use --json)")


#: Panels drawn by :func:`plot_histograms`; more agents are summarised in the title.
MAX_PANELS = 24
#: Up to this many panels go in one column; more in two (a soccer game's 22 players and a coach)
ONE_COLUMN = 12


def plot_histograms(summary: dict[str, Any], path: str, log: bool = False) -> None:
    """Write a PNG of think times: one panel per agent (up to :data:`MAX_PANELS`).

    Panels share the x axis (ms of simulated time per cycle), so agents
    compare at a glance; each marks its p50, p95 and max, so the tail shows
    even when a few cycles make it.  ``log`` draws counts on a log axis.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tick = summary.get("tick_seconds") or 1.0
    items = [(a, st) for a, st in summary["think"].items() if st.get("histogram")]
    shown = items[:MAX_PANELS]
    columns = 1 if len(shown) <= ONE_COLUMN else 2
    n = max(1, -(-len(shown) // columns))
    fig, axes = plt.subplots(n, columns, figsize=(7 * columns, 1.2 + 1.3 * n), sharex=True,
                             squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (agent, st) in enumerate(shown):
        ax = axes[i % n][i // n]
        hist = {int(k): v for k, v in st["histogram"].items()}
        xs = sorted(hist)
        ax.bar([x * tick * 1000 for x in xs], [hist[x] for x in xs], width=tick * 1000 * 0.9,
               color=colors[i % len(colors)], label=str(agent))
        for key, style in (("p50_ticks", ":"), ("p95_ticks", "--"), ("max_ticks", "-")):
            ax.axvline(st.get(key, 0) * tick * 1000, color="0.3", linestyle=style,
                       linewidth=0.8)
        if log:
            ax.set_yscale("log")
        ax.set_ylabel("cycles")
        cycles = st.get("cycles", 0)
        cpu = (f", cpu {st['cpu_s'] / cycles * 1000:.3g} ms"
               if st.get("mode") == "measured" and cycles and st.get("cpu_s") else "")
        ax.set_title(f"{agent} ({st.get('mode')}): {cycles} cycles, p50 "
                     f"{st.get('p50_s', 0) * 1000:g} / p95 {st.get('p95_s', 0) * 1000:g} / max "
                     f"{st.get('max_s', 0) * 1000:g} ms{cpu}", fontsize="small", loc="left")
    for i in range(len(shown), n * columns):  # the second column's empty last panel
        axes[i % n][i // n].set_visible(False)
    for c in range(columns):
        bottom = axes[min(n, len(shown) - c * n) - 1 if shown else 0][c]
        bottom.set_xlabel("think time per cycle (ms simulated; lines: p50, p95, max)")
        bottom.xaxis.set_tick_params(labelbottom=True)
    more = f" (first {len(shown)} of {len(items)} agents)" if len(items) > len(shown) else ""
    fig.suptitle(f"think-time histogram per agent{more}")
    if not shown:
        axes[0][0].text(0.5, 0.5, "no think cycles", ha="center", va="center")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
