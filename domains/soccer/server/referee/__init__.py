"""The soccer server's referee (``src/referee.cpp`` of rcssserver 19); see :mod:`.core`."""

from domains.soccer.server.referee.core import Referee

__all__ = ["Referee"]
