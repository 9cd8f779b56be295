"""The live monitor feed: what ``(dispinit version 5)`` on the player port gets.

As ``Monitor::sendInit`` and ``DispSenderMonitorV3::sendShow`` (monitor
protocol 3 to 5): the parameter lines (all of them, as the game log has
them), then after every step ``(show T (pm N) (tm L R SL SR) ((b) ...) ...)``
-- the game log's show record with the play mode's number and the score
inserted -- so rcssmonitor and soccerwindow2 can watch a live game.
Commands: ``(dispstart)`` kicks off, ``(dispbye)`` leaves (the gateway),
``(dispfoul ...)`` / ``(dispplayer ...)`` / ``(dispdiscard ...)`` /
``(dispcard ...)`` / ``(compression N)`` are answered but change nothing
(the referee's manual calls are not kept).
"""

from __future__ import annotations

import io

from domains.soccer.protocol.init_msgs import player_param_msg, player_type_msg, server_param_msg
from domains.soccer.protocol.scan import scanf
from domains.soccer.rcg import RcgWriter
from domains.soccer.server.stadium import Stadium


def parse_dispinit(text: str) -> float | None:
    """The monitor protocol version of ``(dispinit)`` (1) or ``(dispinit version V)``;
    ``None`` if the text is neither (``Stadium::parseMonitorInit``)."""
    if text.startswith("(dispinit)"):
        return 1.0
    count, values, _ = scanf(text, " ( dispinit version %lf ) ")
    return float(values[0]) if count == 1 else None


def monitor_init_messages(stadium: Stadium) -> list[str]:
    """``server_param``, ``player_param`` and the player types, as a monitor gets them."""
    return [server_param_msg(stadium.params), player_param_msg(stadium.player_params),
            *(player_type_msg(t) for t in stadium.types)]


class ShowFeed:
    """Writes the monitor's ``(show ...)`` of one stadium (the game log's record, reused)."""

    def __init__(self, stadium: Stadium) -> None:
        self.stadium = stadium
        self._writer = RcgWriter(io.StringIO(), stadium.params, stadium.player_params,
                                 stadium.types)

    def show(self) -> str:
        """The ``(show ...)`` of the stadium's state now."""
        s = self.stadium.state
        line = self._writer.show_line(s).rstrip("\n")
        head = f"(show {s.time}"
        left, right = (n or "null" for n in s.team_names)
        score = f" (pm {int(s.play_mode)}) (tm {left} {right} {int(s.score[0])} {int(s.score[1])}"
        p = s.penalties
        if p[0] + p[1] > 0 or p[2] + p[3] > 0:
            score += f" {int(p[0])} {int(p[1])} {int(p[2])} {int(p[3])}"
        return head + score + ")" + line[len(head):]


def monitor_command(stadium: Stadium, text: str) -> str | None:
    """Do a monitor's command; the reply to send, if any."""
    text = text.strip()
    if text == "(dispstart)":
        stadium.start()
        return None
    if text.startswith("(compression"):
        count, values, _ = scanf(text, " ( compression %d ) ")
        return f"(ok compression {values[0]})" if count == 1 else "(error illegal_command_form)"
    for head in ("(dispfoul", "(dispplayer", "(dispdiscard", "(dispcard"):
        if text.startswith(head):
            return None
    return "(error illegal_command_form)"
