"""A live game as a growing game log: a monitor client that writes what it is shown.

:class:`LiveFeed` connects to a server's player port as a monitor
(``(dispinit version 5)``; ours or rcssserver) and keeps, in a background
thread, the game so far as ``.rcg`` v6 text: the parameter lines it is sent,
then for every ``(show T (pm N) (tm L R SL SR) ...)`` a ``(playmode ...)``
line when the mode changes, a ``(team ...)`` line when names or score change,
and the show record.  The replay page (``mpades soccer view --live``)
fetches that text again and again, so it follows the game.
"""

from __future__ import annotations

import re
import socket
import threading

from domains.soccer.net import udp
from domains.soccer.server.field import PlayMode

_SHOW_HEAD = re.compile(r"\(show (\d+) \(pm (\d+)\) \(tm ([^)]*)\)")
#: seconds without a message after which the feed says the game is over (or gone)
SILENCE_S = 5.0


class LiveFeed:
    """The game a server shows its monitors, as ``.rcg`` text (see the module docstring)."""

    def __init__(self, host: str = "127.0.0.1", port: int = 6000) -> None:
        self.addr = (host, port)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.settimeout(SILENCE_S)
        self._lock = threading.Lock()
        self._lines = ["ULG6"]
        self._mode: int | None = None
        self._team = ""
        self.shows = 0
        self.over = False
        self._thread: threading.Thread | None = None

    def start(self) -> LiveFeed:
        """Say ``(dispinit version 5)`` and follow the game in a daemon thread; returns self."""
        self.sock.sendto(udp.encode("(dispinit version 5)"), self.addr)
        self._thread = threading.Thread(target=self._follow, name="live-feed", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        """Leave (``(dispbye)``) and close the socket."""
        self.over = True
        try:
            if self._server is not None:
                self.sock.sendto(udp.encode("(dispbye)"), self._server)
        except OSError:
            pass
        self.sock.close()

    _server: tuple[str, int] | None = None

    def text(self) -> str:
        """The game so far as ``.rcg`` text."""
        with self._lock:
            return "\n".join(self._lines) + "\n"

    def _follow(self) -> None:
        while not self.over:
            try:
                data, self._server = self.sock.recvfrom(65536)
            except (TimeoutError, OSError):
                self.over = True
                return
            try:
                self._take(udp.decode(data))
            except udp.DatagramTooLong:
                continue

    def _take(self, text: str) -> None:
        """One message: a parameter line kept as is, a show turned into log records."""
        if text.startswith(("(server_param ", "(player_param ", "(player_type ")):
            with self._lock:
                self._lines.append(text)
            return
        m = _SHOW_HEAD.match(text)
        if m is None:
            return  # (msg ...) and replies: not part of the picture
        t, mode, team = int(m.group(1)), int(m.group(2)), m.group(3)
        out = []
        if mode != self._mode:
            self._mode = mode
            try:
                out.append(f"(playmode {t} {PlayMode(mode).text})")
            except ValueError:
                pass
        if team != self._team:
            self._team = team
            out.append(f"(team {t} {team})")
        out.append(f"(show {t}{text[m.end():]}")
        with self._lock:
            self._lines.extend(out)
            self.shows += 1
            if mode == PlayMode.time_over:
                self.over = True
