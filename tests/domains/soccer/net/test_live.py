"""Following a live game: the monitor feed as a growing game log, and the page that follows it."""

from __future__ import annotations

import time
from pathlib import Path

from domains.soccer.net.live import LiveFeed
from domains.soccer.rcg_reader import read_lines
from domains.soccer.viewer.server import ViewerServer
from tests.domains.soccer.net.helpers import client_process, play_served


def test_the_live_feed_is_the_game_so_far_as_a_game_log(tmp_path: Path) -> None:
    feeds: list[LiveFeed] = []

    def watch(gw) -> None:
        feeds.append(LiveFeed("127.0.0.1", gw.ports[0]).start())

    summary, _ = play_served(tmp_path, left="statues", half_time=3, during=watch,
                             world={"kick_off_wait": 10},
                             clients=lambda gw: [client_process(gw.ports[0], team="statues")])
    (feed,) = feeds
    deadline = time.monotonic() + 10
    while not feed.over and time.monotonic() < deadline:
        time.sleep(0.05)
    feed.stop()
    log = read_lines(feed.text().encode(), "live")
    assert log.shows[-1].time == summary["metrics"]["cycles"] == 30
    assert [t.left for t in log.teams][-1:] == ["statues"]
    assert "time_over" in [pm for _, pm in log.play_modes]
    assert len(log.player_types) == 18


def test_the_page_follows_a_live_game(tmp_path: Path) -> None:
    from tests.domains.soccer.viewer.browser import chromium

    seen: list[dict] = []
    with chromium() as page:
        parts: dict = {}

        def clients(gw) -> list:
            # the page is open before the clients connect: it sees the game from its start
            parts["feed"] = feed = LiveFeed("127.0.0.1", gw.ports[0]).start()
            parts["viewer"] = viewer = ViewerServer(None, live=feed).start()
            page.get(viewer.url)
            return [client_process(gw.ports[0], team="statues")]

        def watch(gw) -> None:
            feed = parts["feed"]
            while not feed.over:
                time.sleep(0.3)
                seen.append(page.execute_script("return window.viewerState;"))
            time.sleep(1.5)  # one more fetch after the end
            seen.append(page.execute_script("return window.viewerState;"))

        try:
            summary, _ = play_served(
                tmp_path, left="statues", half_time=3, mode="realtime", during=watch,
                world={"kick_off_wait": 10}, clients=clients)
        finally:
            parts["viewer"].stop()
            parts["feed"].stop()
    ready = [s for s in seen if s.get("ready")]
    assert ready and all(s["following"] for s in ready)
    frames = [s["frames"] for s in ready]
    assert frames == sorted(frames) and len(set(frames)) >= 3  # it grew while the game ran
    assert all(s["frame"] == s["frames"] - 1 for s in ready)  # and showed the newest frame
    assert ready[-1]["lastCycle"] == summary["metrics"]["cycles"] == 30
