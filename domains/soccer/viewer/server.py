"""Serve the replay page and one game log on a local port (stdlib ``http.server``).

The page is the static files in :data:`domains.soccer.viewer.PAGE_DIR`; the game is served
at ``/game/NAME`` and the page is opened as ``/?rcg=/game/NAME``, so the same page also
works from disk with a file picker.  A live game (``live``: anything with a ``text()``
that returns the game so far, e.g. :class:`domains.soccer.net.live.LiveFeed`) is served at
``/game/live.rcg`` and the page opened with ``&follow=1`` fetches it every second.
Nothing but those files is served.
"""

from __future__ import annotations

import gzip
import threading
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any
from urllib.parse import quote, unquote, urlsplit

from domains.soccer.rcg_reader import RcgError, check_header
from domains.soccer.viewer import PAGE_DIR

LIVE_NAME = "live.rcg"
PAGE_FILES = {"index.html": "text/html", "rcg.js": "text/javascript", "pitch.js": "text/javascript",
              "viewer.js": "text/javascript", "viewer.css": "text/css"}


def check_game(path: str | Path) -> Path:
    """``path`` if it is a readable rcg v4-v6 text log (plain or gzipped); otherwise
    :class:`RcgError` with a one-line reason naming the file."""
    p = Path(path)
    try:
        with p.open("rb") as f:
            head = f.read(2)
            f.seek(0)
            if head == b"\x1f\x8b":
                with gzip.open(f) as g:
                    head = g.read(4)
            else:
                head = f.read(4)
    except IsADirectoryError:
        raise RcgError(f"{p}: is a folder, not a game log") from None
    except FileNotFoundError:
        raise RcgError(f"{p}: no such file") from None
    except OSError as exc:  # includes gzip's BadGzipFile
        raise RcgError(f"{p}: cannot read: {exc.strerror or exc}") from None
    check_header(head, str(p))
    return p


class ViewerServer(ThreadingHTTPServer):
    """An HTTP server for the page and one game; :meth:`start` runs it in a daemon thread."""

    daemon_threads = True

    def __init__(self, game: str | Path | None, host: str = "127.0.0.1", port: int = 0,
                 *, live: Any = None) -> None:
        if (game is None) == (live is None):
            raise ValueError("a viewer serves one game: a log file or a live feed")
        self.live = live
        self.game = check_game(game) if game is not None else Path(LIVE_NAME)
        super().__init__((host, port), _Handler)
        self._thread: threading.Thread | None = None

    @property
    def url(self) -> str:
        """The page's address with this game loaded."""
        host, port = self.server_address[:2]
        host = f"[{host}]" if ":" in str(host) else host
        follow = "&follow=1" if self.live is not None else ""
        return f"http://{host}:{port}/?rcg=/game/{quote(self.game.name)}{follow}"

    def start(self) -> ViewerServer:
        """Serve in a background thread; returns self."""
        self._thread = threading.Thread(target=self.serve_forever, name="rcg-viewer", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop serving and close the socket."""
        self.shutdown()
        self.server_close()


class _Handler(BaseHTTPRequestHandler):
    server: ViewerServer

    def do_GET(self) -> None:  # noqa: N802 (the stdlib's name)
        path = unquote(urlsplit(self.path).path)
        name = "index.html" if path == "/" else path.lstrip("/")
        if name in PAGE_FILES:
            self._send((PAGE_DIR / name).read_bytes(), PAGE_FILES[name] + "; charset=utf-8")
        elif name == "game/" + self.server.game.name and self.server.live is not None:
            self._send(self.server.live.text().encode("utf-8"), "application/octet-stream")
        elif name == "game/" + self.server.game.name:
            try:
                data = self.server.game.read_bytes()
            except OSError as exc:
                self.send_error(HTTPStatus.INTERNAL_SERVER_ERROR, f"cannot read the game: {exc}")
                return
            self._send(data, "application/octet-stream")
        else:
            self.send_error(HTTPStatus.NOT_FOUND)

    def _send(self, data: bytes, content_type: str) -> None:
        self.send_response(HTTPStatus.OK)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(data)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        self.wfile.write(data)

    def log_message(self, format: str, *args: object) -> None:  # noqa: A002
        pass  # quiet: the terminal shows the URL, not every request
