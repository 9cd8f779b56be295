"""``mpades soccer view``: serves the page and the game on a local port; bad files are named
in one line."""

from __future__ import annotations

import re
import subprocess
import sys
import urllib.error
import urllib.request

import pytest

from mpades.cli import main


def get(url: str) -> tuple[int, bytes]:
    try:
        with urllib.request.urlopen(url, timeout=10) as response:
            return response.status, response.read()
    except urllib.error.HTTPError as exc:
        return exc.code, b""


def test_view_serves_the_page_and_the_game_until_stopped(game_path):
    proc = subprocess.Popen([sys.executable, "-m", "mpades.cli", "soccer", "view", str(game_path),
                             "--no-browser"], stdout=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        m = re.search(r"at (http://127\.0\.0\.1:(\d+)/\?rcg=(/game/\S+))", line)
        assert m, line
        url, port, game_url = m.groups()
        root = f"http://127.0.0.1:{port}"
        status, page = get(url)
        assert status == 200 and b"<title>mpades replay</title>" in page
        assert {get(root + f"/{name}")[0] for name in ("rcg.js", "pitch.js", "viewer.js", "viewer.css")} == {200}
        assert get(root + game_url) == (200, game_path.read_bytes())
        for other in ("/game/other.rcg", "/../README.md", "/__init__.py", "/server.py"):
            assert get(root + other)[0] == 404, other
    finally:
        proc.terminate()
        proc.wait(timeout=10)


@pytest.mark.parametrize(
    ("make", "needle"),
    [
        (lambda d: d / "missing.rcg", "missing.rcg: no such file"),
        (lambda d: d, ": is a folder, not a game log"),
        (lambda d: (d / "notes.rcg").write_text("hello\n") and d / "notes.rcg",
         "notes.rcg:1: not a game log (no ULG header)"),
        (lambda d: (d / "game.rcg").write_text('[{"version":"19.0.0"}]') and d / "game.rcg",
         "game.rcg: JSON game logs (game_log_version -1) are not supported"),
        (lambda d: (d / "bad.rcg.gz").write_bytes(b"\x1f\x8bnot gzip") and d / "bad.rcg.gz",
         "bad.rcg.gz: cannot read"),
    ],
)
def test_a_bad_game_is_one_line_with_exit_2(tmp_path, capsys, make, needle):
    assert main(["soccer", "view", str(make(tmp_path)), "--no-browser"]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1, err


def test_a_busy_port_is_one_line(game_path, capsys):
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        assert main(["soccer", "view", str(game_path), "--port", str(port), "--no-browser"]) == 2
    err = capsys.readouterr().err
    assert f"cannot serve on 127.0.0.1:{port}" in err and err.count("\n") == 1
