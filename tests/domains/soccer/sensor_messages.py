"""Literal messages from rcssserver 19.0.0 (``specs/rcssserver19-messages.txt``), for the sensor tests.

Captured from a real game (synch_mode, auto_mode, default noise): helios-base HELIOS_L players 1-10
(v18), a python player HELIOS_L 11 (v19) and a python online coach (v19) against HELIOS_R.
"""

#: see to HELIOS_L 11 (v19 python client) standing at (-20, -20), body 0, neck 0, default view
SEE = [
    '(see 0 ((f c) 28.2 45 0 0) ((f c t) 24.5 -35) ((f r t) 73.7 -11) ((f r b) 90 37) ((f g r b) 77.5 20) ((g r) 75.2 15) ((f g r t) 73.7 10) ((f p r b) 68.7 36) ((f p r c) 59.7 20) ((f p r t) 56.3 0) ((f t 0) 27.7 -44) ((f t r 10) 35.5 -32) ((f t r 20) 44.3 -25) ((f t r 30) 53.5 -21) ((f t r 40) 62.8 -18) ((f t r 50) 72.2 -15) ((f b r 20) 71.5 56) ((f b r 30) 77.5 50) ((f b r 40) 83.9 45) ((f b r 50) 91.8 40) ((f r 0) 79.8 14) ((f r t 10) 78.3 7) ((f r t 20) 77.5 0) ((f r t 30) 78.3 -7) ((f r b 10) 83.1 21) ((f r b 20) 87.4 27) ((f r b 30) 91.8 33) ((b) 27.1 45 0 0) ((l r) 72.2 90))',
    '(see 23 ((f c) 28.2 45 0 0) ((f c t) 24.5 -35 0 0) ((f r t) 73.7 -11) ((f r b) 90 37) ((f g r b) 77.5 20) ((g r) 75.2 15) ((f g r t) 73.7 10) ((f p r b) 68.7 36) ((f p r c) 59.7 20) ((f p r t) 56.3 0) ((f t 0) 27.7 -44 0 0) ((f t r 10) 35.5 -32 0 0) ((f t r 20) 44.3 -25) ((f t r 30) 53.5 -21) ((f t r 40) 62.8 -18) ((f t r 50) 72.2 -15) ((f b r 20) 71.5 56) ((f b r 30) 77.5 50) ((f b r 40) 83.9 45) ((f b r 50) 91.8 40) ((f r 0) 79.8 14) ((f r t 10) 78.3 7) ((f r t 20) 77.5 0) ((f r t 30) 78.3 -7) ((f r b 10) 83.1 21) ((f r b 20) 87.4 27) ((f r b 30) 91.8 33) ((b) 27.1 45) ((p "HELIOS_L" 4) 11 29 0 -0 54 105) ((p "HELIOS_L" 6) 20.1 60 0 -0.3 10 -39) ((p "HELIOS_L" 7) 22.2 35 0 -0.2 67 157) ((p "HELIOS_L") 27.1 48) ((p "HELIOS_L" 9) 18.2 2 0 -0 87 106) ((p "HELIOS_R") 73.7 16) ((p "HELIOS_R") 40.4 39) ((p "HELIOS_R") 36.6 25) ((p "HELIOS_R") 49.4 48) ((p "HELIOS_R" 5) 33.1 12 -0 -0 -166 153) ((p "HELIOS_R") 40.4 31) ((p "HELIOS_R") 40.4 46) ((p "HELIOS_R") 30 23) ((p "HELIOS_R") 40.4 55) ((p "HELIOS_R" 10) 24.5 20 -0 0.1 121 81) ((p "HELIOS_R") 40.4 40) ((l r) 72.2 90))',
    '(see 123 ((f c) 28.2 45) ((f c t) 24.5 -35) ((f r t) 73.7 -11) ((f r b) 90 37) ((f g r b) 77.5 20) ((g r) 75.2 15) ((f g r t) 73.7 10) ((f p r b) 68.7 36) ((f p r c) 59.7 20) ((f p r t) 56.3 0) ((f t 0) 27.7 -44 0 0) ((f t r 10) 35.5 -32) ((f t r 20) 44.3 -25) ((f t r 30) 53.5 -21) ((f t r 40) 62.8 -18) ((f t r 50) 72.2 -15) ((f b r 20) 71.5 56) ((f b r 30) 77.5 50) ((f b r 40) 83.9 45) ((f b r 50) 91.8 40) ((f r 0) 79.8 14) ((f r t 10) 78.3 7) ((f r t 20) 77.5 0) ((f r t 30) 78.3 -7) ((f r b 10) 83.1 21) ((f r b 20) 87.4 27) ((f r b 30) 91.8 33) ((p "HELIOS_L" 9) 9 6 -0 0 118 117) ((p "HELIOS_R") 73.7 16) ((p "HELIOS_R") 40.4 54) ((p "HELIOS_R") 30 44) ((p "HELIOS_R" 5) 14.9 36 -0 0.7 124 115) ((l r) 72.2 90))',
    '(see 223 ((f c) 28.2 45 0 0) ((f c t) 24.5 -35 0 0) ((f r t) 73.7 -11) ((f r b) 90 37) ((f g r b) 77.5 20) ((g r) 75.2 15) ((f g r t) 73.7 10) ((f p r b) 68.7 36) ((f p r c) 59.7 20) ((f p r t) 56.3 0) ((f t 0) 27.7 -44) ((f t r 10) 35.5 -32) ((f t r 20) 44.3 -25) ((f t r 30) 53.5 -21) ((f t r 40) 62.8 -18) ((f t r 50) 72.2 -15) ((f b r 20) 71.5 56) ((f b r 30) 77.5 50) ((f b r 40) 83.9 45) ((f b r 50) 91.8 40) ((f r 0) 79.8 14) ((f r t 10) 78.3 7) ((f r t 20) 77.5 0) ((f r t 30) 78.3 -7) ((f r b 10) 83.1 21) ((f r b 20) 87.4 27) ((f r b 30) 91.8 33) ((p "HELIOS_L" 9) 8.2 39 -0.164 1 -173 97) ((p "HELIOS_R") 73.7 16) ((p "HELIOS_R") 44.7 55) ((p "HELIOS_R") 30 46) ((p "HELIOS_R" 5) 16.4 56 0 0.8 131 109) ((l r) 72.2 90))',
    '(see 293 ((f c) 28.2 45 0 0) ((f c t) 24.5 -35 0 0) ((f r t) 73.7 -11) ((f r b) 90 37) ((f g r b) 77.5 20) ((g r) 75.2 15) ((f g r t) 73.7 10) ((f p r b) 68.7 36) ((f p r c) 59.7 20) ((f p r t) 56.3 0) ((f t 0) 27.7 -44) ((f t r 10) 35.5 -32) ((f t r 20) 44.3 -25) ((f t r 30) 53.5 -21) ((f t r 40) 62.8 -18) ((f t r 50) 72.2 -15) ((f b r 20) 71.5 56) ((f b r 30) 77.5 50) ((f b r 40) 83.9 45) ((f b r 50) 91.8 40) ((f r 0) 79.8 14) ((f r t 10) 78.3 7) ((f r t 20) 77.5 0) ((f r t 30) 78.3 -7) ((f r b 10) 83.1 21) ((f r b 20) 87.4 27) ((f r b 30) 91.8 33) ((p "HELIOS_L" 7) 24.5 58 0 -0.3 77 167) ((p "HELIOS_L" 9) 20.1 7 0.402 -0.2 -1 -91) ((p "HELIOS_R") 73.7 16) ((p "HELIOS_R") 49.4 49) ((p "HELIOS_R") 36.6 38) ((p "HELIOS_R") 54.6 58) ((p "HELIOS_R" 5) 24.5 29 0 -0 95 98) ((l r) 72.2 90))',
]

#: sense_body to the same player
SENSE_BODY = [
    '(sense_body 0 (view_mode high normal) (stamina 8000 1 130600) (speed 0 0) (head_angle 0) (kick 0) (dash 0) (turn 0) (say 0) (turn_neck 0) (catch 0) (move 0) (change_view 0) (change_focus 0) (arm (movable 0) (expires 0) (target 0 0) (count 0)) (focus (target none) (count 0)) (tackle (expires 0) (count 0)) (collision none) (foul (charged 0) (card none)) (focus_point 0 0))',
    '(sense_body 23 (view_mode high normal) (stamina 8000 0.814668 130600) (speed 0 0) (head_angle 0) (kick 0) (dash 0) (turn 0) (say 0) (turn_neck 100) (catch 0) (move 1) (change_view 0) (change_focus 0) (arm (movable 0) (expires 0) (target 0 0) (count 0)) (focus (target none) (count 0)) (tackle (expires 0) (count 0)) (collision none) (foul (charged 0) (card none)) (focus_point 0 0))',
    '(sense_body 124 (view_mode high normal) (stamina 8000 0.814668 130600) (speed 0 0) (head_angle 0) (kick 0) (dash 0) (turn 0) (say 0) (turn_neck 201) (catch 0) (move 1) (change_view 0) (change_focus 0) (arm (movable 0) (expires 0) (target 0 0) (count 0)) (focus (target none) (count 0)) (tackle (expires 0) (count 0)) (collision none) (foul (charged 0) (card none)) (focus_point 0 0))',
    '(sense_body 225 (view_mode high normal) (stamina 8000 0.814668 130600) (speed 0 0) (head_angle 0) (kick 0) (dash 0) (turn 0) (say 0) (turn_neck 302) (catch 0) (move 1) (change_view 0) (change_focus 0) (arm (movable 0) (expires 0) (target 0 0) (count 0)) (focus (target none) (count 0)) (tackle (expires 0) (count 0)) (collision none) (foul (charged 0) (card none)) (focus_point 0 0))',
    '(sense_body 296 (view_mode high normal) (stamina 8000 0.814668 130600) (speed 0 0) (head_angle 0) (kick 0) (dash 0) (turn 0) (say 0) (turn_neck 403) (catch 0) (move 1) (change_view 0) (change_focus 0) (arm (movable 0) (expires 0) (target 0 0) (count 0)) (focus (target none) (count 0)) (tackle (expires 0) (count 0)) (collision none) (foul (charged 0) (card none)) (focus_point 0 0))',
]

#: referee messages
HEAR_REFEREE = [
    '(hear 0 referee kick_off_l)',
    '(hear 33 referee play_on)',
    '(hear 126 referee kick_in_r)',
    '(hear 164 referee play_on)',
    '(hear 257 referee foul_charge_r)',
]

#: teammates (helios-base players say encoded strings)
HEAR_TEAMMATE = [
    '(hear 1 145 our 1 "RBV95R<I9U")',
    '(hear 76 76 our 6 "Bx+N-ArH8U")',
    '(hear 148 117 our 5 "BjWnx)..U3")',
    '(hear 222 142 our 4 "BeOdF>khsC")',
    '(hear 276 138 our 1 "RagZeoO7a/")',
]

#: opponents within audio range
HEAR_OPPONENT = [
    '(hear 3 18 opp "RhM8i+DCGk")',
    '(hear 75 62 opp "RJe>EY*62l")',
    '(hear 148 59 opp "RG(0xOFgU*")',
    '(hear 227 123 opp "RUawzYgwPC")',
    '(hear 276 106 opp "BUbX-0COsl")',
]

#: online coach freeform to a player that sent (clang (ver 7 16))
HEAR_ONLINE_COACH = [
    '(hear 0 online_coach_left (freeform "ref msg 0 at 0"))',
    '(hear 0 online_coach_left (freeform "ref msg 1 at 0"))',
    '(hear 20 online_coach_left (freeform "ref msg 6 at 20"))',
    '(hear 140 online_coach_left (freeform "ref msg 12 at 140"))',
    '(hear 160 online_coach_left (freeform "ref msg 13 at 160"))',
]

#: see_global to the v19 online coach of HELIOS_L (eye on)
SEE_GLOBAL = [
    '(see_global 0 ((g r) 52.5 0) ((g l) -52.5 0) ((b) 0 0 0 0) ((p "HELIOS_L" 1 goalie) -49 0 0 0 -24 0) ((p "HELIOS_L" 2) -25 -5 0 0 168 0) ((p "HELIOS_L" 3) -25 5 0 0 176 0) ((p "HELIOS_L" 4) -25 -10 0 0 -170 0) ((p "HELIOS_L" 5) -25 10 0 0 165 0) ((p "HELIOS_L" 6) -25 0 0 0 -162 0) ((p "HELIOS_L" 7) -15 -5 0 0 -168 0) ((p "HELIOS_L" 8) -15 5 0 0 -169 0) ((p "HELIOS_L" 9) -15 -10 0 0 172 0) ((p "HELIOS_L" 10) -15 10 0 0 166 0) ((p "HELIOS_L" 11) -33 -37 0 0 0 0))',
    '(see_global 23 ((g r) 52.5 0) ((g l) -52.5 0) ((b) 0 0 0 0) ((p "HELIOS_L" 1 goalie) -49.5097 0.0688815 -3.65862e-10 4.89625e-11 91 -90) ((p "HELIOS_L" 2) -16.074 -5.14537 0.000141139 -3.36413e-05 18 60) ((p "HELIOS_L" 3) -15.4257 4.75967 3.29177e-06 -3.12042e-07 -17 80) ((p "HELIOS_L" 4) -10.0324 -14.5569 0.00254765 -0.000715912 54 51) ((p "HELIOS_L" 5) -11.686 14.3827 0.00152886 -0.00111517 -50 39) ((p "HELIOS_L" 6) -9.42463 -1.86841 0.108138 -0.00955084 10 -49) ((p "HELIOS_L" 7) -1.34256 -6.87259 0.0995767 -0.0107357 67 90) ((p "HELIOS_L" 8) -1.53722 0.188178 0.059218 -0.00972463 -9 -89) ((p "HELIOS_L" 9) -1.14758 -19.1912 0.00202222 -0.00121855 87 19) ((p "HELIOS_L" 10) -1.59322 22.9338 0.292764 0.286763 44 -90) ((p "HELIOS_L" 11) -20 -20 0 0 0 0) ((p "HELIOS_R" 1 goalie) 49.4609 -0.0636717 4.67632e-10 -1.35024e-11 -93 -86) ((p "HELIOS_R" 2) 12.1832 5.7207 -0.038387 -0.00592278 -66 -90) ((p "HELIOS_R" 3) 13.1969 -4.2707 -0.00871475 0.00119723 72 90) ((p "HELIOS_R" 4) 12.2475 15.7174 -0.255128 0.131298 155 77) ((p "HELIOS_R" 5) 12.364 -13.1442 -0.223697 -0.068316 -166 -41) ((p "HELIOS_R" 6) 13.0953 0.276982 -0.174872 -4.85699e-07 179 2) ((p "HELIOS_R" 7) 8.20796 9.02262 -0.000138977 6.67436e-05 -43 -90) ((p "HELIOS_R" 8) 8.7152 -8.02808 -0.000200016 -8.90186e-05 -161 -36) ((p "HELIOS_R" 9) 2.29099 11.9694 -0.119046 0.0238758 -120 37) ((p "HELIOS_R" 10) 2.89642 -11.8203 -0.120381 -0.0107341 121 -40) ((p "HELIOS_R" 11) 9.84143 5.25192 -9.05406e-05 9.52856e-05 -61 -90))',
    '(see_global 124 ((g r) 52.5 0) ((g l) -52.5 0) ((b) -37.8043 32.8991 -0.204004 0.664477) ((p "HELIOS_L" 1 goalie) -51.122 6.6262 -5.38337e-05 9.41146e-05 -10 23) ((p "HELIOS_L" 2) -40.0899 3.51861 -4.40969e-05 3.04918e-05 85 -47) ((p "HELIOS_L" 3) -38.8844 13.0077 -0.0156786 -0.00233917 91 -39) ((p "HELIOS_L" 4) -38.0098 -4.91922 -4.52474e-06 8.9289e-07 90 -85) ((p "HELIOS_L" 5) -39.1928 23.9676 0.0351489 0.207594 79 -90) ((p "HELIOS_L" 6) -33.5014 10.8103 -4.22955e-05 0.000103193 101 -90) ((p "HELIOS_L" 7) -28.1544 -1.40257 -0.000112038 0.000231831 106 62) ((p "HELIOS_L" 8) -31.1227 20.7767 -0.224983 0.198273 135 89) ((p "HELIOS_L" 9) -11.0752 -19.0358 -0.00117156 0.00186354 117 -1) ((p "HELIOS_L" 10) -12.9725 27.3669 -6.89552e-05 0.000840585 166 90) ((p "HELIOS_L" 11) -20 -20 0 0 0 0) ((p "HELIOS_R" 1 goalie) 49.4609 -0.0636717 2.57766e-50 -1.73687e-51 91 89) ((p "HELIOS_R" 2) 4.14805 13.0168 5.48379e-06 2.31764e-05 156 -80) ((p "HELIOS_R" 3) 0.82998 0.217936 -0.000106543 3.83278e-05 140 28) ((p "HELIOS_R" 4) -2.63486 24.874 -6.59498e-05 0.000332247 167 50) ((p "HELIOS_R" 5) -8.24017 -10.8155 -0.16562 0.195444 124 60) ((p "HELIOS_R" 6) -18.1823 12.7601 -0.0451133 0.0258321 92 -90) ((p "HELIOS_R" 7) -22.5297 24.0883 -0.195725 0.105719 168 33) ((p "HELIOS_R" 8) -29.6371 1.10798 -0.157939 0.0558888 161 -32) ((p "HELIOS_R" 9) -35.9518 30.4865 -0.20959 0.356964 121 0) ((p "HELIOS_R" 10) -34.8848 -11.9132 -0.0157151 0.178931 90 -45) ((p "HELIOS_R" 11) -35.841 15.5124 -0.00157356 0.000987054 96 -25))',
    '(see_global 225 ((g r) 52.5 0) ((g l) -52.5 0) ((b) -47.7197 28.9584 -0.543443 -0.149609) ((p "HELIOS_L" 1 goalie) -51.2572 6.65177 -3.98136e-11 3.40918e-11 -10 71) ((p "HELIOS_L" 2) -41.5299 3.48716 -0.115589 0.0204978 101 -90) ((p "HELIOS_L" 3) -44.3386 11.3359 -0.0111729 -0.0148197 99 -20) ((p "HELIOS_L" 4) -43.2703 -2.96812 -0.0627043 0.0159104 96 -50) ((p "HELIOS_L" 5) -45.4547 19.6013 -0.268638 -0.146676 -151 89) ((p "HELIOS_L" 6) -39.5187 10.3562 -0.096033 -0.0276418 108 -90) ((p "HELIOS_L" 7) -31.9538 0.551171 -0.296983 -0.0671531 -170 -38) ((p "HELIOS_L" 8) -37.5369 19.8412 -0.275517 -0.0840873 -165 -37) ((p "HELIOS_L" 9) -14.6158 -14.9295 -0.117002 -0.0166332 122 50) ((p "HELIOS_L" 10) -15.8102 29.1993 -0.232108 -0.00585498 -180 89) ((p "HELIOS_L" 11) -20 -20 0 0 0 0) ((p "HELIOS_R" 1 goalie) 49.4609 -0.0636717 2.53773e-90 6.82387e-91 91 89) ((p "HELIOS_R" 2) 4.79832 15.5553 -0.0186769 0.00478381 164 -80) ((p "HELIOS_R" 3) 0.805503 1.44478 -0.000107458 -0.000128745 149 0) ((p "HELIOS_R" 4) -1.71807 25.7057 7.8573e-11 7.24692e-10 175 81) ((p "HELIOS_R" 5) -11.0178 -6.35101 -0.029672 0.0307121 136 54) ((p "HELIOS_R" 6) -24.2754 15.3493 -0.0632178 -0.0242886 146 80) ((p "HELIOS_R" 7) -28.8401 24.8953 -0.130612 -0.0888606 170 70) ((p "HELIOS_R" 8) -34.248 2.21803 -0.309933 -8.71412e-05 178 69) ((p "HELIOS_R" 9) -46.6149 29.3335 -0.397211 -0.095872 -165 90) ((p "HELIOS_R" 10) -39.9538 -9.19717 -0.329344 0.110603 158 -84) ((p "HELIOS_R" 11) -43.1095 13.968 -0.0575369 -0.0115457 105 -6))',
    '(see_global 296 ((g r) 52.5 0) ((g l) -52.5 0) ((b) -0.829304 29.7628 0.614021 -0.0332183) ((p "HELIOS_L" 1 goalie) -50.2225 6.42452 7.12824e-33 -2.9133e-33 92 -90) ((p "HELIOS_L" 2) -19.3248 5.12575 0.313848 0.0788937 9 -69) ((p "HELIOS_L" 3) -22.2296 18.0969 0.200722 0.00253114 4 -75) ((p "HELIOS_L" 4) -18.4932 -8.86968 0.201763 -0.0627794 -17 90) ((p "HELIOS_L" 5) -20.4773 27.9724 0.0995594 0.0263814 0 -90) ((p "HELIOS_L" 6) -14.8492 13.9962 0.245573 0.0464533 12 -90) ((p "HELIOS_L" 7) -6.34256 1.03298 0.187997 -0.0316558 -11 50) ((p "HELIOS_L" 8) -13.3648 25.4876 0.282006 -0.0215526 -5 8) ((p "HELIOS_L" 9) 1.70712 -17.7365 0.331815 -0.00262837 -1 88) ((p "HELIOS_L" 10) -1.72132 29.8749 0.397095 -0.0382885 4 -56) ((p "HELIOS_L" 11) -20 -20 0 0 0 0) ((p "HELIOS_R" 1 goalie) 49.4609 -0.0636717 2.47966e-130 5.05844e-131 91 89) ((p "HELIOS_R" 2) 13.9535 18.2805 0.0265155 -0.00559544 143 89) ((p "HELIOS_R" 3) 12.3632 4.17801 0.341497 0.120311 19 -25) ((p "HELIOS_R" 4) 11.0037 26.8706 0.26921 0.0483781 3 90) ((p "HELIOS_R" 5) 1.96629 -8.11189 0.255838 0.0264614 5 -89) ((p "HELIOS_R" 6) 0.971921 13.3477 0.214329 0.0100574 5 90) ((p "HELIOS_R" 7) -2.6366 22.9586 0.323323 -0.0123752 -1 77) ((p "HELIOS_R" 8) -12.3052 2.59732 0.270306 -0.0542675 -10 -80) ((p "HELIOS_R" 9) -28.0464 17.0245 0.0577952 0.0596273 46 -80) ((p "HELIOS_R" 10) -19.2871 -15.3103 0.265936 -0.162667 -32 -65) ((p "HELIOS_R" 11) -17.4184 17.7484 0.212338 -0.0504414 -15 20))',
]

#: what the online coach hears (referee, players)
COACH_HEAR = [
    '(hear 0 referee kick_off_l)',
    '(hear 76 (p "HELIOS_L" 7) "BxzPTMuZ8c")',
    '(hear 152 (p "HELIOS_L" 10) "R+Yz.v(zA9")',
    '(hear 241 (p "HELIOS_L" 1 goalie) "Bbh/KK*6(*")',
    '(hear 304 (p "HELIOS_L" 6) "Rr_K >XmcS")',
]

#: other replies to the online coach
COACH_OTHER = [
    '(clang (ver (p "HELIOS_L" 1 goalie) 7 8))',
    '(clang (ver (p "HELIOS_L" 10) 7 8))',
    '(clang (ver (p "HELIOS_L" 11) 7 16))',
    '(clang (ver (p "HELIOS_L" 2) 7 8))',
    '(clang (ver (p "HELIOS_L" 3) 7 8))',
    '(clang (ver (p "HELIOS_L" 4) 7 8))',
    '(clang (ver (p "HELIOS_L" 5) 7 8))',
    '(clang (ver (p "HELIOS_L" 6) 7 8))',
    '(clang (ver (p "HELIOS_L" 7) 7 8))',
    '(clang (ver (p "HELIOS_L" 8) 7 8))',
    '(clang (ver (p "HELIOS_L" 9) 7 8))',
    '(error cannot_say_freeform_while_playon)',
    '(init l ok)',
    '(ok eye on)',
    '(ok say)',
]

#: change_player_type to a player
CHANGE_PLAYER_TYPE = [
    '(change_player_type 1)',
    '(change_player_type 11)',
    '(change_player_type 2)',
    '(change_player_type 3)',
    '(change_player_type 10)',
]

#: init reply to a player
INIT = [
    '(init l 11 before_kick_off)',
]
