"""The text log (``.rcl``): every message the server received, and the referee's calls.

Lines are ``TIME,STOPPAGE<TAB>TEXT`` (``Logger::writeTextLog``) with TEXT

* ``Recv TEAM_UNUM: (dash 100)`` for a player's message (``writePlayerLog``,
  including its ``(init ...)``),
* ``Recv TEAM_Coach: ...`` for the online coach (``writeOnlineCoachLog``),
* ``Recv Coach: ...`` for the trainer (``writeCoachLog``),
* ``(referee kick_off_l)`` for each referee message (``writeRefereeAudio``),
* ``Lost TEAM_UNUM: REASON`` when a player's agent is lost (crashed, hung past its
  budget, speaking garbage): mpades knows this, the server cannot; the body stays.

Messages the server sends are not logged, as on the server.  The file is
``incomplete.rcl`` and renamed at close like the game log (``text_log_*``
parameters), or has the fixed name ``text_log_fixed_name.rcl`` throughout.
"""

from __future__ import annotations

import os
from datetime import datetime
from pathlib import Path
from typing import IO

from domains.soccer.params import ServerParams
from domains.soccer.rcg import open_log_file, rename_log_file
from domains.soccer.server.state import GameState


class RclWriter:
    """Writes one game's ``.rcl``; ``target`` is the log directory or an open text stream."""

    def __init__(
        self,
        target: str | os.PathLike | IO[str],
        server_params: ServerParams,
        *,
        fixed: bool | None = None,
        start_time: datetime | None = None,
    ) -> None:
        self.sp = server_params
        self.start_time = start_time or datetime.now()
        self.fixed = server_params.text_log_fixed if fixed is None else fixed
        self.path: Path | None = None
        self._owns = isinstance(target, str | os.PathLike)
        if self._owns:
            stem = server_params.text_log_fixed_name if self.fixed else "incomplete"
            self.path, self._out = open_log_file(target, stem, ".rcl",  # type: ignore[arg-type]
                                                 server_params.text_log_compression)
        else:
            self._out = target  # type: ignore[assignment]
        self._closed = False

    def write(self, time: int, stoppage: int, text: str) -> None:
        """One line ``TIME,STOPPAGE<TAB>TEXT``."""
        self._out.write(f"{time},{stoppage}\t{text}\n")

    def player(self, state: GameState, team: str, unum: int, message: str) -> None:
        """``Recv TEAM_UNUM: MESSAGE``."""
        self.write(state.time, state.stoppage, f"Recv {team}_{unum}: {message}")

    def online_coach(self, state: GameState, team: str, message: str) -> None:
        """``Recv TEAM_Coach: MESSAGE``."""
        self.write(state.time, state.stoppage, f"Recv {team}_Coach: {message}")

    def trainer(self, state: GameState, message: str) -> None:
        """``Recv Coach: MESSAGE``."""
        self.write(state.time, state.stoppage, f"Recv Coach: {message}")

    def lost(self, state: GameState, team: str, unum: int, reason: str) -> None:
        """``Lost TEAM_UNUM: REASON``: the player's agent is gone (mpades only)."""
        self.write(state.time, state.stoppage, f"Lost {team}_{unum}: {reason}")

    def referee(self, state: GameState, message: str) -> None:
        """``(referee MESSAGE)``."""
        self.write(state.time, state.stoppage, f"(referee {message})")

    def flush(self) -> None:
        self._out.flush()

    def close(self, state: GameState, coach_names: tuple[str, str] = ("", "")) -> Path | None:
        """Flush, close and rename (unless fixed) like ``Logger::renameLogs``; the final path."""
        if self._closed:
            return self.path
        self._closed = True
        self._out.flush()
        if not self._owns:
            return None
        self._out.close()
        if not self.fixed and self.path is not None:
            date_format = self.sp.log_date_format if self.sp.text_log_dated else None
            self.path = rename_log_file(self.path, state, coach_names, ".rcl", self.start_time,
                                        date_format)
        return self.path
