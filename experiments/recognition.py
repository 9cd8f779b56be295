"""The S3 learning curve as a figure: recognition accuracy against observed set plays.

:func:`recognition_figure` draws a
:class:`~coach.opponents.synthetic.RecognitionCurve` with the reports'
:func:`experiments.plots.curve_figure`: one line per true model and one for
all of them, each with its Wilson score interval over seeds.  The curve is
measured on synthetic set plays (:func:`~coach.opponents.synthetic.recognition_curve`)
or read from the games of the ``opponent_models`` study
(:func:`games_curve`: one line per opponent team, named by its true model).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from coach.opponents.synthetic import RecognitionCurve
from experiments.plots import curve_figure
from experiments.stats import Band


def recognition_bands(curve: RecognitionCurve, confidence: float = 0.95) -> dict[str, Band]:
    """One band per true model and ``"all models"``: accuracy per number of set plays, Wilson CI."""
    bands = {}
    for name in [*curve.models, None]:
        low, high = curve.interval(name, confidence)
        runs = curve.seeds * (1 if name else len(curve.models))
        bands[name or "all models"] = Band(curve.plays, curve.accuracy(name), low, high,
                                           np.full(curve.plays.size, runs))
    return bands


def recognition_figure(curve: RecognitionCurve, confidence: float = 0.95) -> Figure:
    """The learning curve: accuracy of the MAP model after n observed set plays, per true model."""
    fig = curve_figure(f"Opponent-model recognition ({curve.generator}, {curve.seeds} seeds "
                       "per model)", "accuracy (MAP model = true model)",
                       recognition_bands(curve, confidence), xlabel="observed set plays",
                       legend_title=f"true model, {confidence:.0%} Wilson interval")
    fig.axes[0].set_ylim(-0.02, 1.02)
    return fig


def games_curve(db: str | Path, metric: str = "correct", coach: str = "r-coach",
                study: str = "opponent_models") -> RecognitionCurve:
    """The learning curve of the games recorded in ``db`` by ``study``: per condition (an
    opponent team), the share of runs whose MAP model after ``n`` observed set plays was the
    true one (the coach's ``metric`` series; ``n = 0`` is the prior's answer, ``hold``).

    Every condition must have the same number of finished runs (the Wilson intervals are
    per condition); raises ``ValueError`` otherwise or if nothing is recorded.
    """
    from experiments.store import open_existing

    with open_existing(db) as store:
        rows = [r for r in store.rows() if r["study"] == study and r["status"] == "done"]
    if not rows:
        raise ValueError(f"{db}: no finished runs of study {study!r}")
    series: dict[str, list[list[int]]] = {}
    truth: dict[str, str] = {}
    for r in rows:
        agent = r["metrics"]["agents"][coach]
        name = f"{r['condition'].partition('=')[2]} ({_truth(r['config'], coach)})"
        series.setdefault(name, []).append(agent[metric])
        truth[name] = _truth(r["config"], coach)
    counts = {len(v) for v in series.values()}
    if len(counts) != 1:
        raise ValueError(f"{db}: conditions have different numbers of finished runs "
                         f"({ {k: len(v) for k, v in series.items()} })")
    plays = max(len(x) for v in series.values() for x in v)
    curve = RecognitionCurve(tuple(series), counts.pop(), plays, f"games, {metric}")
    for name, runs in series.items():
        hits = np.array([x + [0] * (plays - len(x)) for x in runs]).sum(axis=0)
        prior = len(runs) if truth[name] == "hold" else 0  # the uniform prior's tie: hold
        curve.correct[name] = np.concatenate([[prior], hits]).astype(np.int64)
    return curve


def _truth(config: dict, coach: str) -> str:
    agent = next(a for a in config["agents"] if a["name"] == coach)
    return str(agent["params"]["truth"])


def main(argv: list[str] | None = None) -> int:
    """``python -m experiments.recognition [--seeds N] [--plays N] [--out DIR]``: the README
    curve; ``--games DB``: the curve of the ``opponent_models`` games recorded in ``DB``."""
    import argparse

    from coach.opponents.synthetic import HARD_SETTING, recognition_curve
    from experiments.plots import save_figure

    parser = argparse.ArgumentParser(prog="python -m experiments.recognition")
    parser.add_argument("--seeds", type=int, default=200)
    parser.add_argument("--plays", type=int, default=10)
    parser.add_argument("--generator", choices=("simulate", "sample"), default="simulate")
    parser.add_argument("--out", type=Path, help="folder for recognition.png")
    parser.add_argument("--games", type=Path, help="an opponent_models results database")
    parser.add_argument("--metric", default="correct",
                        help="with --games: correct, correct_fitted, correct_full_pace, "
                             "correct_still or correct_blind")
    args = parser.parse_args(argv)
    if args.games:
        try:
            curve = games_curve(args.games, args.metric)
        except (ValueError, KeyError, OSError) as exc:
            parser.error(f"--games {args.games}: {exc}")
        print(f"{curve.generator}: {curve.seeds} games per opponent team")
        print(curve.table())
        if args.out:
            args.out.mkdir(parents=True, exist_ok=True)
            fig = recognition_figure(curve)
            fig.axes[0].set_title(f"Recognition in games ({args.metric}, {curve.seeds} games "
                                  "per team)")
            print(save_figure(fig, args.out / f"recognition_games_{args.metric}.png"))
        return 0
    curve = recognition_curve(seeds=args.seeds, max_plays=args.plays, generator=args.generator,
                              **HARD_SETTING)
    print(f"generator {curve.generator}, {curve.seeds} seeds per true model, {curve.settings}")
    print(curve.table())
    low, high = curve.interval()
    print("all models, 95 % Wilson interval: " + ", ".join(
        f"{n}: [{lo:.3f}, {hi:.3f}]" for n, (lo, hi) in enumerate(zip(low, high, strict=True))))
    print(f"set plays to stay >= 90 %: {curve.plays_to_reach(0.9)}")
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        print(save_figure(recognition_figure(curve), args.out / "recognition.png"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
