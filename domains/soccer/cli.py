"""``mpades soccer``: play matches and scripted scenarios on the soccer world.

::

    mpades soccer match --left TEAM --right TEAM [--coach NAME | --advice FILE] --seed N --out DIR
        [--set K=V ...] [--think measured [--cpu-scale S] | --think replay --replay RUN] [--trace]
        (TEAM also cmd:COMMAND, an external team launched: domains.soccer.net.launch)
    mpades soccer script FILE --out DIR [--cycles N] [--seed N] [--set K=V ...]
    mpades soccer view GAME.rcg|--live HOST:PORT [--port N] [--host H] [--no-browser]
    mpades soccer serve [--host H] [--port N] [--mode synch|realtime] [--left TEAM] [--right TEAM]
        [--coach NAME] [--set K=V ...] --out DIR                    (domains.soccer.net.serve)
    mpades soccer client TEAM [--name NAME] [--host H] [--port N]   (domains.soccer.net.client)
    mpades soccer advise LOG.rcg [LOG.rcg ...] [--team NAME] [--out FILE]   (coach.soccer_amdp)
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from mpades.cli import UserError

#: entry-point group of further ``mpades soccer`` actions: ``register(subparsers) -> None``
ACTION_GROUP = "mpades.soccer.actions"
END_TIME_LIMIT = 10**7  # ticks; a game ends by itself at time_over long before


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``mpades soccer`` and its actions to ``sub``."""
    p = sub.add_parser("soccer", help="robot soccer after rcssserver 19: matches and scenarios")
    ssub = p.add_subparsers(dest="soccer_cmd", metavar="ACTION", parser_class=type(p))
    ssub.required = True

    m = ssub.add_parser("match", help="play a game and print the score and statistics")
    m.add_argument("--left", required=True, help="left team (statues, chasers, or module:function), "
                   "or an external team's command: cmd:./start.sh -h {host} -p {port} ...")
    m.add_argument("--right", required=True, help="right team")
    m.add_argument("--coach", action="append", default=[], metavar="NAME",
                   help="online coach for the left team (NAME), or SIDE=NAME (l=NAME, r=NAME), "
                   "with its params as :KEY=VALUE (l=amdp:logs=runs/*.rcg:gamma=0.9)")
    m.add_argument("--advice", action="append", default=[], metavar="FILE",
                   help="CLang the left team's online coach says (lines 'CYCLE MESSAGE'; the "
                   "'script' coach), or SIDE=FILE")
    m.add_argument("--seed", type=int, default=0)
    m.add_argument("--out", required=True, help="folder for the .rcg, .rcl, summary.json")
    m.add_argument("--set", action="append", default=[], metavar="K=V",
                   help="a server or player parameter, e.g. --set ball_decay=0.94")
    m.add_argument("--protocol", choices=("text", "data"), default=None,
                   help="what the players are sent: the server's text or structured data "
                   "(default: each team's own choice)")
    m.add_argument("--trace", action="store_true", help="also write the mpades trace")
    m.add_argument("--think", choices=("declared", "measured", "replay"), default=None,
                   help="what a think cycle costs in simulated time: nothing (declared, the "
                   "default for our teams), its CPU time (measured, the default for cmd: teams, "
                   "whose processes' CPU time is read; `mpades profile OUT` shows it), or what an "
                   "earlier run's trace recorded (replay --replay RUN; not for cmd: teams)")
    m.add_argument("--cpu-scale", type=float, default=None, metavar="S",
                   help="with --think measured: simulated seconds per CPU second (default 1)")
    m.add_argument("--replay", metavar="RUN", help="with --think replay: the earlier run's "
                   "folder or trace.jsonl (it was played with --trace)")
    m.add_argument("--json", action="store_true", help="print the summary as JSON")
    m.add_argument("--done-timeout", type=float, default=1.25, metavar="S",
                   help="teams given as cmd:COMMAND: seconds to wait for a client's (done)")
    m.set_defaults(func=cmd_match)

    s = ssub.add_parser("script", help="run a scripted scenario (JSON lines) and write its .rcg")
    s.add_argument("script", help="the scenario: one JSON object per line")
    s.add_argument("--out", required=True)
    s.add_argument("--cycles", type=int, help="steps to run (default: the last cycle + 1)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--set", action="append", default=[], metavar="K=V")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_script)

    v = ssub.add_parser("view", help="replay a game log (.rcg) in the browser, or follow a "
                        "live game (--live)")
    v.add_argument("game", nargs="?",
                   help="an rcg v4-v6 game log, ours or rcssserver's (.rcg or .rcg.gz)")
    v.add_argument("--live", metavar="HOST:PORT",
                   help="follow the game of the server at HOST:PORT (its player port), as a "
                   "monitor does")
    v.add_argument("--port", type=int, default=0, help="local port (default: any free one)")
    v.add_argument("--host", default="127.0.0.1", help="address to serve on (default: 127.0.0.1)")
    v.add_argument("--no-browser", action="store_true", help="print the address, do not open it")
    v.set_defaults(func=cmd_view)

    from domains.soccer.net.serve import register as register_net  # serve, client

    register_net(ssub)

    # further actions from other packages (e.g. the coach's ``advise``), by entry point
    from importlib.metadata import entry_points

    for ep in sorted(entry_points(group=ACTION_GROUP), key=lambda e: e.name):
        ep.load()(ssub)


def _world_params(assignments: list[str], out: Path) -> dict[str, Any]:
    from domains.soccer.params import ParamError, parse_assignments

    try:
        params = parse_assignments(assignments)
    except ParamError as exc:
        raise UserError(str(exc)) from None
    params.setdefault("log_dir", str(out))
    return params


def _run(config: dict[str, Any], out: Path) -> dict[str, Any]:
    from mpades.config import ConfigError, parse_config
    from mpades.hosts import HostError
    from mpades.runner import run
    from mpades.think import ReplayError

    try:
        cfg = parse_config(config, "soccer")
        out.mkdir(parents=True, exist_ok=True)
        summary = run(cfg, out, source="soccer")
    except (ConfigError, ReplayError, HostError) as exc:
        raise UserError(str(exc)) from None
    _print_notes(summary["notes"])
    return summary


def _print_notes(notes: list[str]) -> None:
    """The run's warnings on standard error, and its notes (one per measured agent whose
    cycles cost a tick, often all 22 players) as the first and a count."""
    import sys

    warnings = [n for n in notes if not n.startswith("note:")]
    rest = [n for n in notes if n.startswith("note:")]
    for line in warnings + rest[:1]:
        print(line, file=sys.stderr)
    if len(rest) > 1:
        print(f"note: and {len(rest) - 1} more agents like it (summary.json: notes)",
              file=sys.stderr)


def match_config(left: str, right: str, *, seed: int = 0,
                 coaches: dict[str, str | tuple[str, dict[str, Any]]] | None = None,
                 world: dict[str, Any] | None = None, protocol: str | None = None,
                 trace: bool = False, advice: dict[str, list[tuple[int, str]]] | None = None,
                 think: dict[str, Any] | None = None) -> dict[str, Any]:
    """The run config (as a mapping) of a match between two teams; ``coaches`` maps a side to
    a coach name or ``(name, params)``; ``advice`` maps a side to the ``[cycle, message]``
    script its online coach says (the ``script`` coach); ``think`` is every agent's
    think-time source (the config's ``[think]``, e.g. ``{"mode": "measured"}``; default:
    declared, 0 ticks)."""
    from domains.soccer.teams import coach_agent, team_agents

    name_l, name_r = left.rpartition(":")[2], right.rpartition(":")[2]
    if name_l == name_r:
        name_l, name_r = f"{name_l}_l", f"{name_r}_r"
    options = {} if protocol is None else {"protocol": protocol}
    agents = team_agents(left, "l", name_l, **options)
    agents += team_agents(right, "r", name_r, **options)
    for side, coach in (coaches or {}).items():
        name, params = (coach, {}) if isinstance(coach, str) else coach
        agents.append(coach_agent(name, side, name_l if side == "l" else name_r, **params))
    for side, script in (advice or {}).items():
        agents.append(coach_agent("script", side, name_l if side == "l" else name_r,
                                  script=[list(item) for item in script]))
    config = {"domain": "soccer", "end_time": END_TIME_LIMIT, "seed": seed, "trace": trace,
              "world": dict(world or {}), "agents": agents}
    if think is not None:
        config["think"] = dict(think)
    return config


def _think(args: argparse.Namespace) -> dict[str, Any] | None:
    """The ``[think]`` table ``--think``, ``--cpu-scale`` and ``--replay`` ask for."""
    if args.cpu_scale is not None and args.think != "measured":
        raise UserError("--cpu-scale needs --think measured")
    if (args.replay is not None) != (args.think == "replay"):
        raise UserError("--think replay and --replay RUN go together")
    if args.think == "measured":
        return {"mode": "measured", "cpu_scale": 1.0 if args.cpu_scale is None else args.cpu_scale}
    if args.think == "replay":
        return {"mode": "replay", "trace": args.replay}
    return None


def _coaches(specs: list[str]) -> dict[str, tuple[str, dict[str, Any]]]:
    """``--coach`` values: ``[SIDE=]NAME[:KEY=VALUE...]`` (VALUE a TOML value or a word)."""
    import tomllib

    out = {}
    for spec in specs:
        side, eq, rest = spec.partition("=")
        if not eq or side not in ("l", "r"):
            side, rest = "l", spec
        parts = rest.split(":")
        name = ":".join(p for p in parts if "=" not in p)
        params: dict[str, Any] = {}
        for part in (p for p in parts if "=" in p):
            key, _, text = part.partition("=")
            try:
                params[key] = tomllib.loads(f"v = {text}")["v"]
            except tomllib.TOMLDecodeError:
                params[key] = text
        if not name or not all(params):
            raise UserError(f"--coach {spec!r}: expected NAME, l=NAME or r=NAME, then any "
                            ":KEY=VALUE params")
        out[side] = (name, params)
    return out


def _advice(specs: list[str]) -> dict[str, list[tuple[int, str]]]:
    from domains.soccer.teams.coaches import ScriptError, read_script

    out = {}
    for spec in specs:
        side, eq, path = spec.partition("=")
        if not eq or side not in ("l", "r"):
            side, path = "l", spec
        try:
            out[side] = read_script(Path(path))
        except ScriptError as exc:
            raise UserError(str(exc)) from None
    return out


def cmd_match(args: argparse.Namespace) -> int:
    from domains.soccer.net.launch import is_command
    from domains.soccer.teams import TeamError

    if is_command(args.left) or is_command(args.right):
        from domains.soccer.net.launch import cmd_match_launched

        return cmd_match_launched(args)
    out = Path(args.out)
    world = _world_params(args.set, out)
    coaches, advice = _coaches(args.coach), _advice(args.advice)
    both = sorted(set(coaches) & set(advice))
    if both:
        raise UserError(f"side {both[0]} has both a --coach and --advice (one coach per team)")
    think = _think(args)
    try:
        config = match_config(args.left, args.right, seed=args.seed, coaches=coaches,
                              world=world, protocol=args.protocol, trace=args.trace, advice=advice,
                              think=think)
    except TeamError as exc:
        raise UserError(str(exc)) from None
    summary = _run(config, out)
    if args.json:
        print(json.dumps(summary["metrics"], indent=2))
        return 0
    print_match(summary, out)
    return 0


def print_match(summary: dict[str, Any], out: Path) -> None:
    """The score line and the statistics table of a finished match."""
    m = summary["metrics"]
    print(f"{m['team_l']} {m['score_l']} - {m['score_r']} {m['team_r']}   "
          f"({m['cycles']} cycles, {summary['wall_s']:.1f} s wall, digest {summary['digest'][:12]})")
    rows = [
        ("possession", f"{100 * m['possession_l']:.0f}%", f"{100 * m['possession_r']:.0f}%"),
        ("shots", m["shots_l"], m["shots_r"]),
        ("passes", m["passes_l"], m["passes_r"]),
        ("intercepted", m["intercepted_l"], m["intercepted_r"]),
        ("set plays", m["set_plays_l"], m["set_plays_r"]),
        ("  kick-ins", m["kick_in_l"], m["kick_in_r"]),
        ("  corners", m["corner_kick_l"], m["corner_kick_r"]),
        ("  goal kicks", m["goal_kick_l"], m["goal_kick_r"]),
        ("  free kicks", m["free_kick_l"], m["free_kick_r"]),
        ("offsides", m["offsides_l"], m["offsides_r"]),
        ("fouls", m["fouls_l"], m["fouls_r"]),
        ("yellow / red", f"{m['yellow_cards_l']} / {m['red_cards_l']}",
         f"{m['yellow_cards_r']} / {m['red_cards_r']}"),
    ]
    width = max(len(str(m["team_l"])), 8)
    print(f"{'':14} {m['team_l']:>{width}} {m['team_r']:>{width}}")
    for label, a, b in rows:
        print(f"{label:14} {a!s:>{width}} {b!s:>{width}}")
    print(f"commands {m['commands']} ({m['command_errors']} refused)   logs: "
          f"{', '.join(sorted(p.name for p in out.glob('*.rc[gl]')))}")


def cmd_script(args: argparse.Namespace) -> int:
    from domains.soccer.script import ScriptError, load_script

    out = Path(args.out)
    try:
        script = load_script(args.script)
    except ScriptError as exc:
        raise UserError(str(exc)) from None
    world = _world_params(args.set, out)
    world["script"] = str(Path(args.script).resolve())
    cycles = args.cycles if args.cycles is not None else (script[-1].cycle + 1 if script else 1)
    if cycles < 1:
        raise UserError(f"--cycles must be >= 1, got {cycles}")
    config = {"domain": "soccer", "seed": args.seed, "world": world, "agents": [],
              "end_time": cycles * 10}
    summary = _run(config, out)
    m = summary["metrics"]
    if args.json:
        print(json.dumps(m, indent=2))
        return 0
    print(f"{Path(args.script).name}: {m['steps']} steps, play mode {m['play_mode']}, score "
          f"{m['score_l']}-{m['score_r']} -> {out}")
    return 0


def cmd_view(args: argparse.Namespace) -> int:
    from domains.soccer.rcg_reader import RcgError
    from domains.soccer.viewer.server import ViewerServer

    live = None
    if (args.game is None) == (args.live is None):
        raise UserError("view needs a game log or --live HOST:PORT (one of them)")
    if args.live is not None:
        from domains.soccer.net.live import LiveFeed

        host, _, port = args.live.rpartition(":")
        if not host or not port.isdigit():
            raise UserError(f"--live {args.live!r}: expected HOST:PORT, e.g. 127.0.0.1:6000")
        try:
            live = LiveFeed(host, int(port)).start()
        except OSError as exc:
            raise UserError(f"--live {args.live}: {exc.strerror or exc}") from None
    try:
        server = ViewerServer(args.game, args.host, args.port, live=live)
    except RcgError as exc:
        raise UserError(str(exc)) from None
    except OSError as exc:
        raise UserError(f"cannot serve on {args.host}:{args.port}: {exc.strerror or exc}") from None
    what = f"following {args.live}" if live is not None else f"replaying {server.game}"
    print(f"{what} at {server.url}  (Ctrl-C to stop)", flush=True)
    if not args.no_browser:
        import webbrowser

        webbrowser.open(server.url)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
        if live is not None:
            live.stop()
    return 0
