"""Private stand-in for ``protocol/numbers.py`` (session S-A) until it lands on main.

``fmt`` prints a number as the server's ``std::ostream`` does: ``%g`` with 6
significant digits for doubles (``-0``, ``1e-05``), decimal for ints.
``g6`` is the float that text reads back as.
"""

from __future__ import annotations


def fmt(x: float | int) -> str:
    """``x`` as the server prints it."""
    if isinstance(x, int):
        return str(x)
    return format(x, "g")


def g6(x: float) -> float:
    """``x`` rounded to the 6 significant digits ``fmt`` prints (``float(fmt(x))``)."""
    return float(format(x, "g"))
