"""Simple Temporal Networks: consistency, minimal networks, dispatchable form and dispatching.

* :class:`STN` -- time points and constraints ``lo <= X[j] - X[i] <= hi``;
  :meth:`STN.conflict` finds a negative cycle (the constraints that cannot hold together).
* :func:`minimal_network` -- all-pairs distances (:mod:`coach.stn.apsp`); :func:`tighten`
  adds one constraint to a minimal network in ``O(n^2)``.
* :func:`dispatchable_form` and :class:`Dispatcher` -- execution (:mod:`coach.stn.dispatch`).
* ``mpades stn minimal FILE.json`` -- the command line (:mod:`coach.stn.cli`).
"""

from coach.stn.apsp import Inconsistent, floyd_warshall, johnson, minimal_network, tighten
from coach.stn.dispatch import (
    Dispatcher,
    DispatchError,
    Window,
    dispatchable_form,
    rigid_components,
)
from coach.stn.network import INF, STN, Conflict, Constraint, Edge, STNError

__all__ = [
    "INF", "STN", "Conflict", "Constraint", "DispatchError", "Dispatcher", "Edge", "Inconsistent",
    "STNError", "Window", "dispatchable_form", "floyd_warshall", "johnson", "minimal_network",
    "rigid_components", "tighten",
]
