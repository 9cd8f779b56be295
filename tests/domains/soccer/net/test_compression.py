"""``(compression N)`` over real UDP: after the plain ``(ok compression N)`` every datagram both
ways is a zlib stream of its own, as the reference server's gzstreambuf and Decompressor make
them; a level over 9 is ignored for a player, a negative one turns compression off."""

from __future__ import annotations

import json
import sys
import threading
import zlib
from pathlib import Path

import pytest

from domains.soccer.net import udp
from domains.soccer.net.gateway import Gateway
from mpades.cli import main
from tests.domains.soccer.net.helpers import (
    RawPlayer,
    client_process,
    play_served,
    rcl_lines,
    wait_for,
)

ROOT = Path(__file__).resolve().parents[4]
CLIENT = ROOT / "examples" / "rcss_client.py"


def _inflate_alone(data: bytes) -> bytes:
    """One datagram inflated by a fresh zlib stream: it must be complete on its own."""
    return zlib.decompressobj().decompress(data)


def test_datagrams_deflate_and_inflate_one_by_one() -> None:
    data = udp.deflate(udp.encode("(see_global 3 ((b) 1 2 0 0))"), 6)
    assert _inflate_alone(data) == b"(see_global 3 ((b) 1 2 0 0))\0"
    assert data.endswith(b"\x00\x00\xff\xff")  # Z_SYNC_FLUSH's empty stored block
    z = zlib.compressobj(9)  # a client's: any zlib stream, sync-flushed or finished
    assert udp.decode(z.compress(b"(dash 100)\0") + z.flush(), level=9) == "(dash 100)"
    assert udp.decode(b"(dash 100)\0") == "(dash 100)"  # plain
    with pytest.raises(udp.NotDeflated):
        udp.decode(b"(dash 100)\0", level=1)
    with pytest.raises(udp.NotDeflated):
        udp.decode(data[:2], level=1)  # a header alone inflates to nothing
    with pytest.raises(udp.DatagramTooLong):
        udp.decode(zlib.compress(b" " * 100_000), level=1)  # more than the 8192-byte buffer
    assert [udp.compression_ack(t) for t in ("(ok compression 6)", "(ok compression -1)",
                                             "(ok compression 12)", "(ok eye on)")] == [
        6, -1, None, None]


def test_a_player_compresses_both_ways_from_the_ack_and_can_turn_it_off(tmp_path: Path) -> None:
    seen: dict = {"thinks": 0}
    raw_box: list[RawPlayer] = []

    def behave(raw: RawPlayer) -> None:
        seen["unum"] = int(raw.connect().split()[2])
        raw.send("(compression 12)")  # over 9: a player gets no reply, nothing changes
        raw.send("(compression 1)")
        while (text := raw.recv()) is not None and "time_over" not in text:
            if text != "(think)":
                continue
            seen["thinks"] += 1
            if raw.level == 1 and "compressed_at" not in seen:
                seen["compressed_at"] = seen["thinks"]
                raw.send("(dash 50)")  # deflated: the server must inflate it to run it
                raw.send(b"(dash 100)\0")  # plain while compressing: does not inflate
            elif raw.level == 1 and seen["thinks"] == seen["compressed_at"] + 2:
                raw.send("(compression -1)")  # its ack comes deflated, then plain again
            raw.send("(done)")

    def clients(gw: Gateway) -> list:
        raw = RawPlayer(gw.ports[0])
        raw_box.append(raw)
        proc = client_process(gw.ports[0], team="statues", players=10)

        def run() -> None:
            wait_for(lambda: len(gw.remotes) >= 10)
            behave(raw)

        threading.Thread(target=run, daemon=True).start()
        return [proc]

    # done_timeout 5 s, not the helper's 30: if the server stops inflating, the raw player's
    # (done) is never read and this fails in about 100 s instead of 10 minutes
    summary, _ = play_served(tmp_path, left="statues", half_time=2, clients=clients,
                             world={"kick_off_wait": 3}, done_timeout_s=5.0)
    (raw,) = raw_box
    assert summary["metrics"]["cycles"] == 20 and seen.get("compressed_at")
    assert "(ok compression 12)" not in raw.received
    # the ack came plain; from it until the ack of -1 every datagram inflates on its own
    levels = [level for level, _ in raw.datagrams]
    on = levels.index(1)
    off = levels.index(-1, on)
    assert raw.received[on - 1] == "(ok compression 1)"
    assert raw.received[off - 1] == "(ok compression -1)"
    deflated = [data for level, data in raw.datagrams[on:off]]
    assert len(deflated) > 5 and all(d[:1] == b"\x78" for d in deflated)  # zlib headers
    texts = [_inflate_alone(d) for d in deflated]
    assert all(t.endswith(b"\0") for t in texts)  # the text and its NUL, as the server sends
    assert any(t.startswith(b"(sense_body ") for t in texts)
    assert b"(error illegal_command_form)\0" in texts  # the plain dash
    assert all(data[:1] == b"(" for _, data in raw.datagrams[off:])  # plain again
    assert summary["metrics"]["net"]["not_inflated"] == 1
    lines = rcl_lines(tmp_path)
    me = f"remote_{seen['unum']}"
    assert any(ln.endswith(f"Recv {me}: (dash 50)") for ln in lines)
    assert not any(f"Recv {me}: (dash 100)" in ln for ln in lines)
    assert any(f"Refused {me}: a datagram that does not inflate" in ln for ln in lines)


def test_the_protocol_client_plays_compressed(tmp_path: Path) -> None:
    """examples/rcss_client.py --compression 6 (zlib from the spec alone) sees and dashes."""
    cmd = (f"cmd*2:{sys.executable} {CLIENT} --team {{team}} --port {{port}} --timeout 20 "
           "--compression 6")
    code = main(["soccer", "match", "--left", cmd, "--right", "statues",
                 "--set", "nr_normal_halfs=1", "--set", "nr_extra_halfs=0",
                 "--set", "kick_off_wait=2", "--set", "half_time=2",
                 "--done-timeout", "30", "--out", str(tmp_path), "--json"])
    assert code == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["metrics"]["net"]["not_inflated"] == 0
    assert summary["metrics"]["cycles"] == 20
    for unum in (1, 2):
        c = json.loads((tmp_path / f"launch-l-{unum}.log").read_text().strip().splitlines()[-1])
        assert c["compression"] == 6 and c["error_count"] == 0, c
        assert c["inflated"] > 40  # two messages a cycle at least, all of them deflated
        assert c["received"]["see"] > 10 and c["received"]["sense_body"] > 10
        assert c["received"]["think"] > 10
        assert c["sent"].get("dash", 0) + c["sent"].get("turn", 0) > 0
    text = "\n".join(rcl_lines(tmp_path))
    # the server inflated what they sent after the ack: their commands are in the log
    assert "Recv left_1: (compression 6)" in text and ": (dash 80)" in text
