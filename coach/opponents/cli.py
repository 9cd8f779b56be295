"""``mpades opponents recognise|formation LOG...``: opponent models from game logs.

Registered through the ``mpades.commands`` entry point
(``opponents = "coach.opponents.cli:register"``).

* ``recognise LOG... --side S --delta N [--fit-pace] [--json]``: the set
  plays the ``S`` team defends in the logs, the five standard models (the
  formation for ``return_to_formation`` learned from the same logs), and the
  posterior after each set play.  Exit 1 if the logs hold no set play.
* ``formation LOG... --side S [--json]``: the team's mean positions over
  ``play_on`` in its own frame, and each player's role in the kick-off 4-4-2.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from mpades.cli import UserError


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``opponents`` and its actions to the ``mpades`` command line."""
    p = sub.add_parser("opponents", help="opponent models from game logs: recognition, formations")
    actions = p.add_subparsers(dest="opponents_cmd", metavar="ACTION", parser_class=type(p))
    actions.required = True
    r = actions.add_parser("recognise", help="which movement model a team follows in set plays")
    r.add_argument("logs", nargs="+", help="text game logs (.rcg, .rcg.gz)")
    r.add_argument("--side", required=True, choices=("l", "r"), help="the defending team's side")
    r.add_argument("--delta", type=int, default=10, help="cycles from the kick to the observation")
    r.add_argument("--fit-pace", action="store_true",
                   help="fit each model's pace to the set plays first (maximum likelihood)")
    r.add_argument("--json", action="store_true")
    r.set_defaults(func=cmd_recognise)
    f = actions.add_parser("formation", help="a team's mean positions and roles in a 4-4-2")
    f.add_argument("logs", nargs="+")
    f.add_argument("--side", required=True, choices=("l", "r"))
    f.add_argument("--json", action="store_true")
    f.set_defaults(func=cmd_formation)


def _read(paths: list[str]) -> list:
    from domains.soccer.rcg_reader import RcgError, read_rcg

    try:
        return [read_rcg(p) for p in paths]
    except RcgError as exc:
        raise UserError(str(exc)) from None


def _formation(logs: list, side: str) -> np.ndarray:
    """Own-frame mean positions over every log's play_on shows (weighted by shows)."""
    from coach.opponents.formation import learn_formation

    try:
        forms = [learn_formation(log, side) for log in logs]
    except ValueError as exc:
        raise UserError(str(exc)) from None
    weights = np.array([f.samples for f in forms], dtype=float)
    return np.tensordot(weights / weights.sum(), np.array([f.home for f in forms]), axes=1)


def cmd_recognise(args: argparse.Namespace) -> int:
    from coach.opponents.formation import own_frame
    from coach.opponents.models import standard_models
    from coach.opponents.recognition import ModelPosterior, fit_pace
    from coach.opponents.setplay import set_plays_from_log

    if args.delta < 1:
        raise UserError(f"--delta {args.delta}: must be >= 1")
    logs = _read(args.logs)
    plays = [(path, p) for path, log in zip(args.logs, logs, strict=True)
             for p in set_plays_from_log(log, args.side, args.delta)]
    if not plays:
        print(f"no set plays defended by side {args.side} lasting {args.delta} cycles of play_on")
        return 1
    home = own_frame(_formation(logs, args.side), args.side)  # back to global coordinates
    library = standard_models(home)
    if args.fit_pace:
        only = [p for _, p in plays]
        library = [fit_pace(m, only) for m in library]
    post = ModelPosterior(library)
    rows = []
    for path, play in plays:
        post.update(play)
        rows.append({"log": path, "time": play.meta["time"], "mode": play.meta["mode"],
                     "recognised": post.recognised, "tied": list(post.tied),
                     "posterior": post.posterior})
    out = {"side": args.side, "delta": args.delta, "set_plays": len(rows),
           "paces": {m.name: m.pace for m in library}, "updates": rows,
           "recognised": post.recognised, "posterior": post.posterior}
    if args.json:
        print(json.dumps(out))
        return 0
    names = [m.name for m in library]
    print(f"side {args.side}, {len(rows)} set plays, observed {args.delta} cycles after the kick"
          + (", paces " + ", ".join(f"{m.name} {m.pace:g}" for m in library)
             if args.fit_pace else ""))
    print(f"{'time':>6} {'mode':<20} " + " ".join(f"{n:>19}" for n in names) + "  recognised")
    for row in rows:
        print(f"{row['time']:>6} {row['mode']:<20} "
              + " ".join(f"{row['posterior'][n]:>19.4f}" for n in names)
              + f"  {row['recognised']}" + ("" if len(row["tied"]) == 1 else
                                            f" (tied: {', '.join(row['tied'])})"))
    return 0



def cmd_formation(args: argparse.Namespace) -> int:
    from coach.opponents.formation import assign_roles
    from domains.soccer.teams.formation import KICK_OFF_442

    home = _formation(_read(args.logs), args.side)
    roles = assign_roles(home, np.array(KICK_OFF_442))
    if args.json:
        print(json.dumps({"side": args.side, "home": home.round(3).tolist(),
                          "role": (roles.role + 1).tolist(), "rms": roles.rms}))
        return 0
    print(f"side {args.side}: mean positions over play_on (own frame, metres) and the 4-4-2 role "
          f"each takes (role = kick-off unum; RMS distance {roles.rms:.2f} m)")
    print(f"{'unum':>4} {'x':>7} {'y':>7} {'role':>4}")
    for i, (x, y) in enumerate(home):
        print(f"{i + 1:>4} {x:>7.2f} {y:>7.2f} {roles.role[i] + 1:>4}")
    return 0
