"""Random STNs for the tests: seeded, integer bounds (exact arithmetic), some rigid pairs."""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import linprog

from coach.stn import STN


def random_stn(rng: np.random.Generator, n: int, m: int, *, consistent: bool | None = None,
               slack: int = 10, p_rigid: float = 0.1, p_open: float = 0.15, p_wrong: float = 0.12) -> STN:
    """``n`` points, ``m`` constraints.

    ``consistent=True``: bounds around a hidden schedule, so it has a solution;
    ``None``: a few constraints (``p_wrong``) around random differences instead, so
    it is inconsistent about as often as not.  Some
    constraints are rigid (``lo == hi``), some have an unbounded side.
    """
    times = rng.integers(0, 100, size=n)
    stn = STN([f"p{k}" for k in range(n)])
    for _ in range(m):
        i, j = (int(v) for v in rng.integers(n, size=2))
        diff = int(times[j] - times[i])
        if not consistent and rng.random() < p_wrong:
            diff = int(rng.integers(-60, 61))
        if rng.random() < p_rigid:
            lo = hi = diff
        else:
            lo, hi = diff - int(rng.integers(0, slack + 1)), diff + int(rng.integers(0, slack + 1))
        if rng.random() < p_open:
            if rng.random() < 0.5:
                lo = -math.inf
            else:
                hi = math.inf
        if i == j and consistent is not None:
            lo, hi = min(lo, 0), max(hi, 0)
        stn.add(i, j, lo, hi)
    return stn


def lp_rows(stn: STN) -> tuple[np.ndarray, np.ndarray]:
    """``A x <= b`` for the network's constraints (finite bounds only)."""
    rows, b = [], []
    for c in stn.constraints:
        for sign, bound in ((1, c.hi), (-1, -c.lo)):
            if math.isfinite(bound):
                r = np.zeros(stn.n)
                r[c.j] += sign
                r[c.i] -= sign
                rows.append(r)
                b.append(bound)
    return np.array(rows).reshape(-1, stn.n), np.array(b)


def lp_feasible(stn: STN) -> bool:
    """Whether some assignment satisfies every constraint, by linear programming."""
    a, b = lp_rows(stn)
    if a.shape[0] == 0:
        return True
    res = linprog(np.zeros(stn.n), A_ub=a, b_ub=b, bounds=[(None, None)] * stn.n, method="highs")
    assert res.status in (0, 2), res.message
    return res.status == 0


def lp_max_difference(stn: STN, i: int, j: int) -> float:
    """``max X[j] - X[i]`` over the network's solutions (``inf`` if unbounded), by LP."""
    a, b = lp_rows(stn)
    c = np.zeros(stn.n)
    c[j] -= 1
    c[i] += 1
    if a.shape[0] == 0:
        return math.inf if i != j else 0.0
    res = linprog(c, A_ub=a, b_ub=b, bounds=[(None, None)] * stn.n, method="highs")
    assert res.status in (0, 3), res.message
    return math.inf if res.status == 3 else -res.fun


def satisfies(stn: STN, times: np.ndarray, tol: float = 1e-9) -> list[int]:
    """The indices of the constraints that ``times`` violates."""
    return [k for k, c in enumerate(stn.constraints)
            if not c.lo - tol <= times[c.j] - times[c.i] <= c.hi + tol]
