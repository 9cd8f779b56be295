"""``mpades stn minimal FILE.json [--json] [--method M]``: the minimal network of an STN.

Registered through the ``mpades.commands`` entry point (``stn = "coach.stn.cli:register"``).
Exit code 0 if the network is consistent, 1 if it is not, 2 for a malformed file.
The file format and the JSON output are described in :mod:`coach.stn.jsonio`.
"""

from __future__ import annotations

import argparse
import json

from mpades.cli import UserError


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``stn`` and its actions to the ``mpades`` command line."""
    from coach.stn.apsp import DEFAULT_METHOD, METHODS

    p = sub.add_parser("stn", help="Simple Temporal Networks: consistency and minimal networks")
    actions = p.add_subparsers(dest="stn_cmd", metavar="ACTION", parser_class=type(p))
    actions.required = True
    a = actions.add_parser("minimal", help="the minimal network (all-pairs distances) or a conflict")
    a.add_argument("file", help='JSON: {"points": [names], "constraints": [[i, j, lo, hi], ...]}')
    a.add_argument("--json", action="store_true", help="print JSON (null distance: unbounded)")
    a.add_argument("--method", choices=METHODS, default=DEFAULT_METHOD,
                   help=f"all-pairs shortest paths algorithm (default {DEFAULT_METHOD})")
    a.set_defaults(func=cmd_minimal)


def cmd_minimal(args: argparse.Namespace) -> int:
    from coach.stn.apsp import Inconsistent, minimal_network
    from coach.stn.jsonio import STNFileError, conflict_json, distance_json, read_stn

    try:
        stn = read_stn(args.file)
    except STNFileError as exc:
        raise UserError(str(exc)) from None
    try:
        d = minimal_network(stn, method=args.method)
    except Inconsistent as exc:
        out = conflict_json(stn, exc.conflict)
        print(json.dumps(out) if args.json else _conflict_text(stn, out))
        return 1
    out = distance_json(stn, d)
    print(json.dumps(out) if args.json else _distance_text(out))
    return 0


def _cell(x: int | float | None) -> str:
    return "inf" if x is None else f"{x:g}"


def _distance_text(out: dict) -> str:
    names, rows = out["points"], out["distance"]
    cells = [[_cell(x) for x in row] for row in rows]
    width = max([len(s) for s in names] + [len(c) for row in cells for c in row] + [1])
    lines = [f"consistent: {len(names)} points; row i, column j: the tightest bound on Xj - Xi",
             " " * width + " " + " ".join(s.rjust(width) for s in names)]
    lines += [name.rjust(width) + " " + " ".join(c.rjust(width) for c in row)
              for name, row in zip(names, cells, strict=True)]
    return "\n".join(lines)


def _conflict_text(stn, out: dict) -> str:
    names = out["points"]
    lines = [f"inconsistent: these constraints form a negative cycle (total {_cell(out['weight'])}):"]
    for e in out["conflict"]:
        c = stn.constraints[e["constraint"]]
        lo, hi = ("-inf" if c.lo == -float("inf") else f"{c.lo:g}",
                  "inf" if c.hi == float("inf") else f"{c.hi:g}")
        lines.append(f"  constraints[{e['constraint']}] {lo} <= {names[c.j]} - {names[c.i]} <= {hi}"
                     f"  ({e['bound']} bound: {names[e['to']]} - {names[e['from']]} <= "
                     f"{_cell(e['weight'])})")
    return "\n".join(lines)
