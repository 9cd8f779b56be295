"""Angles as the server computes them (``src/utility.h``): same constants, same operations."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["EPS", "RAD2DEG", "DEG2RAD", "TWO_PI", "normalize", "normalize_array"]

EPS = 1.0e-10
RAD2DEG = 180.0 / math.pi  # Rad2Deg(a) = a * RAD2DEG (not a * 180 / pi: the rounding differs)
DEG2RAD = math.pi / 180.0
TWO_PI = 2.0 * math.pi


def normalize(a: float) -> float:
    """``normalize_angle``: into [-pi, pi] (fmod beyond 2 pi, then one wrap)."""
    if abs(a) > TWO_PI:
        a = math.fmod(a, TWO_PI)
    if a < -math.pi:
        a += TWO_PI
    if a > math.pi:
        a -= TWO_PI
    return a


def normalize_array(a: np.ndarray) -> np.ndarray:
    """:func:`normalize`, element-wise (a new array; the wraps are masked in-place ufuncs)."""
    big = np.abs(a) > TWO_PI
    if big.any():  # rare: sums of several angles
        a = np.where(big, np.fmod(a, TWO_PI), a)
    else:
        a = a.copy()
    np.add(a, TWO_PI, out=a, where=a < -math.pi)
    np.subtract(a, TWO_PI, out=a, where=a > math.pi)
    return a
