"""The agent-host wire protocol: length-prefixed JSON messages over pipes.

Each message is a 4-byte big-endian unsigned length followed by that many
bytes of UTF-8 JSON (an object with a ``type`` field).  See
``docs/protocol.md`` for the full description; this module is the reference
implementation of the framing and of message validation.
"""

from __future__ import annotations

import json
import struct
from typing import Any

PROTOCOL_VERSION = 1
HEADER = struct.Struct(">I")
DEFAULT_MAX_MESSAGE = 1 << 20  # bytes

# Fields every message of a type must carry (engine -> agent, agent -> engine).
REQUIRED: dict[str, tuple[str, ...]] = {
    "init": ("protocol", "agents"),
    "think": ("agent", "cycle", "time", "sent", "woken", "sensation"),
    "shutdown": (),
    "ready": ("protocol", "agents"),
    "done": ("agent", "cycle", "actions", "wakes", "cpu_ns", "spent"),
    "error": ("agent", "cycle", "message"),
}


class ProtocolError(ValueError):
    """A message that breaks the protocol (bad frame, bad JSON, missing fields)."""


def encode_message(msg: dict[str, Any]) -> bytes:
    """One framed message."""
    body = json.dumps(msg, separators=(",", ":")).encode()
    return HEADER.pack(len(body)) + body


#: Bounds on what an agent may send: nesting of JSON data, and the int fields.
MAX_DEPTH = 64
MAX_CPU_NS = 10**15       # about 11.6 days of CPU in one think cycle
MAX_TICK_FIELD = 10**12   # ticks (spent, wakes) and cycle numbers


def nests_deeper(data: Any, limit: int) -> bool:
    """Whether dicts and lists nest more than ``limit`` levels in ``data``.

    Iterative, so any depth is measured without recursion; it stops at the
    first branch past the limit.  (Run configs and studies use it too.)
    """
    stack = [(data, 1)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, dict):
            children: Any = item.values()
        elif isinstance(item, list | tuple):
            children = item
        else:
            continue
        if depth > limit:
            return True
        stack.extend((c, depth + 1) for c in children)
    return False


def decode_body(body: bytes) -> dict[str, Any]:
    """Parse and validate a message body; raises :class:`ProtocolError`."""
    try:
        msg = json.loads(body)
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ProtocolError(f"message is not JSON: {exc}") from None
    except RecursionError:
        raise ProtocolError(f"message nests deeper than {MAX_DEPTH} levels") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise ProtocolError(f"message is not JSON data: {exc}") from None
    if not isinstance(msg, dict):
        raise ProtocolError(f"message is not a JSON object: {type(msg).__name__}")
    kind = msg.get("type")
    if kind not in REQUIRED:
        raise ProtocolError(f"unknown message type {kind!r}")
    missing = [f for f in REQUIRED[kind] if f not in msg]
    if missing:
        raise ProtocolError(f"{kind} message lacks {', '.join(missing)}")
    return msg


class FrameReader:
    """Accumulates bytes and yields complete message bodies."""

    def __init__(self, max_message: int = DEFAULT_MAX_MESSAGE) -> None:
        self.buffer = bytearray()
        self.max_message = max_message

    def feed(self, data: bytes) -> list[bytes]:
        """Add ``data``; return the bodies now complete. Raises :class:`ProtocolError`."""
        buf = self.buffer
        buf += data
        out = []
        while len(buf) >= HEADER.size:
            (n,) = HEADER.unpack_from(buf)
            if n > self.max_message:
                raise ProtocolError(
                    f"message of {n} bytes exceeds the limit of {self.max_message} bytes"
                )
            if len(buf) < HEADER.size + n:
                break
            out.append(bytes(buf[HEADER.size:HEADER.size + n]))
            del buf[:HEADER.size + n]
        return out


def _bounded_int(value: Any, high: int) -> bool:
    return type(value) is int and 0 <= value <= high


def validate_reply(msg: dict[str, Any]) -> None:
    """Check the field types of a message from an agent (``ready``, ``done``, ``error``).

    ``decode_body`` has checked the type and that the fields are present; this
    checks what they hold, so nothing an agent sends can break the engine.
    Raises :class:`ProtocolError`.
    """
    kind = msg["type"]
    if nests_deeper(msg, MAX_DEPTH):
        raise ProtocolError(f"{kind} message nests deeper than {MAX_DEPTH} levels")
    if kind == "ready":
        if not isinstance(msg["agents"], list):
            raise ProtocolError("ready.agents must be a list of agent names")
        return
    if kind not in ("done", "error"):
        return
    if not isinstance(msg["agent"], str):
        raise ProtocolError(f"{kind}.agent must be an agent name (a string)")
    if not _bounded_int(msg["cycle"], MAX_TICK_FIELD):
        raise ProtocolError(f"{kind}.cycle must be an int cycle number")
    if kind == "error" and not isinstance(msg["message"], str):
        raise ProtocolError("error.message must be a string")


def validate_done(msg: dict[str, Any]) -> list[tuple[int, int, Any]]:
    """The actions of a ``done`` message as ``(cpu_ns, spent, raw)``; raises on bad shapes."""
    acts = msg["actions"]
    if not isinstance(acts, list):
        raise ProtocolError("done.actions must be a list")
    out = []
    for a in acts:
        if not (isinstance(a, list) and len(a) == 3 and _bounded_int(a[0], MAX_CPU_NS)
                and _bounded_int(a[1], MAX_TICK_FIELD)):
            raise ProtocolError(f"done.actions entries must be [cpu_ns, spent, action], got {a!r}")
        out.append((a[0], a[1], a[2]))
    wakes = msg["wakes"]
    if not (isinstance(wakes, list) and all(_bounded_int(w, MAX_TICK_FIELD) for w in wakes)):
        raise ProtocolError("done.wakes must be a list of int ticks")
    if not (_bounded_int(msg["cpu_ns"], MAX_CPU_NS) and _bounded_int(msg["spent"], MAX_TICK_FIELD)):
        raise ProtocolError(f"done.cpu_ns (<= {MAX_CPU_NS}) and done.spent (<= {MAX_TICK_FIELD}) "
                            "must be non-negative ints")
    metrics = msg.get("metrics")
    if metrics is not None and not (isinstance(metrics, dict)
                                    and all(isinstance(k, str) and k for k in metrics)):
        raise ProtocolError("done.metrics must be an object of named metrics")
    return out
