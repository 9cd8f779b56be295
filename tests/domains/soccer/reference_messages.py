"""Literal messages captured from rcssserver 19.0.0 (``specs/rcssserver19-messages.txt``).

The capture ran with ``synch_mode`` and ``auto_mode`` on and ``player::random_seed=42``;
``server_param`` and ``player_param`` were recorded as their first 300 characters.
"""

SERVER_PARAM_PREFIX = (
    '(server_param (audio_cut_dist 50)(auto_mode 1)(back_dash_rate 0.7)(back_passes 1)(ball_accel_max 2.7)(ball_decay 0.94)(ball_rand 0.05)(ball_size 0.085)(ball_speed_max 3)(ball_stuck_area 3)(ball_weight 0.2)(catch_ban_cycle 5)(catch_probability 1)(catchable_area_l 1.2)(catchable_area_w 1)(ckick_margin'
)
PLAYER_PARAM_PREFIX = (
    '(player_param (allow_mult_default_type 0)(catchable_area_l_stretch_max 1.3)(catchable_area_l_stretch_min 1)(dash_power_rate_delta_max 0)(dash_power_rate_delta_min 0)(effort_max_delta_factor -0.004)(effort_min_delta_factor -0.004)(extra_stamina_delta_max 50)(extra_stamina_delta_min 0)(foul_detect_pro'
)
#: player types 0..4 with random_seed 42
PLAYER_TYPES_SEED_42 = [
    (
        '(player_type (id 0)(player_speed_max 1.05)(stamina_inc_max 45)(player_decay 0.4)(inertia_m'
        'oment 5)(dash_power_rate 0.006)(player_size 0.3)(kickable_margin 0.7)(kick_rand 0.1)(extra'
        '_stamina 50)(effort_max 1)(effort_min 0.6)(kick_power_rate 0.027)(foul_detect_probability '
        '0.5)(catchable_area_l_stretch 1)(unum_far_length 20)(unum_too_far_length 40)(team_far_leng'
        'th 125.096)(team_too_far_length 125.096)(player_max_observation_length 125.096)(ball_vel_f'
        'ar_length 20)(ball_vel_too_far_length 40)(ball_max_observation_length 125.096)(flag_chg_fa'
        'r_length 20)(flag_chg_too_far_length 40)(flag_max_observation_length 125.096)(dist_noise_r'
        'ate 0.0125)(focus_dist_noise_rate 0.0125)(land_dist_noise_rate 0.00125)(land_focus_dist_no'
        'ise_rate 0.00125))'
    ),
    (
        '(player_type (id 1)(player_speed_max 1.05)(stamina_inc_max 49.9988)(player_decay 0.459309)'
        '(inertia_moment 6.48271)(dash_power_rate 0.00516687)(player_size 0.3)(kickable_margin 0.75'
        '5938)(kick_rand 0.155938)(extra_stamina 79.8425)(effort_max 0.88063)(effort_min 0.48063)(k'
        'ick_power_rate 0.027)(foul_detect_probability 0.5)(catchable_area_l_stretch 1.13375)(unum_'
        'far_length 20)(unum_too_far_length 40)(team_far_length 125.096)(team_too_far_length 125.09'
        '6)(player_max_observation_length 125.096)(ball_vel_far_length 20)(ball_vel_too_far_length '
        '40)(ball_max_observation_length 125.096)(flag_chg_far_length 20)(flag_chg_too_far_length 4'
        '0)(flag_max_observation_length 125.096)(dist_noise_rate 0.0125)(focus_dist_noise_rate 0.01'
        '25)(land_dist_noise_rate 0.00125)(land_focus_dist_noise_rate 0.00125))'
    ),
    (
        '(player_type (id 2)(player_speed_max 1.05)(stamina_inc_max 46.689)(player_decay 0.319995)('
        'inertia_moment 2.99987)(dash_power_rate 0.0057185)(player_size 0.3)(kickable_margin 0.6667'
        '42)(kick_rand 0.0667417)(extra_stamina 57.1433)(effort_max 0.971427)(effort_min 0.571427)('
        'kick_power_rate 0.027)(foul_detect_probability 0.5)(catchable_area_l_stretch 1.19527)(unum'
        '_far_length 20)(unum_too_far_length 40)(team_far_length 125.096)(team_too_far_length 125.0'
        '96)(player_max_observation_length 125.096)(ball_vel_far_length 20)(ball_vel_too_far_length'
        ' 40)(ball_max_observation_length 125.096)(flag_chg_far_length 20)(flag_chg_too_far_length '
        '40)(flag_max_observation_length 125.096)(dist_noise_rate 0.0125)(focus_dist_noise_rate 0.0'
        '125)(land_dist_noise_rate 0.00125)(land_focus_dist_noise_rate 0.00125))'
    ),
    (
        '(player_type (id 3)(player_speed_max 1.05)(stamina_inc_max 43.536)(player_decay 0.311282)('
        'inertia_moment 2.78206)(dash_power_rate 0.006244)(player_size 0.3)(kickable_margin 0.78771'
        '1)(kick_rand 0.187711)(extra_stamina 50.0389)(effort_max 0.999844)(effort_min 0.599844)(ki'
        'ck_power_rate 0.027)(foul_detect_probability 0.5)(catchable_area_l_stretch 1.29766)(unum_f'
        'ar_length 20)(unum_too_far_length 40)(team_far_length 125.096)(team_too_far_length 125.096'
        ')(player_max_observation_length 125.096)(ball_vel_far_length 20)(ball_vel_too_far_length 4'
        '0)(ball_max_observation_length 125.096)(flag_chg_far_length 20)(flag_chg_too_far_length 40'
        ')(flag_max_observation_length 125.096)(dist_noise_rate 0.0125)(focus_dist_noise_rate 0.012'
        '5)(land_dist_noise_rate 0.00125)(land_focus_dist_noise_rate 0.00125))'
    ),
    (
        '(player_type (id 4)(player_speed_max 1.05)(stamina_inc_max 44.8602)(player_decay 0.423496)'
        '(inertia_moment 5.58741)(dash_power_rate 0.00602331)(player_size 0.3)(kickable_margin 0.60'
        '1413)(kick_rand 0.00141326)(extra_stamina 51.1531)(effort_max 0.995388)(effort_min 0.59538'
        '8)(kick_power_rate 0.027)(foul_detect_probability 0.5)(catchable_area_l_stretch 1.15743)(u'
        'num_far_length 20)(unum_too_far_length 40)(team_far_length 125.096)(team_too_far_length 12'
        '5.096)(player_max_observation_length 125.096)(ball_vel_far_length 20)(ball_vel_too_far_len'
        'gth 40)(ball_max_observation_length 125.096)(flag_chg_far_length 20)(flag_chg_too_far_leng'
        'th 40)(flag_max_observation_length 125.096)(dist_noise_rate 0.0125)(focus_dist_noise_rate '
        '0.0125)(land_dist_noise_rate 0.00125)(land_focus_dist_noise_rate 0.00125))'
    ),
]
