"""Plans as coach-channel chunks: round trips, limits, CLang freeform acceptance, errors."""

from __future__ import annotations

import numpy as np
import pytest

from coach.mastn import PlanError, decode_plan, encode_plan, same_plan
from coach.stn import dispatchable_form
from domains.soccer.clang.channel import Accepted, ChannelLimits, CoachChannel
from domains.soccer.clang.parser import parse

from .plans import pass_play, random_plan


@pytest.mark.parametrize("seed", range(3))
def test_random_plans_round_trip_in_any_chunk_order(seed):
    rng = np.random.default_rng(500 + seed)
    for _ in range(20):
        plan = random_plan(rng, int(rng.integers(1, 25)), int(rng.integers(1, 6)),
                           extra=int(rng.integers(0, 6)))
        size = int(rng.choice([40, 64, 128]))
        chunks = encode_plan(plan, max_length=size)
        assert all(len(c) <= size for c in chunks)
        rng.shuffle(chunks)
        assert same_plan(decode_plan(chunks), plan)


def test_the_pass_play_is_one_freeform_message_the_coach_channel_accepts():
    chunks = encode_plan(pass_play())
    assert len(chunks) == 1
    channel = CoachChannel(ChannelLimits())
    for text in chunks:
        message = f'(freeform "{text}")'
        parse(message)  # CLang: only the characters a quoted string may hold
        # a set play starts out of play_on: freeform is allowed and heard at once
        assert isinstance(channel.submit(10, "free_kick_l", message), Accepted)


def test_long_plans_split_into_freeform_chunks_that_each_parse():
    plan = random_plan(np.random.default_rng(3), 30, 5, extra=10)
    chunks = encode_plan(plan)
    assert len(chunks) > 1
    limit = ChannelLimits().freeform_max_length
    for text in chunks:
        assert len(text) <= limit
        parse(f'(freeform "{text}")')
    assert same_plan(decode_plan(chunks), plan)


def test_only_the_dispatchable_edges_travel():
    plan = random_plan(np.random.default_rng(8), 12, 3, extra=4)
    w = dispatchable_form(plan.distance)
    pairs = sum(1 for i in range(plan.n) for j in range(i + 1, plan.n)
                if np.isfinite(w[i, j]) or np.isfinite(w[j, i]))
    decoded = decode_plan(encode_plan(plan))
    assert len(decoded.stn.constraints) == pairs < plan.n * (plan.n - 1) // 2


def test_missing_and_foreign_chunks_are_named():
    plan = random_plan(np.random.default_rng(4), 20, 3, extra=5)
    chunks = encode_plan(plan, max_length=40)
    assert len(chunks) >= 3
    with pytest.raises(PlanError, match=r"chunks \[1\] of 0\.\.\d+ missing"):
        decode_plan(chunks[:1] + chunks[2:])
    other = encode_plan(random_plan(np.random.default_rng(5), 3, 2, plan_id="q"))
    with pytest.raises(PlanError, match="belongs to another plan"):
        decode_plan(chunks + other)
    with pytest.raises(PlanError, match="not a plan chunk"):
        decode_plan(["hello"])
    with pytest.raises(PlanError, match="no chunks"):
        decode_plan([])


@pytest.mark.parametrize("body, message", [
    ("A+B/01/11/x+y//0.1.1", "bad edge '0.1.1'"),
    ("A+B/01/11/x+y//0.1.5.2", "lo 5 > hi 2"),
    ("A+B/02/11/x+y//", "name unknown agents"),
    ("A+B/01/12/x+y//", "is not 0s and 1s"),
    ("A+B/01/11/x//", "1 names, 2 owners"),
    ("A+B/01/11/x+y/z/", "bad origin 'z'"),
    ("A+B/01/11/x+y", "4 sections, expected 6"),
])
def test_malformed_payloads(body, message):
    with pytest.raises(PlanError, match=message):
        decode_plan([f"pP00{body}"])


def test_fractional_bounds_do_not_travel():
    from coach.mastn import MASTN
    from coach.stn import STN

    plan = MASTN(STN(["x", "y"], [(0, 1, 0.5, 2)]), ["a", "b"])
    with pytest.raises(PlanError, match="whole cycles"):
        encode_plan(plan)
