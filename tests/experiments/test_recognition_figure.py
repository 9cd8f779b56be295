"""The S3 learning-curve figure from a recognition curve."""

import pytest

from coach.opponents.synthetic import HARD_SETTING, recognition_curve
from experiments.plots import save_figure
from experiments.recognition import recognition_bands, recognition_figure


def test_figure_has_a_line_per_true_model_and_one_overall(tmp_path):
    curve = recognition_curve(seeds=4, max_plays=3, **HARD_SETTING)
    bands = recognition_bands(curve)
    assert list(bands) == [*curve.models, "all models"]
    assert bands["all models"].mean == pytest.approx(curve.accuracy())
    assert (bands["hold"].n == 4).all() and (bands["all models"].n == 20).all()
    fig = recognition_figure(curve)
    labels = [line.get_label() for line in fig.axes[0].lines]
    assert labels == list(bands)
    path = save_figure(fig, tmp_path / "curve.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
