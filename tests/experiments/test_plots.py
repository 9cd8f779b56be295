"""Report bar charts: a few conditions stand side by side, many lie in labelled rows."""

from __future__ import annotations

import numpy as np
from matplotlib.image import imread

from experiments.plots import DPI, HORIZONTAL_FROM, bar_chart
from experiments.stats import describe


def _chart(tmp_path, n: int):
    rng = np.random.default_rng(n)
    conditions = [f"opponent=team{i},plan=level_with_a_long_name{i}" for i in range(n)]
    samples = [rng.uniform(0, 1, 30).tolist() for _ in range(n)]
    path = bar_chart(tmp_path / f"bar_{n}.png", "t", "share", conditions,
                     [describe(s) for s in samples], samples)
    return imread(path).shape[:2]  # (height, width) in pixels


def test_a_few_conditions_stand_side_by_side(tmp_path):
    height, width = _chart(tmp_path, 4)
    assert width > height
    assert 4 < HORIZONTAL_FROM


def test_many_conditions_lie_in_rows_and_the_figure_grows_down_not_across(tmp_path):
    assert 12 >= HORIZONTAL_FROM
    h12, w12 = _chart(tmp_path, 12)
    h24, w24 = _chart(tmp_path, 24)
    assert h24 > w24  # taller than wide: one row per condition
    assert w24 == w12 <= 12 * DPI  # the width does not grow with the conditions ...
    assert h24 > 1.7 * h12  # ... the height does, about in proportion
