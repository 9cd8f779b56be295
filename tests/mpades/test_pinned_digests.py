"""Today's digests, pinned: a kernel change that alters any run's events fails here.

Every deterministic run the project ships is pinned by its digest (the
SHA-256 of its canonical event lines, which are the event section of its
trace) and its event count:

* each example config under ``examples/`` whose think time is declared; the
  bench example's measured "burner" agents get a declared 3 ticks instead,
  and that run is replayed from its own trace (think mode ``replay``), which
  must give the same digest;
* every condition of every study under ``experiments/studies`` at the
  study's first seed, its config built exactly as the experiments harness
  builds it (:func:`experiments.plan.expand`); ``limitations`` and the four
  soccer studies in their quick variants (the runs ``make test`` also makes),
  the others as planned;
* a selection of those again with subprocess hosts (two worker processes),
  and the bench workload with a protocol agent that does not import mpades:
  parallel runs must give the serial digest.

A deliberate change of the event stream must update these values and say
why in its commit.  Print the current values with
``python -m tests.mpades.test_pinned_digests``.
"""

from __future__ import annotations

import copy
import functools
import sys
from pathlib import Path
from typing import Any

import pytest

from experiments.plan import expand
from experiments.study import load_study, resolve_study_path
from mpades.config import load_config, parse_config
from mpades.runner import run

ROOT = Path(__file__).resolve().parents[2]
ECHO_CLIENT = [sys.executable, str(ROOT / "examples" / "protocol" / "echo_agent.py")]

# study name -> whether its quick variant is pinned (shorter runs, same code paths)
STUDIES = {"bench_example": False, "amdp_maze": False, "limitations": True,
           "opponent_models": True, "set_plays": True, "soccer_amdp": True,
           "soccer_amdp_games": True}


def example(name: str) -> dict[str, Any]:
    """An example config as data; the bench example's measured agents made declared."""
    data = load_config(ROOT / "examples" / name).model_dump(mode="json")
    if name == "bench.toml":
        for spec in data["agents"]:
            if spec["think"]["mode"] == "measured":
                spec["think"] = {"mode": "declared", "ticks": 3}
    return data


@functools.cache
def study_runs(study: str) -> dict[str, dict[str, Any]]:
    """Each condition of ``study`` at its first seed: condition -> run config data."""
    path = resolve_study_path(study)
    plan = expand(load_study(path), quick=STUDIES[study], source=str(path))
    return {r.condition: r.config for r in plan.runs if r.seed == plan.seeds[0]}


def protocol_bench() -> dict[str, Any]:
    return {"domain": "bench", "end_time": 2000, "seed": 3, "world": {"period": 10},
            "think": {"mode": "declared", "ticks": 2},
            "agents": [{"name": "echo", "count": 3, "host": "subprocess",
                        "command": ECHO_CLIENT},
                       {"name": "local", "type": "echo", "count": 2}]}


def case_config(case: str) -> dict[str, Any]:
    """The run config data of a case id (``example:<file>``, ``study:<name>:<condition>``)."""
    kind, _, rest = case.partition(":")
    if kind == "example":
        return example(rest)
    if kind == "study":
        study, _, condition = rest.partition(":")
        return copy.deepcopy(study_runs(study)[condition])
    assert case == "protocol:bench", case
    return protocol_bench()


def digest_of(data: dict[str, Any], hosts: str = "inprocess", out: Path | None = None
              ) -> tuple[str, int]:
    data = copy.deepcopy(data)
    if hosts != "inprocess":
        data["hosts"] = {**data.get("hosts", {}), "kind": hosts, "workers": 2}
    if out is not None:
        data["trace"] = True
    summary = run(parse_config(data), out_dir=out)
    assert summary["status"] == "ok"
    return summary["digest"], summary["events"]


# case -> (digest, events), recorded before the hot-path rewrite of issue 16; the soccer
# studies' quick runs were added later (in them the coached and uncoached levels of the two
# soccer_amdp studies have the same events: their coaches learn no rule from the tiny corpus).
PINNED: dict[str, tuple[str, int]] = {
    'example:bench.toml': ('25a2b438462d4caa653c895bd8cbe3a93d987abe3b7463ff118de6dbe895be78', 8988),
    'example:coin_world.toml': ('16c40c76e7084e459fb741ba4132e9a12dea85847a030bfd4b4b312d94ac6b29', 320),
    'example:maze.toml': ('68f67559f6a6b447e3f5e3ce427febe052ac7af14bcbe84bdbfd4339b0c96614', 90363),
    'example:predator_prey.toml': ('80eca246737cba7a28db65804d8f57b71ecfd18a97eb13092048189876d520ea', 35384),
    'study:bench_example:thinking=fast,period=p10': ('c3bb1df741e8dd026b7ba51f0142a3302c698ba8103faf268ca6a85b7f5c57ae', 2395),
    'study:bench_example:thinking=fast,period=p20': ('638ac3df8dd96bea76f6e1e3e71393a51b19e7fa5e01c282002fe1801d7f76b6', 1196),
    'study:bench_example:thinking=slow,period=p10': ('870c48fe0af30a4ded61131e8f87ecf7a39993f3b3f2134d13add6b23f06610c', 2005),
    'study:bench_example:thinking=slow,period=p20': ('c89ca9e46cbb41043c577a45240832b80df5af5733322dea24646a5e3f2f8174', 1156),
    'study:amdp_maze:agent=random,walls=static': ('7b843fbaf02fc4d8bd9e55027908d8662069ed6106b43f302f2edb33dbda1795', 44636),
    'study:amdp_maze:agent=random,walls=moving': ('e2217bab05f3e314b544187beda3a8f5092cb36488ace999ef9a20e783315a21', 39470),
    'study:amdp_maze:agent=wall_follower,walls=static': ('ddef2270b9f075e2ce64a2be837f350154a5e604f77ca4b0e46d2058cd3968e9', 5894),
    'study:amdp_maze:agent=wall_follower,walls=moving': ('3913a9b1e319dd59669e72cd656b2a7aeae0be2f0e080c0a6f83f96cf0b2eeb6', 11846),
    'study:amdp_maze:agent=stale_greedy,walls=static': ('fea4762b72f83f1ead84a90f6d0b0a8276103c72fa3c6b8c18c24a451c6f0170', 4058),
    'study:amdp_maze:agent=stale_greedy,walls=moving': ('b1e887b55e032dde237d8af3d8bc7d15519bd57196aec8a2babf71ae7f1ff3b8', 54560),
    'study:amdp_maze:agent=advised_s100,walls=static': ('cb4166f729f8fed457c39017914f4a62a90ee8a4ac1203b82a57f38b8ae1d278', 60003),
    'study:amdp_maze:agent=advised_s100,walls=moving': ('2fa6711c61f8a77c78e3e35459fc5869b4c1c680795fb1d9cd7266798beabbbb', 60003),
    'study:amdp_maze:agent=advised_s200,walls=static': ('115684a6c85ad541fbc53d877f4a3eae253548f70de93dcc6f8de4e59b83457d', 2829),
    'study:amdp_maze:agent=advised_s200,walls=moving': ('e3169fee1c20a7bcacbffb18d36adb1a08151a86a0e356edc3602867f7253474', 60003),
    'study:amdp_maze:agent=advised_s400,walls=static': ('7857a3ab4b7db6dac4450f2aaccc4e2fc32c12923d1b048f0ae90cfaad033cff', 2829),
    'study:amdp_maze:agent=advised_s400,walls=moving': ('e41c913de6c4ba71a057acb2f16bfee99307119ba6d4b86f42496e631a72836b', 60003),
    'study:amdp_maze:agent=advised_s800,walls=static': ('b4becff8a3b47972b9566e09a0e5677973659249d3add4bce24666ac56408b8a', 2901),
    'study:amdp_maze:agent=advised_s800,walls=moving': ('daf7b2e60ff2fc0e68c55cb934e060b495a2f7be42e2f4919b3e61fe17a66ee8', 4341),
    'study:amdp_maze:agent=advised_s1600,walls=static': ('c8e6c99b9b6ecbe5b2a7a68bfaf349dde6017c977f7bc08edb783ffd77c33d48', 2571),
    'study:amdp_maze:agent=advised_s1600,walls=moving': ('4cd277ecd6227fd1e49eee492fbbd8d0f8bfb4425cbf51692b9b11616a1db5b8', 4815),
    'study:amdp_maze:agent=advised_all,walls=static': ('290d17a9d6ffb334db0d6bdfeaa0f01698df977c048158825039072069d09ae2', 2559),
    'study:amdp_maze:agent=advised_all,walls=moving': ('708539273e96e0f610bde377bf6b7727e997827c36e0b8b356b319d7c5fe91e0', 4077),
    'study:amdp_maze:agent=advised_phase,walls=static': ('290d17a9d6ffb334db0d6bdfeaa0f01698df977c048158825039072069d09ae2', 2559),
    'study:amdp_maze:agent=advised_phase,walls=moving': ('44c19abdb718bade90b80ca2fef1af9eb902e18988d17ddca02e52538404ee19', 3159),
    'study:limitations:coach=none,limitation=none': ('175ceead694d8050e338dc9a53efed562bfb8b3e3f4f22378cd2619302659290', 40008),
    'study:limitations:coach=none,limitation=actions': ('d68cf78d2193b5b239801139d860fe47cdaf074b7474cf1f1250b593cf719c0c', 45612),
    'study:limitations:coach=none,limitation=actions_hidden': ('34061aebe3996d00da32d5cb091912e9f40ff354b4638760dd6a880c54991837', 45612),
    'study:limitations:coach=none,limitation=bandwidth_1in16': ('60bf5da8d307e92bc4c18ccb454a7c723181e95dea6ad19c19a7b1be4bfc0c77', 40008),
    'study:limitations:coach=none,limitation=bandwidth_1in4': ('ea0299f4b6cd4ed5eb9c8e09e6c3cacdd833c3599ecc530740e5d162517f844f', 40008),
    'study:limitations:coach=none,limitation=bandwidth_4per': ('f257d9e04af8417140fb73934ccf4978efc0611ff7b1d41a8716a4f54bb24933', 40008),
    'study:limitations:coach=none,limitation=memory_25': ('175ceead694d8050e338dc9a53efed562bfb8b3e3f4f22378cd2619302659290', 40008),
    'study:limitations:coach=none,limitation=distrust_exp3': ('d68cf78d2193b5b239801139d860fe47cdaf074b7474cf1f1250b593cf719c0c', 45612),
    'study:limitations:coach=none,limitation=distrust_mw': ('d68cf78d2193b5b239801139d860fe47cdaf074b7474cf1f1250b593cf719c0c', 45612),
    'study:limitations:coach=naive,limitation=none': ('1eace6220d938cce90850fdf15011b254467e4d2bd9507d5162931dad414e609', 12874),
    'study:limitations:coach=naive,limitation=actions': ('fcd9c0f1ac1ac4e5bb85acff8c0de579172e7d4eea14e4bbdb06d625c0d1d254', 33182),
    'study:limitations:coach=naive,limitation=actions_hidden': ('ce8a28519bfc4f753bdf00fa4d589b9fab9a7220e250e4c7105ae9838f0a7dad', 34576),
    'study:limitations:coach=naive,limitation=bandwidth_1in16': ('6eac6158482309907ee3b03a6d5a1e2a020b114e137b0d6fbfa00dfa1ae7e90a', 21756),
    'study:limitations:coach=naive,limitation=bandwidth_1in4': ('ca61f366763def8e2c2c93030e4930c339d886697db594c46c86616a0219a1f0', 15510),
    'study:limitations:coach=naive,limitation=bandwidth_4per': ('d242ab9d6cb56da04616ce48cf6aca28db6ad336529ef27a4065060666d8d05c', 12874),
    'study:limitations:coach=naive,limitation=memory_25': ('eefbc47ce57e81dea7b23c1de0d864f01ad71d0cf1859eda7888cccb547b4157', 29828),
    'study:limitations:coach=naive,limitation=distrust_exp3': ('a177f25e597399071dcfc68c372f5e652173625af8a09ddc12a45c55c681a2e7', 43784),
    'study:limitations:coach=naive,limitation=distrust_mw': ('efbf09b6c5313587d85cf844d6155c401dace6d1bdc0c8d372db1e2fa857f411', 35892),
    'study:limitations:coach=adaptive,limitation=none': ('544b3db23a9a4155fe9d741ea9e4a808abc804baf2ebe83618f6a492e0e0d18c', 14608),
    'study:limitations:coach=adaptive,limitation=actions': ('96509eddbfbb543ab260bb98014485742170190c908d1f211904761c6807e657', 17048),
    'study:limitations:coach=adaptive,limitation=actions_hidden': ('b1fa34ab79eed3db3129d11d824a1e6be8f7b8543e1df9e7a28863bbea3fa056', 21409),
    'study:limitations:coach=adaptive,limitation=bandwidth_1in16': ('8d2d6155a2340b75345ff44a09ce96064c01e6a4c08881476e30d8b40bd6c74f', 21512),
    'study:limitations:coach=adaptive,limitation=bandwidth_1in4': ('405d3c3264351cc1ba3a917b03ebd72b0cb5dbfd68a128673122beba09ee466d', 15464),
    'study:limitations:coach=adaptive,limitation=bandwidth_4per': ('9c4381a6902805883d56e9c7fcb9bc983a011758b618752107c8c4e76dca5bba', 7760),
    'study:limitations:coach=adaptive,limitation=memory_25': ('b5da85983a962422eacd272fa55094265f4b3a8ef590d0e9484b227b73f6dbd8', 29776),
    'study:limitations:coach=adaptive,limitation=distrust_exp3': ('19c14ec139e303bcbd1ecb386eecdd7616b4e1b72fd4552879e42bdfc1299476', 30170),
    'study:limitations:coach=adaptive,limitation=distrust_mw': ('a3247bbf53f689d9129dabb6f5154a013edd5eb5458f7b1333c006c28cad23d6', 22412),
    'study:opponent_models:opponent=short_pass': ('118286f1b733b3daaac93f4a29ebee5a2163a6801c158a0e30a0294d19105fc2', 12480),
    'study:opponent_models:opponent=long_ball': ('7667d8e13fe70d5823fe1a025a9a3f4fe77d0eca261fe115d88b99fc0cf79a60', 12566),
    'study:opponent_models:opponent=dribblers': ('43e69ba63dceb9709b61352bdf47fd33751e66146dae18592cc57ff874983a73', 12567),
    'study:opponent_models:opponent=pressing': ('ba120e9facf1745b495566a1c25c5ccb5289ec5378d8f676b098fb3bd990eba6', 12608),
    'study:set_plays:opponent=long_ball,plan=mastn_oracle': ('73d80789e295acbf7ea4962fc56473112534ac2becc4ad450fccce26660ac0b5', 4179),
    'study:set_plays:opponent=long_ball,plan=fixed': ('05fb73263fc629ce822c3dacc3d761282af629bed4e041a9232b47397bd58870', 4145),
    'study:soccer_amdp:team=advised,advice=none': ('da27dd4903ad3624ea6dbadd4440302b00110031f52cf9382f891bd9bd15916f', 16908),
    'study:soccer_amdp:team=advised,advice=g1': ('da27dd4903ad3624ea6dbadd4440302b00110031f52cf9382f891bd9bd15916f', 16908),
    'study:soccer_amdp:team=utility,advice=none': ('5eff9b893127694387d3df78c1c880013c83d40d5fbd526b0bb6c7b511f3a439', 10735),
    'study:soccer_amdp:team=utility,advice=g1': ('5eff9b893127694387d3df78c1c880013c83d40d5fbd526b0bb6c7b511f3a439', 10735),
    'study:soccer_amdp_games:opponent=short_pass,coach=none': ('d5ac40a25c8e663fa2a7165446052dd8c53db9d080711803c4322f18af1562ba', 26587),
    'study:soccer_amdp_games:opponent=short_pass,coach=amdp': ('d5ac40a25c8e663fa2a7165446052dd8c53db9d080711803c4322f18af1562ba', 26587),
    'protocol:bench': ('779d8adc10840ce317c41d35d06b9a0554413fc26a41e5a4ba2a58da4e4798ef', 2990),
}

# cases also run with subprocess hosts (each starts two worker processes)
PARALLEL = [
    'example:bench.toml',
    'example:coin_world.toml',
    'example:maze.toml',
    'example:predator_prey.toml',
    'study:bench_example:thinking=slow,period=p20',
    'study:amdp_maze:agent=advised_all,walls=moving',
    'study:limitations:coach=adaptive,limitation=actions_hidden',
    'study:limitations:coach=naive,limitation=distrust_exp3',
]


@pytest.mark.parametrize("case", sorted(PINNED))
def test_digest_is_pinned(case):
    assert digest_of(case_config(case)) == PINNED[case]


@pytest.mark.parametrize("case", PARALLEL)
def test_subprocess_hosts_give_the_pinned_digest(case):
    assert digest_of(case_config(case), hosts="subprocess") == PINNED[case]


def test_replayed_bench_example_gives_the_pinned_digest(tmp_path):
    data = case_config("example:bench.toml")
    assert digest_of(data, out=tmp_path / "declared") == PINNED["example:bench.toml"]
    for spec in data["agents"]:
        spec["think"] = {"mode": "replay", "trace": str(tmp_path / "declared")}
    digest, events = digest_of(data)
    assert (digest, events) == PINNED["example:bench.toml"]


def test_every_example_and_study_condition_is_pinned():
    assert set(all_cases()) == set(PINNED)


def all_cases() -> list[str]:
    cases = [f"example:{p.name}" for p in sorted((ROOT / "examples").glob("*.toml"))]
    cases += [f"study:{s}:{c}" for s in STUDIES for c in study_runs(s)]
    return [*cases, "protocol:bench"]


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    for case in all_cases():
        print(f"    {case!r}: {digest_of(case_config(case))!r},", flush=True)
