"""The replay viewer: one static page (``index.html``, ``rcg.js``, ``viewer.js``, ``viewer.css``)
that parses an rcg v4-v6 game log in the browser and plays it, and :mod:`.server`, which
serves the page and one game on a local port (``mpades soccer view GAME.rcg``)."""

from pathlib import Path

#: the folder of the static page; open ``index.html`` from here directly to pick a file
PAGE_DIR = Path(__file__).resolve().parent
