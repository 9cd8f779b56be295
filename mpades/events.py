"""The event queue: a total, deterministic order with batching.

Events are ordered by ``(time, kind rank, sequence number)``; the sequence
number is assigned when the event is scheduled.  All events of one time and
rank that are scheduled while that (time, rank) is still in the future share
one heap entry -- a batch -- kept in scheduling order.  Popping batches in
heap order and their items in list order therefore gives exactly the
``(time, rank, seq)`` order, at one heap operation per batch instead of one
per event: the common case of many agents sensed at the same tick costs a
single push and pop.

An event scheduled for a (time, rank) whose batch is already being processed
opens a new batch, with a later sequence number, processed right after.

Inside, a ``(time, rank)`` pair is one integer key (:func:`make_key`), so the
heap compares plain ints; callers pass and get back the pair.
"""

from __future__ import annotations

import heapq
from typing import Any

RANK_BITS = 3
RANK_MASK = (1 << RANK_BITS) - 1
MAX_RANK = RANK_MASK

# The kinds of event the engine schedules, by rank: at one tick, results of think
# cycles are applied first, then actions take effect, and so on (see mpades.engine).
KIND_NAMES = ("apply", "act", "world", "sense", "think_end", "deliver", "timer")
RANK_APPLY, RANK_ACT, RANK_WORLD, RANK_SENSE, RANK_THINK_END, RANK_DELIVER, RANK_TIMER = range(
    len(KIND_NAMES))


def make_key(t: int, rank: int) -> int:
    """The integer order key of ``(t, rank)``: comparing keys compares the pairs."""
    return (t << RANK_BITS) | rank


class EventQueue:
    """A heap of batches; see the module docstring.  ``rank`` is 0 .. ``MAX_RANK``."""

    __slots__ = ("_heap", "_open", "_seq")

    def __init__(self) -> None:
        self._heap: list[tuple[int, int, list[Any]]] = []  # (key, seq, items)
        self._open: dict[int, list[Any]] = {}  # key -> items of its batch not yet popped
        self._seq = 0

    def batch(self, t: int, rank: int) -> list[Any]:
        """The open batch at ``(t, rank)``, created (and queued) if there is none.

        Appending to it schedules items there, one look-up for many items; it
        stays open (the same list) until it is popped.
        """
        key = (t << RANK_BITS) | rank
        items = self._open.get(key)
        if items is None:
            items = self._open[key] = []
            heapq.heappush(self._heap, (key, self._seq, items))
            self._seq += 1
        return items

    def push(self, t: int, rank: int, item: Any) -> None:
        """Schedule ``item`` at ``(t, rank)``, after everything already scheduled there."""
        # batch() inlined: a call less on a path taken for many events.
        key = (t << RANK_BITS) | rank
        items = self._open.get(key)
        if items is None:
            items = self._open[key] = []
            heapq.heappush(self._heap, (key, self._seq, items))
            self._seq += 1
        items.append(item)

    def peek(self) -> tuple[int, int] | None:
        """``(time, rank)`` of the next batch, or ``None`` if the queue is empty."""
        if not self._heap:
            return None
        key = self._heap[0][0]
        return key >> RANK_BITS, key & RANK_MASK

    def pop(self) -> tuple[int, int, list[Any]]:
        """Remove and return the next batch ``(time, rank, items)``; it is closed to
        new items.  Raises :class:`IndexError` if the queue is empty."""
        key, _, items = heapq.heappop(self._heap)
        del self._open[key]
        return key >> RANK_BITS, key & RANK_MASK, items

    def scheduled(self) -> list[tuple[int, int]]:
        """``(time, rank)`` of every queued batch, in queue order (for debugging)."""
        return [(key >> RANK_BITS, key & RANK_MASK) for key, _, _ in sorted(self._heap)]

    def __bool__(self) -> bool:
        return bool(self._heap)

    def __len__(self) -> int:
        """The number of items scheduled (not batches)."""
        return sum(len(items) for _, _, items in self._heap)
