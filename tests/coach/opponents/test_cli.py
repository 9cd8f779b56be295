"""``mpades opponents recognise`` and ``mpades opponents formation`` on a real game log."""

import json

import pytest

from mpades.cli import main


def test_recognise_prints_the_posterior_after_each_set_play(chasers_vs_statues_path, capsys):
    assert main(["opponents", "recognise", str(chasers_vs_statues_path), "--side", "l",
                 "--delta", "10", "--fit-pace"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("side l, 2 set plays, observed 10 cycles after the kick, paces hold")
    assert out[1].split()[:3] == ["time", "mode", "hold"]
    assert out[2].split()[:2] == ["164", "kick_in_r"]
    assert out[-1].endswith("chase_ball")


def test_recognise_json_for_the_statues(chasers_vs_statues_path, capsys):
    assert main(["opponents", "recognise", str(chasers_vs_statues_path), "--side", "r",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["set_plays"] == 1 and out["updates"][0]["mode"] == "kick_off_l"
    # statues stand in their formation: hold and return_to_formation explain them (almost)
    # equally -- the formation is their mean position, a centimetre off where collisions pushed
    # -- and so does mark_nearest: they face away from the attackers (their logged views), so
    # know of nobody to mark
    post = out["posterior"]
    for model in ("hold", "return_to_formation", "mark_nearest"):
        assert post[model] == pytest.approx(1 / 3, abs=0.01)
    assert out["recognised"] == "hold" and sum(post.values()) == pytest.approx(1.0)


def test_formation_of_the_statues_is_the_kick_off_4_4_2(chasers_vs_statues_path, capsys):
    assert main(["opponents", "formation", str(chasers_vs_statues_path), "--side", "r",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["role"] == list(range(1, 12)) and out["rms"] < 0.5
    assert main(["opponents", "formation", str(chasers_vs_statues_path), "--side", "r"]) == 0
    text = capsys.readouterr().out.splitlines()
    unum, x, y, role = text[2].split()
    assert (unum, role) == ("1", "1") and float(x) == pytest.approx(-50, abs=0.05)
    assert float(y) == pytest.approx(0, abs=0.05)


def test_no_set_plays_and_bad_logs(chasers_vs_statues_path, tmp_path, capsys):
    assert main(["opponents", "recognise", str(chasers_vs_statues_path), "--side", "r",
                 "--delta", "5000"]) == 1
    assert "no set plays defended by side r" in capsys.readouterr().out
    bad = tmp_path / "bad.rcg"
    bad.write_text("ULG6\n(show 1 garbage)\n")
    assert main(["opponents", "formation", str(bad), "--side", "l"]) == 2
    err = capsys.readouterr().err
    assert "bad.rcg:2" in err and len(err.strip().splitlines()) == 1
