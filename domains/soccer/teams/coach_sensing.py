"""What every online coach reads from its sensation before its own work: its side, the
server's parameters and the referee's play modes.

:class:`SensingCoach` is the base of the online coaches that watch a game
(``coach.opponents.online``, ``coach.setplays.coach``, ``coach.soccer_amdp``).
Its :meth:`~SensingCoach.sensed` parses each message of a sensation (text or
data, :func:`~domains.soccer.protocol.parse.parse_sensation`), takes ``init``
(the side), ``server_param`` (:meth:`~SensingCoach.server_params`) and the
referee's ``hear`` (:meth:`~SensingCoach.referee`) itself, and yields every
other message to the coach, in the order they came -- so a coach sees its
``see_global`` after the referee's messages that came before it and before those
that came after.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import Any

from domains.soccer.protocol.parse import parse_sensation
from mpades.agent import Agent


def referee_play_mode(message: str) -> str | None:
    """The play mode a referee's ``message`` starts: ``goal_l_N``/``goal_r_N`` trimmed to
    ``goal_l``/``goal_r``; None for a card (``yellow_card_*``, ``red_card_*``), which changes
    no play mode; any other message as it is."""
    if message.startswith(("yellow_card", "red_card")):
        return None
    if message.startswith(("goal_l_", "goal_r_")):
        return message[:6]
    return message


class SensingCoach(Agent):
    """An online coach that knows its ``side`` and the ``play_mode`` from its sensations.

    ``side`` is None until ``(init SIDE ok)`` (a subclass may start it otherwise);
    ``play_mode`` follows the referee (:func:`referee_play_mode`) unless a subclass
    overrides :meth:`referee`.
    """

    side: str | None = None
    play_mode: str = "before_kick_off"

    def sensed(self, sensation: Iterable[str | dict[str, Any]] | None) -> Iterator[dict[str, Any]]:
        """The messages of ``sensation`` the coach itself has to read, in order: everything
        but ``init``, ``server_param`` and the referee's ``hear``, which it takes as it
        reaches them (see the module docstring)."""
        for msg in parse_sensation(sensation):
            kind = msg.get("type")
            if kind == "init":
                self.side = msg.get("side") or self.side
            elif kind == "server_param":
                self.server_params(msg["params"])
            elif kind == "hear" and msg.get("sender") == "referee":
                self.referee(str(msg["message"]))
            else:
                yield msg

    def server_params(self, params: dict[str, Any]) -> None:
        """Take the server's ``(server_param ...)`` (by name); the default ignores them."""

    def referee(self, message: str) -> None:
        """Take a referee's message: the default follows the play mode it starts."""
        mode = referee_play_mode(message)
        if mode is not None:
            self.play_mode = mode
