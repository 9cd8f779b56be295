"""Statistics for reports: t CIs, Welch's and paired tests, bootstrap CIs, curves.

Everything is deterministic: the bootstrap draws from a Generator seeded by
the caller.  Degenerate samples (fewer than two values, or no variance) get
explicit, documented answers instead of NaNs from deep inside SciPy.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats


@dataclass(frozen=True)
class Described:
    """A sample's size, mean, standard deviation and t confidence interval of the mean."""

    n: int
    mean: float
    sd: float
    ci_low: float
    ci_high: float


def describe(values: Sequence[float], confidence: float = 0.95) -> Described:
    """Mean and ``confidence`` Student-t interval; the interval is NaN for n < 2."""
    x = np.asarray(values, dtype=float)
    n = int(x.size)
    if n == 0:
        return Described(0, math.nan, math.nan, math.nan, math.nan)
    mean = float(x.mean())
    if n == 1:
        return Described(1, mean, math.nan, math.nan, math.nan)
    sd = float(x.std(ddof=1))
    if sd == 0.0:
        return Described(n, mean, 0.0, mean, mean)
    low, high = stats.t.interval(confidence, n - 1, loc=mean, scale=sd / math.sqrt(n))
    return Described(n, mean, sd, float(low), float(high))


def binomial_greater(successes: int, trials: int, rate: float, greater: bool = True) -> float:
    """One-sided exact binomial test: the p-value of a success rate above ``rate`` (below it
    with ``greater=False``) after ``successes`` of ``trials``."""
    return float(stats.binomtest(successes, trials, rate,
                                 alternative="greater" if greater else "less").pvalue)


def welch_greater(a: Sequence[float], b: Sequence[float], margin: float = 0.0
                  ) -> tuple[float, float]:
    """One-sided Welch's t-test of ``mean(a) - mean(b) > margin``: ``(t, p)``.

    Needs at least two values on each side (else ``(nan, nan)``).  If neither
    sample varies, the difference is known exactly: ``p`` is 0 if it exceeds
    ``margin`` and 1 otherwise (``t`` is then +/-inf or 0).
    """
    x = np.asarray(a, dtype=float) - margin
    y = np.asarray(b, dtype=float)
    if x.size < 2 or y.size < 2:
        return math.nan, math.nan
    if np.ptp(x) == 0 and np.ptp(y) == 0:
        diff = float(x[0] - y[0])
        if diff > 0:
            return math.inf, 0.0
        return (-math.inf if diff < 0 else 0.0), 1.0
    with warnings.catch_warnings():
        # SciPy warns of precision loss when one sample is constant; its
        # variance is then exactly 0, which is what Welch's test should use.
        warnings.simplefilter("ignore", RuntimeWarning)
        res = stats.ttest_ind(x, y, equal_var=False, alternative="greater")
    return float(res.statistic), float(res.pvalue)


def _mean_difference(x: np.ndarray, y: np.ndarray, axis: int = -1) -> np.ndarray:
    return np.mean(x, axis=axis) - np.mean(y, axis=axis)


def bootstrap_difference(a: Sequence[float], b: Sequence[float], confidence: float = 0.95,
                         resamples: int = 9999, seed: int = 0) -> tuple[float, float]:
    """A ``confidence`` bootstrap CI (BCa) of ``mean(a) - mean(b)``, independent samples.

    Needs at least two values on each side (else ``(nan, nan)``).  If neither
    sample varies the interval is the exact difference; if BCa is undefined
    (every resample gives the same difference) the percentile interval is used.
    """
    x = np.asarray(a, dtype=float)
    y = np.asarray(b, dtype=float)
    if x.size < 2 or y.size < 2:
        return math.nan, math.nan
    if np.ptp(x) == 0 and np.ptp(y) == 0:
        diff = float(x[0] - y[0])
        return diff, diff
    for method in ("BCa", "percentile"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", stats.DegenerateDataWarning)
            res = stats.bootstrap((x, y), _mean_difference, n_resamples=resamples,
                                  confidence_level=confidence, method=method, vectorized=True,
                                  rng=np.random.default_rng(seed))
        low, high = float(res.confidence_interval.low), float(res.confidence_interval.high)
        if math.isfinite(low) and math.isfinite(high):
            return low, high
    return math.nan, math.nan


def paired_greater(a: Sequence[float], b: Sequence[float], margin: float = 0.0,
                   test: str = "paired_t") -> tuple[float, float]:
    """One-sided paired test of ``a[i] - b[i] > margin``: ``(statistic, p)``.

    ``test`` is ``paired_t`` (SciPy's ``ttest_rel``) or ``wilcoxon`` (the
    signed-rank test).  Needs at least two pairs (else ``(nan, nan)``).  If
    every difference is the same, it is known exactly: ``p`` is 0 if it
    exceeds ``margin`` and 1 otherwise.
    """
    x = np.asarray(a, dtype=float)
    y = np.asarray(b, dtype=float)
    if x.size != y.size:
        raise ValueError(f"paired samples differ in size: {x.size} and {y.size}")
    d = x - y - margin
    if d.size < 2:
        return math.nan, math.nan
    if np.ptp(d) == 0:
        return (math.inf, 0.0) if d[0] > 0 else ((-math.inf if d[0] < 0 else 0.0), 1.0)
    if test == "wilcoxon":
        res = stats.wilcoxon(d, alternative="greater", zero_method="zsplit")
    else:
        res = stats.ttest_1samp(d, 0.0, alternative="greater")
    return float(res.statistic), float(res.pvalue)


def _did(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, axis: int = -1
         ) -> np.ndarray:
    return (np.mean(a, axis=axis) - np.mean(b, axis=axis)
            - (np.mean(c, axis=axis) - np.mean(d, axis=axis)))


def bootstrap_did(samples: Sequence[Sequence[float]], confidence: float = 0.95,
                  resamples: int = 9999, seed: int = 0, paired: bool = False
                  ) -> tuple[float, float]:
    """A ``confidence`` bootstrap CI (BCa) of ``(mean a - mean b) - (mean c - mean d)``.

    ``samples`` is ``[a, b, c, d]``.  With ``paired`` (the four share seeds,
    aligned by index) seeds are resampled together, otherwise each sample on
    its own.  Needs at least two values in each (else ``(nan, nan)``); with
    no variation at all the interval is the exact value.
    """
    xs = [np.asarray(s, dtype=float) for s in samples]
    if len(xs) != 4:
        raise ValueError(f"a difference of differences needs 4 samples, got {len(xs)}")
    if min(x.size for x in xs) < 2:
        return math.nan, math.nan
    if paired:
        data: tuple[np.ndarray, ...] = (xs[0] - xs[1] - xs[2] + xs[3],)
        statistic: Any = np.mean
    else:
        data, statistic = tuple(xs), _did
    if all(np.ptp(x) == 0 for x in data):
        value = float(statistic(*data))
        return value, value
    for method in ("BCa", "percentile"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", stats.DegenerateDataWarning)
            res = stats.bootstrap(data, statistic, n_resamples=resamples,
                                  confidence_level=confidence, method=method, vectorized=True,
                                  rng=np.random.default_rng(seed))
        low, high = float(res.confidence_interval.low), float(res.confidence_interval.high)
        if math.isfinite(low) and math.isfinite(high):
            return low, high
    return math.nan, math.nan


@dataclass(frozen=True)
class Band:
    """A learning curve: per-episode mean and t CI over runs, and how many runs each has."""

    episode: np.ndarray
    mean: np.ndarray
    low: np.ndarray
    high: np.ndarray
    n: np.ndarray


def smooth(series: np.ndarray, window: int) -> np.ndarray:
    """Trailing moving average over ``window`` episodes (shorter at the start)."""
    if window <= 1 or series.size == 0:
        return series
    cum = np.cumsum(np.insert(series, 0, 0.0))
    idx = np.arange(1, series.size + 1)
    start = np.maximum(0, idx - window)
    return (cum[idx] - cum[start]) / (idx - start)


def curve_band(series: Sequence[np.ndarray], confidence: float = 0.95, window: int = 1) -> Band:
    """Mean and t confidence band, episode by episode, of runs' (smoothed) series.

    Runs may have series of different lengths: each episode uses the runs
    that reached it (``n``); the band is NaN where fewer than two did.
    """
    if not series:
        empty = np.zeros(0)
        return Band(empty, empty, empty, empty, empty.astype(int))
    length = max(s.size for s in series)
    grid = np.full((len(series), length), np.nan)
    for i, s in enumerate(series):
        grid[i, : s.size] = smooth(np.asarray(s, dtype=float), window)
    n = np.sum(~np.isnan(grid), axis=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN / single-run columns
        mean = np.nanmean(grid, axis=0)
        sd = np.nanstd(grid, axis=0, ddof=1)
    sem = sd / np.sqrt(np.maximum(n, 1))
    q = np.where(n >= 2, stats.t.ppf(0.5 + confidence / 2, np.maximum(n - 1, 1)), np.nan)
    half = np.where(sd == 0, 0.0, q * sem)
    half = np.where(n >= 2, half, np.nan)
    return Band(np.arange(1, length + 1), mean, mean - half, mean + half, n)
