"""``mpades soccer serve``: the soccer server on UDP, for teams that speak its protocol.

::

    mpades soccer serve [--host 127.0.0.1] [--port 6000] [--mode synch|realtime]
        [--left TEAM|cmd:COMMAND] [--right TEAM|cmd:COMMAND] [--coach NAME|SIDE=NAME]
        [--think measured|declared] [--cpu-scale F] [--set K=V ...] --out DIR

Our teams named with ``--left``/``--right`` play in-process; each side
without one is eleven player slots (and an online-coach slot, unless
``--coach`` puts one of ours there) that remote clients connect into
(:mod:`domains.soccer.net.gateway`); a side given as ``cmd:COMMAND`` is such
slots whose clients the server launches itself, charged their CPU time
(:mod:`domains.soccer.net.launch`).  The game kicks off once both teams are
complete (``kick_off_wait`` cycles later, as the server's ``auto_mode``) and
ends at time over with its ``.rcg``, ``.rcl`` and ``summary.json`` in DIR.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from mpades.cli import UserError

#: the placeholder agent type of a remote client's slot
SLOT_TYPE = "domains.soccer.net.gateway:RemoteClient"
#: the think time of a launched team's players: their processes' CPU time, scale 1
LAUNCHED_THINK = {"mode": "measured", "cpu_scale": 1.0}
SIDE_NAMES = {"l": "left", "r": "right"}


def register(ssub: argparse._SubParsersAction) -> None:
    """Add ``serve`` and ``client`` to ``mpades soccer``."""
    s = ssub.add_parser("serve", help="the soccer server on UDP: remote teams connect to it")
    s.add_argument("--host", default="127.0.0.1",
                   help="address to bind (default 127.0.0.1: this machine only)")
    s.add_argument("--port", type=int, default=None,
                   help="player port (default 6000); the trainer's and online coach's are the "
                   "next two (0: any free ports, printed at start)")
    s.add_argument("--mode", choices=("synch", "realtime"), default="synch",
                   help="synch: step when every client sent (done); realtime: 100 ms cycles")
    s.add_argument("--left", help="our team on the left, in-process (default: remote clients)")
    s.add_argument("--right", help="our team on the right, in-process (default: remote clients)")
    s.add_argument("--coach", action="append", default=[], metavar="NAME",
                   help="our online coach for the left team (NAME) or SIDE=NAME")
    s.add_argument("--set", action="append", default=[], metavar="K=V",
                   help="a server or player parameter, e.g. --set half_time=60")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--done-timeout", type=float, default=1.25, metavar="S",
                   help="synch mode: seconds to wait for a client's (done) (default 1.25)")
    s.add_argument("--connect-timeout", type=float, default=60.0, metavar="S",
                   help="seconds to wait for the remote players before kicking off without "
                   "the missing ones (default 60)")
    s.add_argument("--out", required=True, help="folder for the .rcg, .rcl, summary.json")
    s.add_argument("--trace", action="store_true", help="also write the mpades trace")
    s.add_argument("--json", action="store_true", help="print the summary's metrics as JSON")
    s.add_argument("--quiet", action="store_true", help="do not report connections")
    add_launch_arguments(s)
    s.set_defaults(func=cmd_serve)

    from domains.soccer.net.client import register as register_client

    register_client(ssub)


def add_launch_arguments(parser: argparse.ArgumentParser) -> None:
    """``--think`` and ``--cpu-scale``: how launched teams' (``cmd:...``) think time counts."""
    parser.add_argument("--think", choices=("measured", "declared"), default="measured",
                        help="teams given as cmd:COMMAND: charge their processes' CPU time "
                        "(measured, the default) or nothing (declared 0: plain synch mode)")
    parser.add_argument("--cpu-scale", type=float, default=1.0, metavar="F",
                        help="simulated seconds per CPU second of a launched team (default 1)")


def launched_think(args: argparse.Namespace) -> dict[str, Any] | None:
    """The think spec of launched teams' slots from ``--think`` and ``--cpu-scale``
    (unset: measured, at scale 1; ``replay`` is refused, as a launched team's processes
    think for real)."""
    if args.think == "replay":
        raise UserError("--think replay cannot replay teams given as cmd:COMMAND (their "
                        "processes think for real): use measured or declared")
    if args.think == "declared":
        return None
    scale = 1.0 if args.cpu_scale is None else args.cpu_scale
    if not scale > 0:
        raise UserError(f"--cpu-scale must be > 0, got {scale:g}")
    return {"mode": "measured", "cpu_scale": scale}


def remote_slots(side: str, *, coach: bool, think: dict[str, Any] | None = None,
                 players: int = 11) -> list[dict[str, Any]]:
    """The ``[[agents]]`` entries of one side's remote clients: ``players`` players, a coach.

    ``think`` is the players' think-time source (default: the run's, declared 0
    ticks); ``{"mode": "measured"}`` charges what the gateway's ``cpu_meter`` reports.
    """
    out = [{"name": f"{side}{unum}", "type": SLOT_TYPE, "role": "player", "host": "external",
            "params": {"remote": True}, **({"think": think} if think else {})}
           for unum in range(1, players + 1)]
    if coach:
        out.append({"name": f"{side}-coach", "type": SLOT_TYPE, "role": "coach",
                    "host": "external", "params": {"remote": True}})
    return out


def serve_config(left: str | None, right: str | None, *, mode: str = "synch", seed: int = 0,
                 coaches: dict[str, str | tuple[str, dict[str, Any]]] | None = None,
                 world: dict[str, Any] | None = None,
                 trace: bool = False, remote_think: dict[str, Any] | None = None,
                 launched_think: dict[str, Any] | None = LAUNCHED_THINK) -> dict[str, Any]:
    """The run config of a served game: our teams in-process, slots for the rest.

    The side remote clients join first comes first in the config, so the first
    team to connect is on the left, as on the server.  ``mode`` "realtime" has
    the kernel pace the run to the wall clock; ``synch_mode`` (what clients
    read in ``server_param``) follows the mode unless ``world`` sets it;
    ``remote_think`` is the remote players' think-time source (:func:`remote_slots`).
    A team given as ``cmd[*N]:COMMAND`` (:mod:`domains.soccer.net.launch`) is remote
    too: N player slots (11 and a coach for ``cmd:``) with ``launched_think`` (default:
    measured CPU time, the kernel's scale 1); :func:`~domains.soccer.net.launch.serve_launched`
    starts its processes.
    """
    from domains.soccer.cli import END_TIME_LIMIT
    from domains.soccer.net.launch import TEAM_NAMES, TeamCommand, is_command
    from domains.soccer.teams import coach_agent, team_agents

    coaches = coaches or {}
    agents: list[dict[str, Any]] = []
    for side, team in (("l", left), ("r", right)):
        if team is None:
            agents += remote_slots(side, coach=side not in coaches, think=remote_think)
        elif is_command(team):
            count = TeamCommand.parse(team, f"--{SIDE_NAMES[side]}").count
            agents += remote_slots(side, coach=count is None and side not in coaches,
                                   think=launched_think, players=count or 11)
        else:
            agents += team_agents(team, side, team.rpartition(":")[2])
    if left is not None and right is not None and left == right and not is_command(left):
        raise UserError("--left and --right are the same team: there is nobody to wait for "
                        "(play it with mpades soccer match)")
    for side, coach in coaches.items():
        coach_name, coach_params = (coach, {}) if isinstance(coach, str) else coach
        team = left if side == "l" else right
        if team is None:
            raise UserError(f"--coach {side}={coach_name}: our coach needs our team on that side "
                            f"(--{'left' if side == 'l' else 'right'} TEAM)")
        # a launched team is named by its {team} placeholder (TEAM_NAMES)
        name = TEAM_NAMES[side] if is_command(team) else team.rpartition(":")[2]
        agents.append(coach_agent(coach_name, side, name, **coach_params))
    world = {"synch_mode": mode == "synch", **(world or {})}
    config = {"domain": "soccer", "end_time": END_TIME_LIMIT, "seed": seed, "trace": trace,
              "world": world, "agents": agents}
    if mode == "realtime":
        config["realtime"] = 1.0
    return config


def serve(config: dict[str, Any], out: Path, gateway: Any) -> dict[str, Any]:
    """Play the served game of ``config`` through ``gateway``; returns the summary (also in
    ``out/summary.json``, with the gateway's counts under ``metrics.net``)."""
    from mpades.config import ConfigError, parse_config
    from mpades.runner import SUMMARY_FILE, run

    def prepare(world: Any) -> None:
        world.gateway = gateway

    try:
        cfg = parse_config(config, "soccer serve")
        out.mkdir(parents=True, exist_ok=True)
        summary = run(cfg, out, source="soccer serve", hosts={"external": gateway},
                      prepare=prepare)
    except ConfigError as exc:
        raise UserError(str(exc)) from None
    finally:
        gateway.shutdown()
    summary["metrics"]["net"] = gateway.metrics()
    (out / SUMMARY_FILE).write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    return summary


def cmd_serve(args: argparse.Namespace) -> int:
    from domains.soccer.cli import _coaches, _world_params, print_match
    from domains.soccer.net.gateway import Gateway
    from domains.soccer.net.launch import LaunchError, launched_commands, serve_launched
    from domains.soccer.teams import TeamError

    out = Path(args.out)
    world = _world_params(args.set, out)
    try:
        commands = launched_commands(args.left, args.right)
        config = serve_config(args.left, args.right, mode=args.mode, seed=args.seed,
                              coaches=_coaches(args.coach), world=world, trace=args.trace,
                              launched_think=launched_think(args))
    except (TeamError, LaunchError) as exc:
        raise UserError(str(exc)) from None
    if args.port is None:
        ports = (int(world.get("port", 6000)), int(world.get("coach_port", 6001)),
                 int(world.get("olcoach_port", 6002)))
    else:
        ports = (args.port, args.port + 1, args.port + 2) if args.port else (0, 0, 0)

    def log(line: str) -> None:
        if not args.quiet:
            print(line, file=sys.stderr, flush=True)

    try:
        gateway = Gateway(args.host, ports, mode=args.mode, done_timeout_s=args.done_timeout,
                          connect_timeout_s=args.connect_timeout, log=log)
    except OSError as exc:
        raise UserError(f"cannot bind {args.host} ports {ports}: {exc.strerror or exc}") from None
    p, t, c = gateway.ports
    print(f"serving on {args.host}: players {p}, trainer {t}, online coach {c} "
          f"({args.mode} mode)", flush=True)
    try:
        summary = (serve_launched(config, out, gateway, commands) if commands
                   else serve(config, out, gateway))
    except LaunchError as exc:
        raise UserError(str(exc)) from None
    if args.json:
        print(json.dumps(summary["metrics"], indent=2))
        return 0
    print_match(summary, out)
    return 0
