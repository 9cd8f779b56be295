"""Game statistics: kicks become passes, interceptions and shots; mode changes become set plays."""

from domains.soccer.server.field import PlayMode
from domains.soccer.server.state import BALL, KICK, GameState
from domains.soccer.server.stats import GameStats


def kick(stats: GameStats, s: GameState, i: int, ball=(0.0, 0.0), vel=(0.0, 0.0)) -> None:
    s.pos[BALL], s.vel[BALL] = ball, vel
    s.flags[:] = 0
    s.flags[i] = KICK
    stats.observe(s)
    s.flags[i] = 0


def test_passes_interceptions_shots_and_possession():
    s, stats = GameState(), GameStats(0.94, 14.02)
    s.play_mode = PlayMode.play_on
    kick(stats, s, 1)            # l2
    kick(stats, s, 2)            # l3: a pass l2 -> l3
    kick(stats, s, 12)           # r2: intercepted
    stats.observe(s)             # a cycle without kicks: possession stays with the right
    # l9 at x=40 kicks toward the middle of the right goal at 2 m/cycle: it reaches the line
    kick(stats, s, 8, ball=(40.0, 0.0), vel=(2.0, 0.0))
    # l10 kicks from x=0: 2 / 0.06 = 33 m of travel cannot reach the goal 52.5 m away
    kick(stats, s, 9, ball=(0.0, 0.0), vel=(2.0, 0.0))
    # r3 kicks wide of the left goal
    kick(stats, s, 13, ball=(-40.0, 0.0), vel=(-2.0, 1.5))  # crosses at y = 9.4
    out = stats.summary(s)
    # l2->l3 pass, l3->r2 and l10->r3 intercepted, r2->l9 intercepted, l9->l10 pass
    assert (out["passes_l"], out["intercepted_l"], out["intercepted_r"]) == (2, 2, 1)
    assert (out["shots_l"], out["shots_r"]) == (1, 0)
    assert out["possession_l"] + out["possession_r"] == 1.0
    assert out["possession_r"] == round(3 / 7, 4)


def test_set_plays_fouls_and_offsides_count_mode_entries():
    s, stats = GameState(), GameStats(0.94, 14.02)
    for mode in (PlayMode.kick_in_l, PlayMode.kick_in_l, PlayMode.play_on, PlayMode.corner_kick_r,
                 PlayMode.foul_charge_l, PlayMode.free_kick_r, PlayMode.offside_r):
        s.play_mode = mode
        stats.observe(s)
    out = stats.summary(s)
    assert out["kick_in_l"] == 1 and out["corner_kick_r"] == 1 and out["free_kick_r"] == 1
    assert out["set_plays_l"] == 1 and out["set_plays_r"] == 2
    assert out["fouls_l"] == 1 and out["offsides_r"] == 1
