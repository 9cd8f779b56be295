"""The replay page in a real headless Chromium: it draws what the rcg says.

A real game from our server is served by ``mpades soccer view``'s server; the page parses it
in the browser; each check compares what the page drew (``window.viewerState`` and the canvas
pixels) with the same log read by our Python reader."""

from __future__ import annotations

import gzip
import math

import pytest
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

from domains.soccer.rcg_reader import RcgShow, read_rcg
from domains.soccer.viewer import PAGE_DIR
from domains.soccer.viewer.server import ViewerServer
from tests.domains.soccer.reference_messages import APPENDIX_A_SHOW
from tests.domains.soccer.viewer.browser import until, wait_for
from tests.domains.soccer.viewer.screenshot import take

GOALIE = 0x8

SAMPLE_RING = """
const [x, y, radius] = arguments;
const p = viewer.fieldToCanvas(x, y);
const ctx = document.getElementById('field').getContext('2d');
const out = [];  // above and below the centre, clear of the number drawn across it
for (const deg of [75, 90, 105, 255, 270, 285]) {
  const a = deg * Math.PI / 180;
  out.push(Array.from(ctx.getImageData(Math.round(p.x + radius * Math.cos(a)),
                                       Math.round(p.y + radius * Math.sin(a)), 1, 1).data));
}
return out;
"""


@pytest.fixture(scope="module")
def server(game_path):
    server = ViewerServer(game_path).start()
    yield server
    server.stop()


@pytest.fixture
def page(browser, server):
    """The served game freshly loaded (each test starts from frame 0 of the same game)."""
    browser.get(server.url)
    wait_for(browser, "window.viewerState.ready")
    return browser


def state(driver) -> dict:
    return driver.execute_script("return window.viewerState;")


def show_at(log, cycle: int) -> tuple[int, RcgShow]:
    """The first frame at or after ``cycle``, as the page seeks."""
    for k, show in enumerate(log.shows):
        if show.time >= cycle:
            return k, show
    raise AssertionError(cycle)


def rgb(hex_colour: str) -> tuple[int, int, int]:
    return tuple(int(hex_colour[i:i + 2], 16) for i in (1, 3, 5))


def near(pixel, colour, tol=6) -> bool:
    return all(abs(a - b) <= tol for a, b in zip(pixel[:3], colour, strict=True))


def isolated(show: RcgShow, log, k: int, j: int, clear_m: float = 4.5) -> bool:
    """Player j stands clear of every other player and of the ball's recent path."""
    p = show.players[j]
    others = [(q.x, q.y) for i, q in enumerate(show.players) if i != j]
    others += [s.ball[:2] for s in log.shows[max(0, k - 12):k + 1]]
    return all(math.hypot(p.x - x, p.y - y) > clear_m for x, y in others)


@pytest.mark.parametrize("cycle", [1, 300, 528, 600])
def test_seek_draws_the_logged_frame(page, game_log, cycle):
    k, show = show_at(game_log, cycle)
    page.execute_script("viewer.seekCycle(arguments[0]);", cycle)
    s = state(page)
    assert (s["frame"], s["cycle"], s["frames"]) == (k, show.time, len(game_log.shows))
    assert s["playMode"] == show.play_mode
    assert s["teams"] == [show.team.left, show.team.right]
    assert s["score"] == [show.team.score_l, show.team.score_r]
    assert (s["ball"]["x"], s["ball"]["y"], s["ball"]["vx"], s["ball"]["vy"]) == show.ball
    for drawn, p in zip(s["players"], show.players, strict=True):
        assert (drawn["side"], drawn["unum"]) == (p.side, p.unum)
        assert (drawn["x"], drawn["y"], drawn["body"], drawn["neck"]) == (p.x, p.y, p.body, p.neck)
        assert drawn["enabled"] == (p.state != 0) and drawn["goalie"] == bool(p.state & GOALIE)
        assert (drawn["viewWidth"], drawn["stamina"], drawn["type"]) == (p.view_width, p.stamina, p.type_id)
    # the HUD shows the same
    assert page.find_element(By.ID, "cycle").text == str(show.time)
    assert page.find_element(By.ID, "score-l").text == str(show.team.score_l)
    assert page.find_element(By.ID, "play-mode").text == show.play_mode.replace("_", " ")


def test_the_goal_changes_score_and_play_mode_on_the_right_frame(page, game_log):
    goal = next(k for k, s in enumerate(game_log.shows) if s.play_mode == "goal_l")
    page.execute_script("viewer.seekFrame(arguments[0]);", goal - 1)
    before = state(page)
    page.execute_script("viewer.seekFrame(arguments[0]);", goal)
    after = state(page)
    assert (before["score"], before["playMode"]) == ([0, 0], "play_on")
    assert (after["score"], after["playMode"]) == ([1, 0], "goal_l")
    assert after["cycle"] == game_log.shows[goal].time == 528


def test_canvas_pixels_show_players_in_team_colours_and_the_ball(page, game_log):
    colours = page.execute_script("return viewer.colors;")
    left, right = rgb(colours["left"]), rgb(colours["right"])
    assert left != right
    checked = {"l": 0, "r": 0}
    for cycle in (100, 450):
        k, show = show_at(game_log, cycle)
        page.execute_script("viewer.seekCycle(arguments[0]);", cycle)
        radius = state(page)["canvas"]["playerRadius"]
        for j, p in enumerate(show.players):
            if p.state == 0 or not isolated(show, game_log, k, j):
                continue
            goalie = bool(p.state & GOALIE)
            key = ("left" if p.side == "l" else "right") + ("Goalie" if goalie else "")
            own = rgb(colours[key])
            ring = page.execute_script(SAMPLE_RING, p.x, p.y, 0.66 * radius)
            assert all(near(px, own) for px in ring), (p.side, p.unum, ring)
            checked[p.side] += 1
        ball = page.execute_script(SAMPLE_RING, show.ball[0], show.ball[1], 0.0)
        assert near(ball[0], (255, 255, 255), tol=20), ball[0]
    assert checked["l"] >= 1 and checked["r"] >= 8, checked


def test_keys_buttons_slider_and_playing(page, game_log):
    times = [s.time for s in game_log.shows]
    body = page.find_element(By.TAG_NAME, "body")
    page.execute_script("viewer.seekCycle(200); viewer.setSpeed(1);")
    k = state(page)["frame"]
    body.send_keys(Keys.ARROW_RIGHT)
    assert state(page)["frame"] == k + 1
    body.send_keys(Keys.ARROW_LEFT)
    body.send_keys(Keys.ARROW_LEFT)
    assert state(page)["frame"] == k - 1
    ActionChains(page).key_down(Keys.SHIFT).send_keys(Keys.ARROW_RIGHT).key_up(Keys.SHIFT).perform()
    assert state(page)["frame"] == times.index(times[k - 1] + 10)
    body.send_keys(Keys.END)
    assert state(page)["frame"] == len(times) - 1
    body.send_keys(Keys.HOME)
    assert state(page)["frame"] == 0
    page.find_element(By.ID, "btn-fwd").click()
    assert state(page)["frame"] == 1
    body.send_keys("]")
    assert state(page)["speed"] == 2
    body.send_keys("v")
    assert state(page)["options"]["cones"] is True
    body.send_keys("v")
    # the seek slider
    page.execute_script("const s = document.getElementById('seek'); s.value = 400;"
                        "s.dispatchEvent(new Event('input'));")
    assert state(page)["frame"] == 400
    # the cycle box
    box = page.find_element(By.ID, "goto")
    box.clear()
    box.send_keys("333", Keys.ENTER)
    assert state(page)["cycle"] == 333
    # play at 16x for a moment, then pause with the space bar
    page.execute_script("viewer.setSpeed(16);")
    body.send_keys(" ")
    assert state(page)["playing"] is True
    until(lambda: state(page)["cycle"] >= 345)
    body.send_keys(" ")
    paused = state(page)
    assert paused["playing"] is False
    assert state(page)["frame"] == paused["frame"]


def test_messages_appear_at_their_cycle(page, game_log):
    (result,) = game_log.messages
    page.execute_script("viewer.seekCycle(arguments[0]);", result[0] - 1)
    assert state(page)["messages"] == []
    page.execute_script("viewer.seekFrame(1e9);")
    (shown,) = state(page)["messages"]
    assert (shown["time"], shown["board"], shown["text"]) == result
    items = page.find_elements(By.CSS_SELECTOR, "#messages li")
    assert len(items) == 1 and result[2] in items[0].text
    assert "future" not in items[0].get_attribute("class")


def reference_log() -> str:
    """A minimal rcg around the reference server's real show line (specs, Appendix A)."""
    return ("ULG6\n(playmode 30 play_on)\n(team 30 HELIOS_base opp 0 0)\n" + APPENDIX_A_SHOW + "\n"
            '(msg 30 1 "(result 202403251230 HELIOS_base_1-vs-opp_0)")\n(team 30 HELIOS_base opp 1 0)\n')


def test_reference_server_show_line_through_the_file_picker_from_disk(browser, tmp_path):
    path = tmp_path / "reference.rcg.gz"
    path.write_bytes(gzip.compress(reference_log().encode()))  # gzipped, as game_log_compression writes
    (show,) = read_rcg(path).shows
    page = browser
    page.get((PAGE_DIR / "index.html").as_uri())  # the page straight from disk, no server
    assert page.execute_script("return window.viewerState.ready;") is False
    page.find_element(By.ID, "file-input").send_keys(str(path))
    wait_for(page, "window.viewerState.file === 'reference.rcg.gz' && window.viewerState.ready")
    s = state(page)
    assert (s["frames"], s["cycle"], s["playMode"], s["teams"]) == (1, 30, "play_on", ["HELIOS_base", "opp"])
    assert (s["ball"]["x"], s["ball"]["y"]) == show.ball[:2]
    for drawn, p in zip(s["players"], show.players, strict=True):
        assert (drawn["x"], drawn["y"], drawn["body"], drawn["neck"]) == (p.x, p.y, p.body, p.neck)
        assert drawn["goalie"] == bool(p.state & GOALIE)
    assert [p["unum"] for p in s["players"] if p["goalie"]] == [1, 1]
    assert s["players"][6]["stamina"] == 7999.6
    assert s["messages"][0]["text"] == "(result 202403251230 HELIOS_base_1-vs-opp_0)"


def test_a_dropped_file_is_opened_and_a_bad_one_named(page):
    drop = """
    const [text, name] = arguments;
    const dt = new DataTransfer();
    dt.items.add(new File([text], name));
    document.dispatchEvent(new DragEvent('drop', {dataTransfer: dt, bubbles: true, cancelable: true}));
    """
    page.execute_script(drop, reference_log(), "dropped.rcg")
    wait_for(page, "window.viewerState.file === 'dropped.rcg'")
    broken = reference_log().replace("(v h 60)", "(v h)", 1)
    page.execute_script(drop, broken, "broken.rcg")
    error = wait_for(page, "window.viewerState.error")
    assert error.startswith("broken.rcg:4: malformed show line") and "view width" in error
    assert page.find_element(By.ID, "error").text == error
    page.execute_script(drop, "hello\n", "notes.txt")
    wait_for(page, "(window.viewerState.error || '').startsWith('notes.txt')")
    assert state(page)["error"] == "notes.txt:1: not a game log (no ULG header)"


def test_the_screenshot_tool_saves_the_page_at_a_cycle(browser, game_path, tmp_path):
    out = tmp_path / "shot.png"
    s = take(browser, game_path, out, 528, select=("l", 9))
    assert (s["cycle"], s["playMode"], s["selected"]) == (528, "goal_l", 8)
    width, height = browser.execute_script("return [innerWidth, innerHeight];")
    from PIL import Image

    with Image.open(out) as image:
        assert image.format == "PNG" and image.size == (width, height)


def test_older_show_forms_and_team_graphics(page, tmp_path):
    # v4: no (fp), no capacity, 11 counts; librcsc writes "(f" without the space
    old = APPENDIX_A_SHOW.replace(" (fp 0 0)", "").replace(" 130600)", ")").replace(
        " 30 0))", " 30))").replace(" (f l 11)", "(f l 11)")
    graphic = r'(msg 0 1 "(team_graphic_l (0 0 \"8 8 1 1\" \"a c #ffffff\" \"aaaaaaaa\")")'
    text = reference_log().replace("ULG6", "ULG4").replace(APPENDIX_A_SHOW, old)
    text = text.replace("(playmode 30", graphic + "\n(playmode 30")
    path = tmp_path / "old.rcg"
    path.write_text(text)
    (show,) = read_rcg(path).shows
    assert page.execute_script("return viewer.load(arguments[0], 'old.rcg');", text) is True
    s = state(page)
    assert (s["version"], s["frames"], s["file"]) == (4, 1, "old.rcg")
    for drawn, p in zip(s["players"], show.players, strict=True):
        assert (drawn["x"], drawn["y"], drawn["body"], drawn["neck"]) == (p.x, p.y, p.body, p.neck)
        assert drawn["capacity"] == p.capacity and drawn["viewWidth"] == p.view_width
    assert s["players"][1]["capacity"] is None and s["players"][6]["capacity"] == 130550
    # the tile is counted, not listed; the result is
    assert [m["text"][:7] for m in s["messages"]] == ["(result"]
    assert "1 team-graphic tiles hidden" in page.find_element(By.ID, "msg-count").text
