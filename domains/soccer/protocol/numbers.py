"""Numbers as the reference server prints them.

The server writes every number with a default ``std::ostream``: doubles as
``%g`` with 6 significant digits (``-0``, ``1e-05``, ``125.096``), ints in
decimal, bools as ``1``/``0``.  Values shown in logs and sensations are first
quantised with ``Quantize(v, q) = rint(v / q) * q`` (``src/utility.h``);
``rint`` rounds half to even, as Python's :func:`round` and :func:`numpy.rint`.

Python's ``'%g' % x`` is the C ``printf`` conversion the ostream uses, so the
text is identical, including the sign of a quantised ``-0``.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["fmt", "fmt_bool", "quantize", "quantize_array", "rad2deg", "deg2rad", "fmt_list"]


def fmt(x: float | int | bool | np.generic) -> str:
    """``x`` as ``std::ostream << x`` prints it (``%g`` for floats, decimal ints, bools ``1``/``0``)."""
    if isinstance(x, bool | np.bool_):
        return "1" if x else "0"
    if isinstance(x, int | np.integer):
        return str(int(x))
    return f"{x:g}"


def fmt_bool(x: bool) -> str:
    """A bool as the server prints it: ``1`` or ``0``."""
    return "1" if x else "0"


def fmt_list(values: np.ndarray | list[float], sep: str = " ") -> str:
    """Floats joined by ``sep``, each ``%g`` (one C-level format call, for speed)."""
    seq = values.tolist() if isinstance(values, np.ndarray) else list(values)
    return sep.join(["%g"] * len(seq)) % tuple(seq)


def quantize(v: float, q: float) -> float:
    """``rint(v / q) * q`` — the server's ``Quantize`` (half to even)."""
    t = v / q
    r = float(round(t))
    if r == 0.0:  # rint keeps the sign of zero (-0.1 -> -0.0); Python's round returns int 0
        r = math.copysign(0.0, t)
    return r * q


def quantize_array(v: np.ndarray, q: float) -> np.ndarray:
    """Vectorised :func:`quantize` (keeps ``-0.0`` where the server's ``rint`` gives it)."""
    return np.rint(np.asarray(v, dtype=np.float64) / q) * q


def rad2deg(x: float) -> float:
    """The server's ``Rad2Deg``: ``x * 180 / M_PI`` (same operation order, same rounding)."""
    return x * 180.0 / math.pi


def deg2rad(x: float) -> float:
    """The server's ``Deg2Rad``: ``x * M_PI / 180``."""
    return x * math.pi / 180.0
