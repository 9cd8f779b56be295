"""A base player that writes its process id to ``pid_file`` at its ``at_cycle``-th sensation
(then plays on), so a test can kill its agent process mid-game.  Importable by path
from an agent process."""

from __future__ import annotations

import os
from typing import Any

from domains.soccer.teams.base import BasePlayer
from domains.soccer.teams.base_style import BaseStyle


class PidStyle(BaseStyle):
    pid_file: str
    at_cycle: int = 50


class PidPlayer(BasePlayer):
    Params = PidStyle

    def __init__(self, pid_file: str, at_cycle: int = 50, **params: Any) -> None:
        super().__init__(**params)
        self.pid_file, self.at_cycle, self.cycles = pid_file, at_cycle, 0

    def think(self, ctx: Any, sensation: Any) -> None:
        self.cycles += 1
        if self.cycles == self.at_cycle:
            with open(self.pid_file + ".tmp", "w") as f:
                f.write(str(os.getpid()))
            os.replace(self.pid_file + ".tmp", self.pid_file)
        super().think(ctx, sensation)
