"""Dispatching: random executions inside the windows never violate a constraint."""

from __future__ import annotations

import math

import numpy as np
import pytest

from coach.stn import (
    STN,
    Dispatcher,
    DispatchError,
    Window,
    dispatchable_form,
    johnson,
    minimal_network,
    rigid_components,
)

from .networks import random_stn, satisfies


def random_execution(dispatcher: Dispatcher, rng: np.random.Generator, span: float = 30.0,
                     integer: bool = True) -> np.ndarray:
    """Run every point: a random enabled point at a random time its window allows,
    never letting time pass a deadline; sometimes exactly at a window's edge."""
    while not dispatcher.done:
        deadline = dispatcher.deadline()
        choices = []
        for p in dispatcher.enabled():
            win = dispatcher.window(p)
            lo = win.lo if math.isfinite(win.lo) else dispatcher.now
            hi = min(win.hi, deadline, lo + span)
            if lo <= hi + dispatcher.tol:  # float rounding may leave lo a hair above hi
                choices.append((p, lo, max(lo, hi)))
        assert choices, f"no point can run at {dispatcher.now}: the network is not dispatchable"
        p, lo, hi = choices[rng.integers(len(choices))]
        r = rng.random()
        t = lo if r < 0.25 else hi if r < 0.5 else (
            float(rng.integers(math.ceil(lo), math.floor(hi) + 1)) if integer else rng.uniform(lo, hi))
        assert dispatcher.execute(p, t) == []
    return dispatcher.times


def graphs(stn: STN):
    d = minimal_network(stn)
    return {"minimal": d, "dispatchable": dispatchable_form(d)}


@pytest.mark.parametrize("seed", range(5))
def test_dispatching_never_violates_a_constraint(seed):
    rng = np.random.default_rng(300 + seed)
    for _ in range(25):
        n = int(rng.integers(2, 20))
        stn = random_stn(rng, n, int(rng.integers(n, 4 * n)), consistent=True)
        for name, graph in graphs(stn).items():
            times = random_execution(Dispatcher(graph, start=0.0), rng)
            assert satisfies(stn, times) == [], name


def test_dispatching_float_networks():
    rng = np.random.default_rng(17)
    for _ in range(20):
        n = 15
        t = rng.uniform(0, 20, n)
        stn = STN(n)
        for _ in range(3 * n):
            i, j = rng.integers(n, size=2)
            stn.add(i, j, t[j] - t[i] - rng.uniform(0, 3), t[j] - t[i] + rng.uniform(0, 3))
        graph = dispatchable_form(minimal_network(stn))
        times = random_execution(Dispatcher(graph, start=0.0), rng, integer=False)
        assert satisfies(stn, times, tol=1e-7) == []


@pytest.mark.parametrize("seed", range(4))
def test_dispatchable_form_keeps_the_minimal_network_with_fewer_edges(seed):
    rng = np.random.default_rng(400 + seed)
    kept = total = 0
    for _ in range(20):
        n = int(rng.integers(3, 30))
        stn = random_stn(rng, n, 3 * n, consistent=True, p_rigid=0.2)
        d = minimal_network(stn)
        w = dispatchable_form(d)
        np.testing.assert_array_equal(johnson(w), d)
        off = ~np.eye(n, dtype=bool)
        kept += int(np.isfinite(w[off]).sum())
        total += int(np.isfinite(d[off]).sum())
    assert kept < total / 2  # dominated edges are most of a minimal network's


def test_dispatchable_form_of_a_chain_is_the_chain():
    # a -> b -> c, each 1..2 later: a -> c is dominated both ways
    stn = STN(["a", "b", "c"], [(0, 1, 1, 2), (1, 2, 1, 2)])
    w = dispatchable_form(minimal_network(stn))
    expected = np.array([[0, 2, np.inf], [-1, 0, 2], [np.inf, -1, 0]])
    np.testing.assert_array_equal(w, expected)


def test_rigid_components_are_chained_in_time_order():
    # b = a + 3, c = a + 1 (rigid), d loosely after b
    stn = STN(["a", "b", "c", "d"], [(0, 1, 3, 3), (0, 2, 1, 1), (1, 3, 0, 10)])
    d = minimal_network(stn)
    assert sorted(map(sorted, rigid_components(d))) == [[0, 1, 2], [3]]
    assert rigid_components(d)[0] == [0, 2, 1]
    w = dispatchable_form(d)
    assert (w[0, 2], w[2, 0], w[2, 1], w[1, 2]) == (1, -1, 2, -2)
    np.testing.assert_array_equal(johnson(w), d)


def test_the_dispatcher_enforces_order_windows_and_time():
    # a first; b 5..10 after a; c at most 3 after b
    stn = STN(["a", "b", "c"], [(0, 1, 5, 10), (1, 2, 0, 3)])
    disp = Dispatcher(dispatchable_form(minimal_network(stn)), names=stn.points, start=0.0)
    assert disp.enabled() == [0]
    with pytest.raises(DispatchError, match="b must follow a") as info:
        disp.execute(1, 6)
    assert info.value.kind == "not-enabled"
    assert disp.execute(0, 2) == []
    assert disp.window(1) == Window(7, 12)
    with pytest.raises(DispatchError) as info:
        disp.execute(1, 6)
    assert info.value.kind == "too-early"
    with pytest.raises(DispatchError) as info:
        disp.execute(0, 3)
    assert info.value.kind == "executed"
    with pytest.raises(DispatchError) as info:
        disp.execute(1, 13)
    assert info.value.kind == "missed"
    assert disp.missed(13) == [1] and disp.missed(12) == []
    disp.execute(1, 12)
    assert disp.window(2) == Window(12, 15)
    with pytest.raises(DispatchError) as info:
        disp.execute(2, 11)
    assert info.value.kind == "time"
    disp.execute(2, 15)
    assert disp.done and list(disp.times) == [2, 12, 15]


def test_passing_a_deadline_reports_the_missed_window():
    # b within 4 of a, c any time after a: running c late leaves b's window closed
    stn = STN(["a", "b", "c"], [(0, 1, 0, 4), (0, 2, 0, math.inf)])
    disp = Dispatcher(dispatchable_form(minimal_network(stn)), names=stn.points, start=0.0)
    disp.execute(0, 0)
    assert disp.deadline() == 4
    assert disp.execute(2, 9) == [1]
    assert disp.missed() == [1]


def test_ready_lists_the_points_that_may_run_now():
    stn = STN(["a", "b", "c"], [(0, 1, 5, 10), (0, 2, 1, 6)])
    disp = Dispatcher(dispatchable_form(minimal_network(stn)), start=0.0)
    assert disp.ready(0) == [0]
    disp.execute(0, 1)
    assert disp.ready(1) == [] and disp.ready(2) == [2]
    assert disp.ready(6) == [1, 2] and disp.ready(8) == [1]
    assert disp.ready(0.5) == []  # time does not go back
