"""The README's picture of the replay viewer, taken in headless Chromium::

    python -m tests.domains.soccer.viewer.screenshot GAME.rcg docs/img/viewer.png \\
        [--before-goal 8 | --cycle N] [--select l9]

``--before-goal K`` shows the frame K cycles before the log's first goal; ``--select`` picks
the player whose view cone and state panel are shown.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from selenium import webdriver

from domains.soccer.rcg_reader import read_rcg
from domains.soccer.viewer.server import ViewerServer
from tests.domains.soccer.viewer.browser import chromium, wait_for


def take(driver: webdriver.Chrome, game: Path, out: Path, cycle: int,
         select: tuple[str, int] | None = None) -> dict:
    """Serve ``game``, show ``cycle`` (with ``select``'s view cone), save a PNG of the page to
    ``out``; returns the page's viewerState."""
    server = ViewerServer(game).start()
    try:
        driver.get(server.url)
        wait_for(driver, "window.viewerState.ready")
        index = -1 if select is None else (0 if select[0] == "l" else 11) + select[1] - 1
        driver.execute_script("viewer.seekCycle(arguments[0]); viewer.select(arguments[1]);", cycle, index)
        out.parent.mkdir(parents=True, exist_ok=True)
        driver.save_screenshot(str(out))
        return driver.execute_script("return window.viewerState;")
    finally:
        server.stop()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("game", type=Path)
    ap.add_argument("out", type=Path)
    ap.add_argument("--cycle", type=int)
    ap.add_argument("--before-goal", type=int, default=8)
    ap.add_argument("--select", help="SIDE UNUM as l9 or r1")
    args = ap.parse_args(argv)
    cycle = args.cycle
    if cycle is None:
        goals = [s.time for s in read_rcg(args.game).shows if s.play_mode.startswith("goal_")
                 and not s.play_mode.startswith("goal_kick")]
        cycle = max(1, (goals[0] if goals else 1) - args.before_goal)
    select = (args.select[0], int(args.select[1:])) if args.select else None
    with chromium(1400, 860) as driver:
        state = take(driver, args.game, args.out, cycle, select)
    print(f"{args.out}: cycle {state['cycle']}, {state['teams'][0]} {state['score'][0]}-"
          f"{state['score'][1]} {state['teams'][1]}, {state['playMode']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
