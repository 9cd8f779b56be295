#!/usr/bin/env python3
"""A RoboCup 2D soccer player speaking the rcssserver protocol (version 19), standard library only.

Written from the protocol's description alone (``rcssserver19.md`` §2), not
from mpades, so it tests a server the way an existing team would: it should
play against the reference server as well as against ``mpades soccer serve``.

What it does:

* connects with ``(init TEAM (version 19)[ (goalie)])`` to the init port and
  from then on talks to the port the server replies from (a new one per client);
* announces ``(clang (ver 7 8))`` so that the online coach's freeform messages
  reach it, and asks for ``(change_view narrow)`` (a ``see`` every cycle);
* parses ``see``, ``sense_body`` and ``hear`` (the referee, the online coach,
  teammates) minimally: :func:`parse_see`, :func:`parse_sense_body`,
  :func:`parse_hear`;
* moves to a formation spot before kick-off and after goals, otherwise chases
  the ball: turns to it, dashes, kicks it towards the opponents' goal;
* in synch mode answers every ``(think)`` with its commands and ``(done)``;
  without ``(think)`` it acts on each ``sense_body`` (the real-time server);
* ends at ``time_over`` (or after ``--cycles``, or when the server is silent
  for ``--timeout`` s), sends ``(bye)`` and prints one JSON line: what it
  received, what it sent, what the coach said.

``--compression N`` sends ``(compression N)`` after the init; from the
server's ``(ok compression N)`` on (which comes plain) every datagram both ways
is a zlib stream of its own (deflated at level N, sync-flushed; the text and
its NUL), as the reference server's ``gzstreambuf`` and rcssclient do.

``--burn-ms MS`` burns that much CPU before an answer (a slow thinker), on
every answer or with ``--burn-every N`` on every N-th; ``--tag`` adds
``(say "bT")`` (burned) or ``(say "aT")`` to the answer to the ``sense_body``
of time T, so the server's text log shows in which cycle each answer arrived.

Usage::

    python3 examples/rcss_client.py --team NAME [--host 127.0.0.1] [--port 6000]
        [--goalie] [--version 19] [--cycles N] [--timeout S]
        [--burn-ms MS [--burn-every N]] [--tag] [--compression N]
"""

from __future__ import annotations

import argparse
import json
import socket
import sys
import time
import zlib
from collections import Counter

BUFFER = 8192
KICKABLE_SLACK = 0.05  # see distances are rounded to 0.1 m
#: own-half spots (the server mirrors them for the right side), by unum
FORMATION = [(-50, 0), (-35, -20), (-35, -7), (-35, 7), (-35, 20), (-20, -25), (-20, -8),
             (-20, 8), (-20, 25), (-5, -10), (-5, 10)]
REPOSITION_MODES = ("before_kick_off", "goal_l", "goal_r")


# ---- parsing ---------------------------------------------------------------------------------

class Quoted(str):
    """A string that was quoted in the message (equal to the plain string)."""


def parse_sexp(text: str) -> list:
    """Parse one S-expression into nested lists of atoms: numbers become ``int``/``float``,
    quoted strings lose their quotes (as :class:`Quoted`), everything else stays a ``str``."""
    stack: list[list] = [[]]
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == "(":
            stack.append([])
            i += 1
        elif c == ")":
            if len(stack) == 1:
                raise ValueError(f"unbalanced ')' at {i}")
            done = stack.pop()
            stack[-1].append(done)
            i += 1
        elif c.isspace() or c == "\0":
            i += 1
        elif c == '"':
            j = text.find('"', i + 1)
            if j < 0:
                raise ValueError(f"unterminated string at {i}")
            stack[-1].append(Quoted(text[i + 1:j]))
            i = j + 1
        else:
            j = i
            while j < n and not text[j].isspace() and text[j] not in '()"\0':
                j += 1
            stack[-1].append(_atom(text[i:j]))
            i = j
    if len(stack) != 1 or len(stack[0]) != 1 or not isinstance(stack[0][0], list):
        raise ValueError("not one parenthesised expression")
    return stack[0][0]


def _atom(word: str) -> int | float | str:
    try:
        return int(word)
    except ValueError:
        pass
    try:
        return float(word)
    except ValueError:
        return word


def parse_see(msg: list) -> dict:
    """``(see T (NAME values...) ...)`` as ``{"time": T, "objects": [...]}``; each object has
    ``name`` (e.g. ``"f c t"``, ``"b"``, ``"p HELIOS 3 goalie"``), ``kind`` (its first word:
    f g b p l, or F G B P behind), ``dir`` and where given ``dist``, ``dist_chg``, ``dir_chg``,
    ``body``, ``head``, ``point_dir`` and ``flag`` (``t`` tackling, ``k`` kicking)."""
    objects = []
    for item in msg[2:]:
        name, values = item[0], item[1:]
        flag = values.pop() if values and values[-1] in ("t", "k") else None
        nums = [float(v) for v in values]
        obj: dict = {"name": " ".join(str(w) for w in name), "kind": str(name[0])}
        if len(nums) == 1:
            obj["dir"] = nums[0]
        elif nums:
            obj["dist"], obj["dir"] = nums[0], nums[1]
            rest = nums[2:]
            if len(rest) % 2 == 1:  # an odd count ends with the pointing direction
                obj["point_dir"] = rest.pop()
            if len(rest) >= 2:
                obj["dist_chg"], obj["dir_chg"] = rest[0], rest[1]
            if len(rest) >= 4:
                obj["body"], obj["head"] = rest[2], rest[3]
        if flag:
            obj["flag"] = flag
        objects.append(obj)
    return {"time": msg[1], "objects": objects}


def parse_sense_body(msg: list) -> dict:
    """``(sense_body T (NAME v...) ...)`` as a dict: one value stays a scalar, several a list,
    nested groups (``arm``, ``focus``, ``tackle``, ``foul``) a dict of their own."""

    def fields(items: list) -> dict:
        out: dict = {}
        for it in items:
            if not isinstance(it, list) or not it:
                continue
            key, vals = str(it[0]), it[1:]
            if vals and all(isinstance(v, list) for v in vals):
                out[key] = fields(vals)
            else:
                out[key] = vals[0] if len(vals) == 1 else vals
        return out

    return {"time": msg[1], **fields(msg[2:])}


def parse_hear(msg: list) -> dict:
    """``(hear T ...)`` as ``{"time", "sender", "message"}`` (plus ``dir`` and ``unum`` from a
    player): sender is ``referee``, ``self``, ``coach`` (the trainer), ``online_coach_left`` /
    ``online_coach_right`` (message: the CLang text, e.g. ``(freeform "go")``), ``our`` or
    ``opp``."""
    t, rest = msg[1], msg[2:]
    out: dict = {"time": t}
    if rest and isinstance(rest[0], int | float):  # (hear T DIR our UNUM "MSG") / (... opp "MSG")
        out["dir"] = rest[0]
        rest = rest[1:]
    sender = str(rest[0]) if rest else ""
    out["sender"] = sender
    rest = rest[1:]
    if sender == "our" and rest and isinstance(rest[0], int):
        out["unum"] = rest[0]
        rest = rest[1:]
    if rest:
        out["message"] = rest[0] if not isinstance(rest[0], list) else unparse(rest[0])
    return out


def unparse(expr: list | int | float | str) -> str:
    """An S-expression back to text, quoted strings quoted again."""
    if isinstance(expr, list):
        return "(" + " ".join(unparse(e) for e in expr) + ")"
    return f'"{expr}"' if isinstance(expr, Quoted) else str(expr)


# ---- the player ------------------------------------------------------------------------------

class Player:
    """One client: socket, what it knows, what it decides."""

    def __init__(self, host: str, port: int, team: str, *, goalie: bool = False,
                 version: float = 19, burn_ms: float = 0.0, burn_every: int = 1,
                 tag: bool = False, compression: int | None = None) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.server = (host, port)
        self.team, self.goalie, self.version = team, goalie, version
        self.burn_ms, self.burn_every, self.tag = burn_ms, max(1, burn_every), tag
        self.compression = compression  # the level to ask for, if any
        self.level = -1  # the level the server acknowledged (-1: plain)
        self.inflated = 0  # datagrams received deflated
        self.side = ""
        self.unum = 0
        self.play_mode = ""
        self.type_id = 0
        self.kickable = {0: 0.3 + 0.085 + 0.7}  # player_size + ball_size + kickable_margin
        self.see: dict | None = None
        self.body: dict | None = None
        self.synch = False
        self.acted_for = -1  # sense_body time of the last answer
        self.moved_in = ""  # the play mode in which we last moved
        self.answers = 0
        self.burned = 0
        self.received: Counter = Counter()
        self.sent: Counter = Counter()
        self.errors: list[str] = []
        self.coach: list[str] = []
        self.last_time = -1
        self.over = False

    # -- sending
    def send(self, text: str) -> None:
        # as librcsc sends: the text and its terminating NUL (deflated once acknowledged)
        data = text.encode("ascii") + b"\0"
        if self.level >= 0:
            z = zlib.compressobj(self.level)
            data = z.compress(data) + z.flush(zlib.Z_SYNC_FLUSH)
        self.sock.sendto(data, self.server)
        self.sent[text[1:].split(" ", 1)[0].rstrip(")")] += 1

    def connect(self, timeout: float) -> None:
        """Send ``(init ...)`` and wait for ``(init SIDE UNUM PLAYMODE)``, adopting the port
        the reply came from; raises ``ConnectionError`` with the server's refusal."""
        init = f"(init {self.team} (version {self.version:g})" + (" (goalie))" if self.goalie
                                                                     else ")")
        self.sock.settimeout(timeout)
        self.send(init)
        while True:
            try:
                data, addr = self.sock.recvfrom(BUFFER)
            except TimeoutError:
                raise ConnectionError(f"no reply from {self.server[0]}:{self.server[1]} "
                                      f"within {timeout:g} s") from None
            text = data.split(b"\0", 1)[0].decode("latin-1")
            if text.startswith("(error"):
                raise ConnectionError(f"the server refused {init}: {text}")
            if text.startswith("(init "):
                msg = parse_sexp(text)
                self.side, self.unum, self.play_mode = str(msg[1]), int(msg[2]), str(msg[3])
                self.server = addr  # the client's own port on the server
                self.received["init"] += 1
                break
        self.send("(clang (ver 7 8))")
        self.send("(change_view narrow)")
        if self.compression is not None:
            self.send(f"(compression {self.compression})")

    def read(self, data: bytes) -> str | None:
        """A datagram's text: inflated on its own while compressing, up to the NUL."""
        if self.level >= 0:
            try:
                data = zlib.decompressobj().decompress(data)
            except zlib.error as exc:
                self.errors.append(f"does not inflate: {exc}")
                return None
            self.inflated += 1
        return data.split(b"\0", 1)[0].decode("latin-1")

    # -- receiving
    def handle(self, text: str) -> None:
        try:
            msg = parse_sexp(text)
        except ValueError as exc:
            self.errors.append(f"unparsable: {exc}: {text[:60]}")
            return
        head = str(msg[0]) if msg else ""
        self.received[head] += 1
        if head == "see":
            self.see = parse_see(msg)
        elif head == "sense_body":
            self.on_sense_body(parse_sense_body(msg))
        elif head == "hear":
            self.on_hear(parse_hear(msg))
        elif head == "think":
            self.synch = True
            self.act()
            self.send("(done)")
        elif head == "player_type":
            fields = {str(f[0]): f[1] for f in msg[1:]}
            self.kickable[int(fields["id"])] = (fields["player_size"] + 0.085
                                                + fields["kickable_margin"])
        elif head == "change_player_type" and len(msg) == 3 and msg[1] == self.unum:
            self.type_id = int(msg[2])
        elif head == "ok" and len(msg) == 3 and msg[1] == "compression":
            self.level = int(msg[2])  # what follows is deflated (or plain again if < 0)
        elif head in ("error", "warning"):
            self.errors.append(text)

    def on_sense_body(self, body: dict) -> None:
        self.body = body
        self.last_time = body["time"]
        self.acted_for = -1  # a new sensation (the time repeats before kick-off)
        if not self.synch:
            self.act()

    def on_hear(self, heard: dict) -> None:
        sender = heard["sender"]
        if sender == "referee":
            mode = str(heard.get("message", ""))
            self.play_mode = "goal_" + mode[5] if mode.startswith("goal_") else mode
            if mode == "time_over":
                self.over = True
        elif sender.startswith("online_coach") or sender == "coach":
            self.coach.append(str(heard.get("message", "")))

    # -- deciding
    def act(self) -> None:
        if self.body is None or self.acted_for == self.body["time"]:
            return  # this sensation has been answered
        self.acted_for = self.body["time"]
        burn = self.burn_ms > 0 and self.answers % self.burn_every == 0
        if burn:
            end = time.process_time() + self.burn_ms / 1000
            while time.process_time() < end:
                pass
            self.burned += 1
        self.answers += 1
        self.send(self.decide())
        if self.tag:
            self.send(f'(say "{"b" if burn else "a"}{self.body["time"]}")')

    def decide(self) -> str:
        """One body command for the current play mode and the latest ``see``."""
        if self.play_mode in REPOSITION_MODES and self.moved_in != self.play_mode:
            self.moved_in = self.play_mode
            x, y = FORMATION[(self.unum - 1) % len(FORMATION)]
            return f"(move {x} {y})"
        if self.play_mode != "play_on" and not self.play_mode.startswith(
                ("kick_off", "kick_in", "free_kick", "corner_kick", "goal_kick")):
            return "(turn 0)"
        objects = {o["name"]: o for o in (self.see or {}).get("objects", [])}
        ball = objects.get("b")
        if ball is None or "dist" not in ball:
            return "(turn 60)"
        if ball["dist"] <= self.kickable.get(self.type_id, 1.085) - KICKABLE_SLACK:
            goal = objects.get("g r" if self.side == "l" else "g l")
            own = objects.get("g l" if self.side == "l" else "g r")
            if goal is not None:
                return f"(kick 100 {goal['dir']:g})"
            return f"(kick 60 {own['dir'] + 180:g})" if own is not None else "(kick 40 0)"
        if abs(ball["dir"]) > 10:
            return f"(turn {ball['dir']:g})"
        return "(dash 80)"

    # -- running
    def run(self, cycles: int | None, timeout: float) -> None:
        self.sock.settimeout(timeout)
        while not self.over and (cycles is None or self.last_time < cycles):
            try:
                data, addr = self.sock.recvfrom(BUFFER)
            except TimeoutError:
                self.errors.append(f"server silent for {timeout:g} s")
                break
            if addr != self.server:
                continue  # not from our port on the server
            text = self.read(data)
            if text is not None:
                self.handle(text)
        self.send("(bye)")

    def summary(self) -> dict:
        return {
            "team": self.team, "side": self.side, "unum": self.unum, "last_time": self.last_time,
            "synch": self.synch, "received": dict(self.received), "sent": dict(self.sent),
            "coach": self.coach[:20], "coach_heard": len(self.coach),
            "answers": self.answers, "burned": self.burned,
            "compression": self.level, "inflated": self.inflated,
            "errors": self.errors[:20], "error_count": len(self.errors),
        }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=6000)
    ap.add_argument("--team", required=True)
    ap.add_argument("--goalie", action="store_true")
    ap.add_argument("--version", type=float, default=19)
    ap.add_argument("--cycles", type=int, help="leave after this cycle (default: at time_over)")
    ap.add_argument("--timeout", type=float, default=10.0,
                    help="seconds of silence from the server before giving up")
    ap.add_argument("--burn-ms", type=float, default=0.0,
                    help="CPU milliseconds to burn before an answer")
    ap.add_argument("--burn-every", type=int, default=1, metavar="N",
                    help="burn before every N-th answer only (default 1: every answer)")
    ap.add_argument("--tag", action="store_true",
                    help='add (say "bT") (burned) or (say "aT") to the answer to the '
                    "sense_body of time T")
    ap.add_argument("--compression", type=int, metavar="N",
                    help="ask for (compression N): deflate both ways from the server's ok")
    args = ap.parse_args(argv)
    player = Player(args.host, args.port, args.team, goalie=args.goalie, version=args.version,
                    burn_ms=args.burn_ms, burn_every=args.burn_every, tag=args.tag,
                    compression=args.compression)
    try:
        player.connect(args.timeout)
    except (ConnectionError, OSError) as exc:
        print(f"rcss_client: {exc}", file=sys.stderr)
        return 1
    try:
        player.run(args.cycles, args.timeout)
    except OSError as exc:  # e.g. the server's port closed (ICMP unreachable)
        player.errors.append(f"socket: {exc}")
    print(json.dumps(player.summary()), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
