"""The player library: what an agent author builds a soccer team from.

A player knows the game only from its sensations, as on the real server:
nothing here imports ``domains.soccer.server``.

========================  ===========================================================
module                    what it gives
========================  ===========================================================
:mod:`.agent`             ``PlayerAgent``: the mpades agent to derive a player from
:mod:`.world`             ``WorldModel``: self, ball, players, play mode, from sensations
:mod:`.localize`          self-localisation from flags and lines
:mod:`.commands`          ``Commands``: one cycle's body/neck/view/say commands
:mod:`.skills`            go to, turn, intercept, tackle, goalie catch and position, look
:mod:`.kicking`           kick at a velocity or to a point (multi-step), hold, dribble
:mod:`.tactics`           pass lanes and shots judged against the opponents
:mod:`.formation`         home positions by ball position; 4-4-2, 4-3-3, 3-5-2, 5-3-2
:mod:`.motion`            the server's motion model for predictions
:mod:`.playmode`          referee messages and whose set play it is
:mod:`.field`, :mod:`.params`, :mod:`.geom`   pitch, server rules and player types, 2-D helpers
========================  ===========================================================

Coordinates are team coordinates (own goal at x = -52.5, attacking +x), angles
degrees.  ``docs/soccer-players.md`` shows how to write a team.
"""

from domains.soccer.player.agent import PlayerAgent
from domains.soccer.player.commands import Commands
from domains.soccer.player.formation import FORMATIONS, Formation, Role, formation
from domains.soccer.player.world import WorldModel

__all__ = ["PlayerAgent", "Commands", "WorldModel", "Formation", "Role", "FORMATIONS", "formation"]
