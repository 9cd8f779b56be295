"""Literal messages captured from rcssserver 19.0.0 (``specs/rcssserver19-messages.txt``, and
the show line of ``rcssserver19.md`` Appendix A).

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

#: the full real rcg v6 show line of rcssserver19.md Appendix A
APPENDIX_A_SHOW = (
    '(show 30 ((b) 44.7247 0.3719 0.1133 -0.7255) ((l 1) 0 0x9 -49.4234 0.2634 -0 -0 -93.509 90 (v h '
    '180) (fp 0 0) (s 8000 1 1 130600) (f l 11) (c 0 1 142 0 1 144 3 3 0 0 30 0)) ((l 2) 1 0x1 0.6372'
    ' 11.3897 0 0 150.95 4 (v h 60) (fp 0 0) (s 8000 0.85717 1 130600) (f l 11) (c 0 10 130 0 1 141 3'
    ' 3 0 0 30 0)) ((l 3) 2 0x1 -0.8365 -3.8472 0 -0 -74.218 -90 (v h 60) (fp 0 0) (s 8000 0.987597 1'
    ' 130600) (f l 11) (c 0 11 128 0 1 140 3 4 0 0 30 0)) ((l 4) 3 0x1 7.5619 24.3031 0.0005 -0.0002 '
    '-161.454 -41 (v h 60) (fp 0 0) (s 8000 0.846571 1 130600) (f l 11) (c 0 20 119 0 1 140 3 3 0 0 3'
    '0 0)) ((l 5) 4 0x1 8.6894 -14.7653 0 0 -95.01 -90 (v h 60) (fp 0 0) (s 8000 0.810835 1 130600) ('
    'f l 11) (c 0 14 124 0 1 139 3 3 0 0 30 0)) ((l 6) 5 0x1 23.0512 4.6426 0.1166 -0.0029 -102.541 -'
    '90 (v h 60) (fp 0 0) (s 8000 0.828529 1 130600) (f l 11) (c 0 25 112 0 1 138 3 3 0 0 30 0)) ((l '
    '7) 6 0x1 31.4383 17.4255 0.0436 -0.073 -62.962 -90 (v h 60) (fp 0 0) (s 7999.6 0.953574 1 130550'
    ') (f l 11) (c 0 20 117 0 1 138 3 3 0 0 30 0)) ((l 8) 7 0x1 34.7294 2.6678 0 0 20.784 84 (v h 60)'
    ' (fp 0 0) (s 8000 0.941101 1 130600) (f l 11) (c 0 17 119 0 1 137 3 2 0 0 30 0)) ((l 9) 8 0x1 36'
    '.9566 25.0515 0.0009 -0.0005 10.673 -53 (v h 120) (fp 0 0) (s 8000 0.899266 1 130600) (f l 11) ('
    'c 0 23 113 0 1 137 6 2 0 0 30 0)) ((l 10) 9 0x1 44.1039 1.0265 0.0353 0.0284 -33.751 -41 (v h 12'
    '0) (fp 0 0) (s 8000 0.813651 1 130600) (f l 11) (c 0 26 109 0 1 136 4 2 0 0 30 0)) ((l 11) 10 0x'
    '1 36.3948 15.8295 0.087 -0.2304 -64.104 -50 (v h 120) (fp 0 0) (s 7946.78 0.915587 1 130553) (c '
    '1 19 115 0 1 136 4 3 0 0 30 0)) ((r 1) 0 0x9 49.8224 5.9949 0 -0 -104.387 -90 (v h 180) (fp 0 0)'
    ' (s 8000 1 1 130600) (f r 11) (c 0 3 131 0 1 135 1 3 0 0 30 0)) ((r 2) 1 0x1 41.4962 6.0375 -0.0'
    '104 -0.0035 178.048 90 (v h 180) (fp 0 0) (s 8000 0.85717 1 130600) (f r 11) (c 0 23 111 0 1 135'
    ' 4 3 0 0 30 0)) ((r 3) 2 0x1 41.4678 13.5901 -0.0721 -0.0211 -87.564 90 (v h 60) (fp 0 0) (s 796'
    '7.07 0.987597 1 130553) (f r 7) (c 0 22 111 0 1 134 3 4 0 0 30 0)) ((r 4) 3 0x1 37.6301 -4.0703 '
    '-0.0192 0.0093 179.966 -90 (v h 120) (fp 0 0) (s 8000 0.846571 1 130600) (f r 11) (c 0 26 106 0 '
    '1 133 4 3 0 0 30 0)) ((r 5) 4 0x1 42.3504 33.1793 -0.0043 -0.0009 86.107 -31 (v h 60) (fp 0 0) ('
    's 8000 0.810835 1 130600) (f r 8) (c 0 22 110 0 1 133 3 3 0 0 30 0)) ((r 6) 5 0x1 32.3831 12.470'
    '5 -0.0107 0.0005 -128.11 -90 (v h 60) (fp 0 0) (s 8000 0.828529 1 130600) (f r 7) (c 0 24 107 0 '
    '1 132 3 4 0 0 30 0)) ((r 7) 6 0x1 21.9719 -1.1957 -0 0 84.286 52 (v h 60) (fp 0 0) (s 8000 0.953'
    '574 1 130600) (f r 8) (c 0 14 117 0 1 132 3 4 0 0 30 0)) ((r 8) 7 0x1 24.1695 17.9296 -0.0001 -0'
    ' 91.171 -50 (v h 60) (fp 0 0) (s 8000 0.941101 1 130600) (f r 9) (c 0 14 116 0 1 131 3 3 0 0 30 '
    '0)) ((r 9) 8 0x1 10.5848 -15.2282 -0.0059 0.0009 92.451 -90 (v h 60) (fp 0 0) (s 8000 0.899266 1'
    ' 130600) (f r 8) (c 0 25 104 0 1 130 3 3 0 0 30 0)) ((r 10) 9 0x1 11.7849 26.026 -0.0037 0.0001 '
    '-59.406 9 (v h 60) (fp 0 0) (s 8000 0.813651 1 130600) (f r 11) (c 0 24 105 0 1 130 3 3 0 0 30 0'
    ')) ((r 11) 10 0x1 10.4372 10.4988 -0.0076 0.0099 110.443 14 (v h 60) (fp 0 0) (s 8000 0.915587 1'
    ' 130600) (f r 7) (c 0 14 114 0 1 129 3 3 0 0 30 0)))'
)
