"""``mpades bench soccer``: a full game of chasers vs chasers, timed per part.

Plays one game (6000 cycles by default: two halves of ``half_time``) with
noise on and the ``.rcg``/``.rcl`` written to a temporary folder, and reports
cycles per second of wall time, the process's CPU time (which a loaded
machine inflates less), and the CPU time per cycle spent in the server's
parts: physics, referee, vision (see, sense_body, see_global), messages
(hearing, rendering, delivering to agents) and logs, the players' think
where they report it (the player library's agents do), plus the rest (the
kernel and other agents' thinking).  ``split_s`` adds the parts up: CPU seconds
in the ``server`` (all its parts), the ``players_think`` and the ``rest``.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from typing import Any


def register(bsub: argparse._SubParsersAction) -> None:
    """Add ``mpades bench soccer`` (entry point of group ``mpades.benches``)."""
    b = bsub.add_parser("soccer", help="a full game of chasers vs chasers, time per part")
    b.add_argument("--half-time", type=int, default=300, help="seconds per half (300: 3000 cycles)")
    b.add_argument("--seed", type=int, default=0)
    b.add_argument("--no-digest", action="store_true", help="do not digest the events")
    b.add_argument("--protocol", choices=("text", "data"), default=None,
                   help="what the players are sent (default: text for chasers, each team's choice "
                   "otherwise)")
    b.add_argument("--left", default="chasers", help="left team (default chasers)")
    b.add_argument("--right", default="chasers", help="right team (default chasers)")
    b.add_argument("--coach", default=None, metavar="NAME", help="an online coach for the left team")
    b.add_argument("--json", action="store_true")
    b.set_defaults(func=cmd_bench_soccer)


def bench_soccer(half_time: int = 300, seed: int = 0, digest: bool = True,
                 protocol: str | None = "text", left: str = "chasers", right: str = "chasers",
                 coach: str | None = None) -> dict[str, Any]:
    """Play one game (chasers vs chasers unless ``left``/``right`` say otherwise) and return
    the timings (see the module docstring); ``players_think`` is the in-process players'
    own time in ``think`` where they report it (``PlayerAgent.think_s``)."""
    from domains.soccer.cli import match_config
    from domains.soccer.server.world import SoccerWorld
    from mpades.canonical import Recorder
    from mpades.config import parse_config
    from mpades.engine import Engine
    from mpades.runner import build

    with tempfile.TemporaryDirectory() as tmp:
        world = {"half_time": half_time, "extra_half_time": 0, "log_dir": tmp}
        config = parse_config(match_config(left, right, seed=seed, world=world, protocol=protocol,
                                           coaches={"l": coach} if coach else None))
        prepared = build(config)
        engine = Engine(prepared.world, prepared.agents, end_time=config.end_time, seed=seed,
                        recorder=Recorder() if digest else None)
        start, cpu_start = time.perf_counter(), time.process_time()
        stats = engine.run()
        engine.close()
        wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
        soccer: SoccerWorld = prepared.world  # type: ignore[assignment]
        assert soccer.stadium is not None
        steps = soccer.metrics()["steps"]
        cycles = soccer.metrics()["cycles"]
        timing = dict(soccer.stadium.timing)
    parts = {k: round(1e6 * v / steps, 1) for k, v in timing.items()}
    think = sum(getattr(e.agent, "think_s", 0.0) for e in prepared.agents)
    if think:
        parts["players_think"] = round(1e6 * think / steps, 1)
    server = sum(timing.values())
    parts["kernel_and_agents"] = round(1e6 * (cpu - server - think) / steps, 1)
    split = {"server": round(server, 3), "players_think": round(think, 3),
             "rest": round(cpu - server - think, 3)}
    return {
        "cycles": cycles, "steps": steps, "wall_s": round(wall, 3), "cpu_s": round(cpu, 3),
        "cycles_per_s": round(steps / wall, 1), "us_per_cycle": parts, "split_s": split,
        "digest": stats.digest, "score": [soccer.metrics()["score_l"], soccer.metrics()["score_r"]],
    }


def cmd_bench_soccer(args: argparse.Namespace) -> int:
    protocol = args.protocol or ("text" if {args.left, args.right} == {"chasers"} else None)
    result = bench_soccer(args.half_time, args.seed, not args.no_digest, protocol, args.left,
                          args.right, args.coach)
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"soccer {args.left} vs {args.right}: {result['steps']} steps ({result['cycles']} "
          f"cycles) in {result['wall_s']} s ({result['cpu_s']} s of CPU) = "
          f"{result['cycles_per_s']} cycles/s, score {result['score'][0]}-{result['score'][1]}")
    split = result["split_s"]
    print(f"  CPU: server {split['server']} s, players' think {split['players_think']} s, "
          f"the rest (kernel, coach, other agents) {split['rest']} s")
    for part, us in result["us_per_cycle"].items():
        print(f"  {part:18} {us:8.1f} us/cycle")
    return 0
