"""Formation learning (mean positions, by ball region) and role assignment (Hungarian)."""

import itertools

import numpy as np
import pytest

from coach.opponents.formation import (
    RegionGrid,
    assign_roles,
    learn_formation,
    match_formations,
    mean_formation,
    own_frame,
)
from domains.soccer.teams.formation import KICK_OFF_442

TEMPLATE = np.array(KICK_OFF_442)


def synthetic_game(rng, cycles=600, noise=3.0, shift=0.3, order=None):
    """Players of a 4-4-2 drawn toward the ball by ``shift``, with Gaussian noise; rows permuted."""
    ball = np.column_stack([rng.uniform(-52.5, 52.5, cycles), rng.uniform(-34, 34, cycles)])
    pos = TEMPLATE[None] + shift * (ball[:, None, :] - TEMPLATE[None])
    pos = pos + rng.normal(0.0, noise, pos.shape)
    order = np.arange(11) if order is None else order
    return pos[:, order], ball


def test_mean_positions_recover_a_known_formation_under_noise():
    rng = np.random.default_rng(0)
    pos, ball = synthetic_game(rng, cycles=2000, shift=0.0)
    f = mean_formation(pos)
    assert f.samples == 2000
    assert np.abs(f.home - TEMPLATE).max() < 0.3  # 3 m noise / sqrt(2000) ~ 0.07 m per axis


def test_region_formations_follow_the_ball():
    rng = np.random.default_rng(1)
    pos, ball = synthetic_game(rng, cycles=3000, noise=1.0, shift=0.3)
    grid = RegionGrid(columns=3, rows=1)
    f = mean_formation(pos, ball, grid)
    assert f.region_samples.sum() == 3000
    # expected shape per third: the template drawn 30 % toward the mean ball of that third
    for c, centre in enumerate((-35.0, 0.0, 35.0)):
        expected = TEMPLATE + 0.3 * (np.array([centre, 0.0]) - TEMPLATE)
        assert np.abs(f.by_region[c] - expected).max() < 1.0, c
    assert (f.by_region[2][:, 0] > f.by_region[0][:, 0] + 15).all()  # the team moves up
    assert f.positions(np.array([40.0, 0.0])) == pytest.approx(f.by_region[2])
    assert f.positions() is f.home


def test_thin_regions_fall_back_to_the_overall_mean():
    rng = np.random.default_rng(2)
    pos, ball = synthetic_game(rng, cycles=50)
    ball[:, 0] = -40.0  # the ball never leaves the first third
    f = mean_formation(pos, ball, RegionGrid(3, 1), min_samples=10)
    assert f.region_samples.tolist() == [50, 0, 0]
    assert f.by_region[1] == pytest.approx(f.home) and f.by_region[2] == pytest.approx(f.home)


@pytest.mark.parametrize("seed", range(5))
def test_role_assignment_undoes_any_permutation(seed):
    rng = np.random.default_rng(seed)
    order = rng.permutation(11)
    pos, _ = synthetic_game(rng, cycles=300, shift=0.0, order=order)
    roles = assign_roles(mean_formation(pos).home, TEMPLATE)
    assert roles.role.tolist() == order.tolist()  # player i plays role order[i]
    assert roles.rms < 0.5
    assert roles.player_of()[int(order[0])] == 0


def test_roles_between_two_games_with_swapped_numbers():
    rng = np.random.default_rng(7)
    first, _ = synthetic_game(rng, order=rng.permutation(11))
    swap = rng.permutation(11)
    second = first[:, swap] + rng.normal(0.0, 0.5, first.shape)
    m = match_formations(mean_formation(first), mean_formation(second))
    assert m.role.tolist() == swap.tolist()


def test_hungarian_is_the_brute_force_optimum_on_small_cases():
    rng = np.random.default_rng(3)
    for _ in range(20):
        players, template = rng.uniform(-30, 30, (4, 2)), rng.uniform(-30, 30, (5, 2))
        best = min(sum(np.sum((players[i] - template[r]) ** 2) for i, r in enumerate(perm))
                   for perm in itertools.permutations(range(5), 4))
        assert assign_roles(players, template).cost == pytest.approx(best)


def test_bad_inputs_are_refused_in_one_line():
    with pytest.raises(ValueError, match="12 players for only 11 roles"):
        assign_roles(np.zeros((12, 2)), TEMPLATE)
    with pytest.raises(ValueError, match=r"non-empty \(T, n, 2\)"):
        mean_formation(np.zeros((0, 11, 2)))
    with pytest.raises(ValueError, match="needs the ball's"):
        mean_formation(np.zeros((5, 11, 2)), None, RegionGrid())
    with pytest.raises(ValueError, match="side must be 'l' or 'r'"):
        own_frame(np.zeros((1, 2)), "x")
    with pytest.raises(ValueError, match="columns and rows must be >= 1"):
        RegionGrid(0, 1)


def test_statues_in_a_real_game_stand_in_their_kick_off_4_4_2(chasers_vs_statues):
    """The statues (right) never move: their learned formation is the 4-4-2 they were put in."""
    f = learn_formation(chasers_vs_statues, "r")
    assert np.abs(f.home - TEMPLATE).max() < 0.5
    roles = assign_roles(f.home, TEMPLATE)
    assert roles.role.tolist() == list(range(11))


def test_chasers_formation_is_the_mean_of_their_play_on_positions(chasers_vs_statues):
    log = chasers_vs_statues
    a = log.arrays()
    on = a["play_mode"] == "play_on"
    f = learn_formation(log, "l", RegionGrid(3, 1))
    assert f.samples == int(on.sum())
    assert f.home == pytest.approx(a["pos"][on][:, :11].mean(axis=0))
    assert f.region_samples.sum() == f.samples
    # chasers crowd the ball: their formation is far tighter than any 4-4-2
    assert f.home.std(axis=0).max() < TEMPLATE.std(axis=0).min()
    with pytest.raises(ValueError, match="no play_on shows"):
        from domains.soccer.rcg_reader import RcgLog
        learn_formation(RcgLog(version=6, shows=[s for s in log.shows
                                                  if s.play_mode != "play_on"]), "l")
