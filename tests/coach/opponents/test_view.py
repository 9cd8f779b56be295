"""What a defender can know of the attackers (its view cone over its memory), and
``mark_nearest`` choosing among the attackers each defender knows of."""

import numpy as np
import pytest

from coach.opponents.models import MarkNearest
from coach.opponents.reach import ball_path
from coach.opponents.setplay import SetPlay, SetPlayError, view_seen


def rows(t: int = 30) -> tuple[np.ndarray, np.ndarray]:
    """t rows: left player 1 (0-based 0) at the origin facing +x, everyone else 60 m to its
    right (out of view facing +x or -x); the right side's players are the attackers."""
    pos = np.full((t, 22, 2), [0.0, -60.0])
    pos[:, 0] = 0.0, 0.0
    face = np.zeros((t, 22))
    return pos, face


def test_an_attacker_in_the_view_cone_is_seen_and_one_behind_is_not():
    pos, face = rows()
    pos[:, 11] = 20.0, 5.0     # ahead, 14 degrees off the face direction
    pos[:, 12] = 10.0, 10.0    # 45 degrees: inside a 120-degree view, outside a 60-degree one
    pos[:, 13] = -10.0, 1.0    # behind
    pos[:, 14] = np.nan        # not on the pitch
    seen = view_seen(pos, face, start=25, delta=4, defending="l", defenders=[0])
    assert seen.shape == (4, 1, 11)
    assert seen[:, 0, 0].all() and seen[:, 0, 1].all()
    assert not seen[:, 0, 2].any() and not seen[:, 0, 3].any()
    narrow = view_seen(pos, face, 25, 4, "l", [0], view_angle=60.0)
    assert narrow[:, 0, 0].all() and not narrow[:, 0, 1].any()
    face[:, 0] = 180.0  # turned round: now only the one behind
    turned = view_seen(pos, face, 25, 4, "l", [0])
    assert turned[:, 0].tolist() == [[False, False, True] + [False] * 8] * 4


def test_a_defender_remembers_what_it_saw_for_memory_rows_and_learns_during_the_play():
    pos, face = rows(40)
    pos[:, 11] = 20.0, 0.0
    face[:, 0] = 180.0      # looking away ...
    face[10, 0] = 0.0       # ... except at row 10
    face[33, 0] = 0.0       # and at row 33, during the play
    seen = view_seen(pos, face, start=29, delta=8, defending="l", defenders=[0], memory=20)[:, 0, 0]
    # cycle k + 1 knows rows up to 29 + k, back 20 rows: row 10 is remembered up to row 29
    assert seen.tolist() == [True, False, False, False, True, True, True, True]
    assert not view_seen(pos, face, 29, 1, "l", [0], memory=19)[0, 0, 0]  # row 10 forgotten
    with pytest.raises(ValueError, match="memory >= 1 and 0 < view_angle <= 360"):
        view_seen(pos, face, 29, 1, "l", [0], memory=0)


def marking_play(seen=None, delta=10):
    """One defender at the origin; attacker 0 4 m away, attacker 1 12 m away, both standing."""
    return SetPlay(opponents=[[0.0, 0.0]], attackers=[[4.0, 0.0], [0.0, 12.0]],
                   ball=ball_path((30, 0), (1.0, 0.0), delta), goal=(-52.5, 0.0), seen=seen)


def test_mark_nearest_marks_only_an_attacker_the_defender_knows_of():
    every = marking_play(seen=np.ones((10, 1, 2), dtype=bool))
    only_far = marking_play(seen=np.tile([[[False, True]]], (10, 1, 1)))
    none = marking_play(seen=np.zeros((10, 1, 2), dtype=bool))
    model = MarkNearest(distance=1.5)
    near = model.predict_mean(every)[0]
    assert np.linalg.norm(near - [4.0, 0.0]) == pytest.approx(1.5, abs=1e-6)
    assert near == pytest.approx(model.predict_mean(marking_play())[0])  # as if all known
    far = model.predict_mean(only_far)[0]
    assert np.linalg.norm(far - [0.0, 12.0]) < np.linalg.norm(only_far.opponents[0] - [0.0, 12.0])
    assert far[1] > 5.0  # on its way to the far attacker
    assert model.predict_mean(none)[0] == pytest.approx([0.0, 0.0])  # knows nobody: stands
    assert MarkNearest(within=10.0).predict_mean(only_far)[0] == pytest.approx([0.0, 0.0])
    # the targets are the ones the pursuit used
    assert model.targets(only_far)[0, 0] == pytest.approx(
        [0.0 - 52.5 * 1.5 / np.hypot(52.5, 12.0), 12.0 - 12.0 * 1.5 / np.hypot(52.5, 12.0)])


def test_mark_nearest_re_decides_when_an_attacker_comes_into_view():
    seen = np.zeros((10, 1, 2), dtype=bool)
    seen[5:, 0, 1] = True  # the far attacker is seen from cycle 6 on
    model = MarkNearest()
    targets = model.targets(marking_play(seen=seen))
    assert targets[:5, 0] == pytest.approx(np.zeros((5, 2)))  # stands while it knows nobody
    assert (targets[5:, 0, 1] > 10.0).all()
    late = model.predict_mean(marking_play(seen=seen))[0]
    assert 0.0 < late[1] < model.predict_mean(marking_play(seen=np.tile(
        [[[False, True]]], (10, 1, 1))))[0][1]


def test_a_seen_array_of_the_wrong_shape_gets_a_one_line_error():
    with pytest.raises(SetPlayError, match=r"seen must be a bool array of shape \(10, 1, 2\)"):
        marking_play(seen=np.ones((10, 2, 2), dtype=bool))
