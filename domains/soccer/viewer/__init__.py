"""The replay viewer: one static page that parses an rcg v4-v6 game log in the browser and
plays it (``index.html``; ``rcg.js`` reads the log, ``pitch.js`` draws a frame, ``viewer.js``
plays it and runs the controls, ``viewer.css``), and :mod:`.server`, which
serves the page and one game on a local port (``mpades soccer view GAME.rcg``)."""

from pathlib import Path

#: the folder of the static page; open ``index.html`` from here directly to pick a file
PAGE_DIR = Path(__file__).resolve().parent
