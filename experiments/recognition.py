"""The S3 learning curve as a figure: recognition accuracy against observed set plays.

:func:`recognition_figure` draws a
:class:`~coach.opponents.synthetic.RecognitionCurve` with the reports'
:func:`experiments.plots.curve_figure`: one line per true model and one for
all of them, each with its Wilson score interval over seeds.
"""

from __future__ import annotations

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


def main(argv: list[str] | None = None) -> int:
    """``python -m experiments.recognition [--seeds N] [--plays N] [--out DIR]``: the README curve."""
    import argparse
    from pathlib import Path

    from coach.opponents.synthetic import HARD_SETTING, recognition_curve
    from experiments.plots import save_figure

    parser = argparse.ArgumentParser(prog="python -m experiments.recognition")
    parser.add_argument("--seeds", type=int, default=200)
    parser.add_argument("--plays", type=int, default=10)
    parser.add_argument("--generator", choices=("simulate", "sample"), default="simulate")
    parser.add_argument("--out", type=Path, help="folder for recognition.png")
    args = parser.parse_args(argv)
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
