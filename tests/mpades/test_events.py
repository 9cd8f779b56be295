"""Event order: the batched queue processes events exactly in (time, rank, seq) order.

The engine drives the queue through the same calls as these tests (``push``,
``batch``, ``peek``, ``pop``), so they test the order a run sees.
"""

from __future__ import annotations

import heapq

from hypothesis import given, settings
from hypothesis import strategies as st

from mpades.events import MAX_RANK, EventQueue

# An initial schedule of (time, rank) events; each processed event may schedule
# children at (its time + dt, rank) for dt >= 0, never before itself, either
# with push() or by appending to batch(), as the engine does.
event = st.tuples(st.integers(0, 20), st.integers(0, MAX_RANK))
child = st.tuples(st.integers(0, 3), st.integers(0, MAX_RANK), st.booleans())


@settings(max_examples=300, deadline=None)
@given(st.lists(event, max_size=60), st.lists(st.lists(child, max_size=3), max_size=40))
def test_processing_order_equals_reference_sort(initial, children_plan):
    q = EventQueue()
    ref: list[tuple[int, int, int, int]] = []  # (t, rank, seq, id): one heap entry per event
    seq = 0
    for i, (t, r) in enumerate(initial):
        q.push(t, r, i)
        heapq.heappush(ref, (t, r, seq, i))
        seq += 1
    next_id = len(initial)
    plan = iter(children_plan)

    got: list[int] = []
    while q:
        nxt = q.peek()
        t, rank, items = q.pop()
        assert nxt == (t, rank)
        for item in items:
            got.append(item)
            for dt, r, via_batch in next(plan, []):
                if (t + dt, r) < (t, rank):  # the engine refuses the past; so does this model
                    continue
                if via_batch:
                    q.batch(t + dt, r).append(next_id)
                else:
                    q.push(t + dt, r, next_id)
                next_id += 1

    # Replay the same pushes against the reference heap, in the order they happened.
    expected: list[int] = []
    plan = iter(children_plan)
    nid = len(initial)
    while ref:
        t, rank, _, item = heapq.heappop(ref)
        expected.append(item)
        for dt, r, _ in next(plan, []):
            if (t + dt, r) < (t, rank):
                continue
            heapq.heappush(ref, (t + dt, r, seq, nid))
            seq += 1
            nid += 1
    assert got == expected
    assert q.peek() is None and len(q) == 0


def test_items_at_one_time_and_rank_share_one_batch():
    q = EventQueue()
    for i in range(100):
        q.push(10, 2, i)
    q.push(10, 1, "first")
    assert q.scheduled() == [(10, 1), (10, 2)] and len(q) == 101
    assert q.peek() == (10, 1)
    assert q.pop() == (10, 1, ["first"])
    assert q.pop() == (10, 2, list(range(100)))
    assert not q


def test_push_to_a_batch_being_processed_opens_a_later_batch():
    q = EventQueue()
    q.push(5, 0, "a")
    t, rank, _ = q.pop()
    q.push(t, rank, "b")  # same (time, rank), scheduled while "a" is processed
    q.push(5, 1, "c")
    assert q.pop() == (5, 0, ["b"])
    assert q.pop() == (5, 1, ["c"])


def test_batch_appends_to_the_open_batch_until_it_is_popped():
    q = EventQueue()
    items = q.batch(3, 4)
    items.extend(["a", "b"])
    q.push(3, 4, "c")
    assert q.batch(3, 4) is items
    assert q.pop() == (3, 4, ["a", "b", "c"])
    assert q.batch(3, 4) is not items  # popped: a new batch opens


def test_engine_step_by_step_runs_what_run_runs():
    from mpades.bench import kernel_config
    from mpades.canonical import Recorder
    from mpades.engine import Engine
    from mpades.runner import build

    def engine() -> Engine:
        prepared = build(kernel_config(3, 60))
        return Engine(prepared.world, prepared.agents, end_time=60, recorder=Recorder())

    whole = engine().run()
    stepped = engine()
    stepped.setup()
    seen = []
    while (nxt := stepped.peek()) is not None and nxt[0] <= 60:
        seen.append(nxt)
        stepped.step()
    assert seen[:4] == [(10, "sense"), (11, "deliver"), (12, "apply"), (14, "act")]
    stepped.close()
    assert (stepped.events, stepped.recorder.hexdigest()) == (whole.events, whole.digest)
