"""Number formatting against the server's ``std::ostream`` output and ``Quantize``."""

from __future__ import annotations

import numpy as np
import pytest

from domains.soccer.protocol.numbers import fmt, fmt_list, quantize, quantize_array, rad2deg


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (-0.0, "-0"),
        (1e-05, "1e-05"),
        (0.0001, "0.0001"),
        (125.09596, "125.096"),  # sqrt(105^2 + 68^2) as the player types print it
        (7999.6, "7999.6"),
        (130600.0, "130600"),
        (1234567.0, "1.23457e+06"),
        (0.85717, "0.85717"),
        (3.0, "3"),
        (True, "1"),
        (False, "0"),
        (np.int64(42), "42"),
        (np.float64(-93.509), "-93.509"),
        (6000, "6000"),
    ],
)
def test_fmt_is_ostream_default(value, text):
    assert fmt(value) == text


def test_quantize_keeps_the_sign_of_zero_as_rint_does():
    # The real show line prints velocities "-0 -0": rint(-0.3) is -0.0, so the product is -0.
    assert fmt(quantize(-0.00003, 0.0001)) == "-0"
    assert fmt(quantize(0.00003, 0.0001)) == "0"
    assert fmt(quantize(-49.42341, 0.0001)) == "-49.4234"


def test_quantize_rounds_half_to_even():
    assert quantize(2.5, 1.0) == 2.0
    assert quantize(3.5, 1.0) == 4.0
    assert quantize(-2.5, 1.0) == -2.0


def test_quantize_array_matches_scalar():
    rng = np.random.default_rng(1)
    values = np.concatenate([rng.uniform(-60, 60, 500), [-0.00001, 0.00005, -0.00005, 0.0]])
    arr = quantize_array(values, 0.0001)
    assert [fmt(x) for x in arr.tolist()] == [fmt(quantize(float(v), 0.0001)) for v in values]


def test_fmt_list_joins_g_values():
    assert fmt_list(np.array([0.1, -0.0, 1e-5])) == "0.1 -0 1e-05"


def test_rad2deg_of_synch_normal_view_quantizes_to_120():
    import math
    angle = math.pi * 90.0 / 180.0 * (4.0 / 3.0)
    assert fmt(quantize(rad2deg(angle), 0.001)) == "120"
