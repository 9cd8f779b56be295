"""Traces: versioned, line-oriented JSON records of a run.

Layout of ``trace.jsonl``::

    {"mpades_trace": 1, ...header: versions, config, seed, agents...}
    [time, kind, agent, ...]          one line per event, canonical JSON
    ...
    {"footer": true, "digest": "...", "events": N, ...metrics, think..., "seal": "..."}

The digest in the footer is the SHA-256 of the event lines (each with its
newline); the seal is a SHA-256 over the header line and the rest of the
footer.  So :func:`verify_trace` tells an intact trace from one whose events,
header (config, seeds, versions) or footer were changed.  Traces are data:
they are parsed as JSON and never executed.

Event kinds and their fields after ``[time, kind, agent``:

* ``sense``  -- the sensation (JSON data)
* ``think``  -- total think ticks, the offsets of its actions, its wake-up requests
  (``time`` is the cycle's start)
* ``act``    -- the action, realized at ``time``
* ``reject`` -- the reason ``parse_action`` gave
* ``world``  -- (agent is ``null``) the world event's payload
* ``drop``   -- the send time of a sensation dropped by the ``latest`` policy
* ``lost``   -- the reason the agent was lost
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from mpades.canonical import JSONTextError, decode_json, encode
from mpades.config import MAX_TICKS
from mpades.think import CycleRecord

TRACE_VERSION = 1
TRACE_FILE = "trace.jsonl"
EVENT_KINDS = frozenset({"sense", "think", "act", "reject", "world", "drop", "lost"})


class TraceError(ValueError):
    """A trace that cannot be read; the message names the file and line."""


def _sha256(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def seal_of(header_line: str, footer: dict[str, Any]) -> str:
    """The footer's ``seal``: SHA-256 over the header line and the rest of the footer.

    The footer's ``digest`` covers the events and ``seal`` covers the footer
    (including that digest) and the header, so no byte of a trace can change
    unnoticed.
    """
    rest = {k: v for k, v in footer.items() if k != "seal"}
    return _sha256(_sha256(header_line.rstrip("\n")) + encode(rest))


class TraceWriter:
    """Writes one trace: the header now, the events through a recorder, then the footer.

    ``out`` is a binary file: the recorder writes the event lines' bytes as it
    hashed them, without encoding them again.
    """

    def __init__(self, out: IO[bytes], header: dict[str, Any]) -> None:
        self.out = out
        self.header_line = encode({"mpades_trace": TRACE_VERSION, **header})
        out.write(f"{self.header_line}\n".encode())

    def footer(self, footer: dict[str, Any]) -> None:
        """Write the sealed footer line and close the file."""
        record = {"footer": True, **footer}
        record["seal"] = seal_of(self.header_line, record)
        self.out.write(f"{encode(record)}\n".encode())
        self.out.close()


@dataclass
class TraceInfo:
    """What :func:`verify_trace` found."""

    header: dict[str, Any]
    footer: dict[str, Any] | None
    events: int
    digest: str
    header_line: str = ""

    @property
    def sealed(self) -> bool:
        """The footer's seal matches the header and the footer as found."""
        return (self.footer is not None
                and self.footer.get("seal") == seal_of(self.header_line, self.footer))

    @property
    def intact(self) -> bool:
        """The footer exists, its digest and event count match the events, and the
        seal over header and footer matches."""
        return (
            self.footer is not None
            and self.footer.get("digest") == self.digest
            and self.footer.get("events") == self.events
            and self.sealed
        )

    def problem(self) -> str | None:
        """Why the trace cannot be replayed, in a few words (``None`` if it can).

        ``incomplete: ...`` (no footer), ``corrupt: ...`` (events, header or
        footer changed) or ``failed: ...`` (an intact trace of a failed run).
        """
        if self.footer is None:
            return f"incomplete: {self.events} events and no footer"
        if self.footer.get("digest") != self.digest or self.footer.get("events") != self.events:
            return (f"corrupt: the footer says {self.footer.get('events')!r} events with digest "
                    f"{self.footer.get('digest')!r}, found {self.events} with {self.digest}")
        if not self.sealed:
            return "corrupt: the header or footer was changed after the run (seal mismatch)"
        if self.footer.get("status") == "error":
            return f"failed: the run it records failed ({self.footer.get('error')})"
        return None


def resolve_trace_path(path: str | Path) -> Path:
    """``path`` itself, or ``path/trace.jsonl`` if ``path`` is a run directory."""
    p = Path(path)
    return p / TRACE_FILE if p.is_dir() else p


def _parse(path: Path, lineno: int, raw: bytes) -> tuple[str, Any]:
    try:
        line = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise TraceError(f"trace {path} line {lineno}: not UTF-8 text "
                         f"(byte 0x{raw[exc.start]:02x} at column {exc.start + 1})") from None
    try:
        return line, decode_json(line)
    except JSONTextError as exc:
        raise TraceError(f"trace {path} line {lineno}: {exc}") from None


def iter_trace(path: str | Path) -> Iterator[tuple[int, str, Any]]:
    """Yield ``(line number, raw line, parsed)`` for the header, events and footer.

    Raises :class:`TraceError` at the first line that is not a valid record.
    """
    p = resolve_trace_path(path)
    try:
        f = p.open("rb")
    except OSError as exc:
        raise TraceError(f"trace {p}: cannot read: {exc.strerror}") from None
    with f:
        try:
            first_raw = f.readline()
        except OSError as exc:
            raise TraceError(f"trace {p}: cannot read: {exc.strerror}") from None
        if not first_raw:
            raise TraceError(f"trace {p} line 1: empty file, no header")
        first, header = _parse(p, 1, first_raw)
        if not isinstance(header, dict) or "mpades_trace" not in header:
            raise TraceError(f"trace {p} line 1: not an mpades trace header")
        if header["mpades_trace"] != TRACE_VERSION:
            raise TraceError(
                f"trace {p} line 1: trace version {header['mpades_trace']!r} "
                f"is not supported (this mpades reads version {TRACE_VERSION})"
            )
        yield 1, first, header
        footer_seen = False
        for lineno, raw in enumerate(f, start=2):
            if footer_seen:
                raise TraceError(f"trace {p} line {lineno}: data after the footer")
            line, rec = _parse(p, lineno, raw)
            if isinstance(rec, dict) and rec.get("footer") is True:
                footer_seen = True
            elif not (
                isinstance(rec, list)
                and len(rec) >= 4
                and type(rec[0]) is int
                and rec[1] in EVENT_KINDS
            ):
                raise TraceError(f"trace {p} line {lineno}: not an event record")
            yield lineno, line, rec


def verify_trace(path: str | Path) -> TraceInfo:
    """Rehash a trace's events, header and footer and compare with the footer."""
    h = hashlib.sha256()
    header: dict[str, Any] = {}
    header_line = ""
    footer = None
    n = 0
    for lineno, line, rec in iter_trace(path):
        if lineno == 1:
            header, header_line = rec, line
        elif isinstance(rec, dict):
            footer = rec
        else:
            n += 1
            h.update(line.encode() if line.endswith("\n") else (line + "\n").encode())
    return TraceInfo(header, footer, n, h.hexdigest(), header_line)


def _cycle_record(rec: list[Any]) -> tuple[str, CycleRecord] | None:
    """A ``think`` event's agent and cycle, or ``None`` if its values are impossible."""
    if len(rec) != 6:
        return None
    t, _, agent, total, offsets, wakes = rec
    if not (isinstance(agent, str) and type(total) is int and isinstance(offsets, list)
            and isinstance(wakes, list) and t >= 0 and 0 <= total <= MAX_TICKS):
        return None
    last = 0
    for o in offsets:
        if type(o) is not int or not last <= o <= total:
            return None  # offsets run forward within the cycle
        last = o
    if not all(type(w) is int and w >= t for w in wakes):
        return None
    return agent, CycleRecord(total, tuple(offsets))


def read_think_records(path: str | Path) -> dict[str, list[CycleRecord]]:
    """Each agent's recorded think cycles, in order: what ``replay`` mode plays back.

    The trace must verify first (events, header and footer, see
    :func:`verify_trace`), and every think record must hold possible values
    (ticks >= 0, offsets in order within the cycle); else :class:`TraceError`.
    """
    p = resolve_trace_path(path)
    info = verify_trace(p)
    problem = info.problem()
    if problem is not None:
        raise TraceError(f"trace {p}: {problem}; replay needs a verified trace")
    out: dict[str, list[CycleRecord]] = {}
    for lineno, _, rec in iter_trace(p):
        if isinstance(rec, list) and rec[1] == "think":
            found = _cycle_record(rec)
            if found is None:
                raise TraceError(f"trace {p} line {lineno}: impossible think record {rec!r:.80}")
            out.setdefault(found[0], []).append(found[1])
    return out
