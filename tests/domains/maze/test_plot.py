"""Pictures: the maze with regions, advice arrows and a trajectory; the data-size curve."""

from __future__ import annotations

import struct

import numpy as np
from matplotlib.colors import to_rgb
from matplotlib.image import imread

from domains.maze.advice import MazeAdvice
from domains.maze.layout import load_layout
from domains.maze.plot import render, render_curve
from domains.maze.regions import RegionGrid


def png_size(path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def test_render_draws_one_panel_or_one_per_phase(tmp_path):
    layout = load_layout("rooms9")
    grid = RegionGrid(9, 9, 3, 3, layout.goal)
    plain = MazeAdvice(grid.rects, {(r, None): min(r + 1, 9) for r in range(9)})
    phased = MazeAdvice(grid.rects, {(r, p): min(r + 1, 9) for r in range(9) for p in (0, 1)})
    one = render(layout, tmp_path / "one.png", advice=plain, trajectory=[(1, 1), (2, 1), (2, 2)],
                 title="plain")
    two = render(layout, tmp_path / "two.png", advice=phased, trajectory=[(1, 1), (1, 2)])
    regions = render(layout, tmp_path / "sub" / "regions.png", regions=grid)
    (w1, h1), (w2, h2) = png_size(one), png_size(two)
    assert w2 > 1.8 * w1 and abs(h2 - h1) < 0.1 * h1      # two panels side by side
    assert png_size(regions)[0] == w1


CURVE = {"advised": [(100, 900, 800, 1000), (400, 170, 50, 290), (1600, 43, 38, 48)]}
BLUE = to_rgb("#1f77b4")  # the first series' colour


def pixels(path) -> np.ndarray:
    return imread(path)[..., :3]


def coloured(img: np.ndarray, rgb, tol: float = 0.02) -> int:
    return int((np.abs(img - np.array(rgb)).max(axis=2) < tol).sum())


def test_render_curve_draws_the_curve_its_band_and_the_baselines(tmp_path):
    with_base = render_curve(CURVE, tmp_path / "curve.png", baselines={"wall follower": 146.5})
    plain = render_curve(CURVE, tmp_path / "plain.png")
    assert png_size(with_base) == png_size(plain) == (7 * 120, round(4.2 * 120))  # inches x dpi
    img, bare = pixels(with_base), pixels(plain)
    assert coloured(img, BLUE) > 500                                   # the line and markers
    assert coloured(img, [0.8 + 0.2 * c for c in BLUE]) > 10_000       # the 20 % band
    # The baseline is a dashed line across the axes: a row where most pixels change.
    changed = (np.abs(img - bare).max(axis=2) > 0.1).sum(axis=1)
    assert changed.max() > 0.5 * img.shape[1]
