"""Canonical encoding of events, and the recorder that digests and traces them.

Every event the engine processes becomes one line of compact JSON,
``[time, kind, agent, ...data]``, with object keys sorted.  The run's digest
is the SHA-256 of those lines, each ending in ``\\n`` -- exactly the bytes of
the event section of a trace -- so a trace can be verified by rehashing it.
:func:`decode_json` reads JSON text back (a trace line, a run summary), its every
refusal one line.
"""

from __future__ import annotations

import hashlib
import json
from typing import IO, Any

import numpy as np


class NotJSONError(TypeError):
    """Data crossing a boundary (sensation, action, metric, snapshot, trace) is not JSON data.

    ``str()`` is one line naming the call, where in the value, and the type.
    """


#: JSON data: these atoms, lists (tuples are written as lists) and dicts with str keys.
#: numpy scalars and arrays are converted exactly (``.item()``, ``.tolist()``).
JSON_ATOMS = frozenset({str, int, float, bool, type(None)})

_HINT = ("JSON data is dict (str keys), list, str, int, float, bool or None; "
         "numpy scalars and arrays are converted")


def _path(path: tuple[Any, ...]) -> str:
    return "".join(f"[{p!r}]" for p in path) or "the value"


def _refuse(what: str, path: tuple[Any, ...], problem: str) -> NotJSONError:
    where = f" at {_path(path)}" if path else ""
    head = f"{what}: " if what else ""
    return NotJSONError(f"{head}{problem}{where} is not JSON data ({_HINT})")


def to_json(value: Any, what: str = "", _path_: tuple[Any, ...] = ()) -> Any:
    """``value`` as plain JSON data, or :class:`NotJSONError` naming ``what`` and the type.

    The one rule for everything that crosses a boundary, identical for every
    host: numpy scalars become ``int``/``float``/``bool`` and arrays nested
    lists (exactly, via ``.item()`` / ``.tolist()``); tuples become lists;
    anything else that is not JSON data (sets, objects, non-str dict keys)
    is refused.  Plain data is returned as is, without copying atoms.
    """
    t = type(value)
    if t in JSON_ATOMS:
        return value
    if t is dict:
        out = {}
        for k, x in value.items():
            if type(k) is not str:
                raise _refuse(what, _path_, f"dict key {k!r} ({type(k).__name__})")
            out[k] = x if type(x) in JSON_ATOMS else to_json(x, what, (*_path_, k))
        return out
    if t is list or t is tuple:
        return [x if type(x) in JSON_ATOMS else to_json(x, what, (*_path_, i))
                for i, x in enumerate(value)]
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "biuf":
            return value.tolist()
        return to_json(value.tolist(), what, _path_)
    if isinstance(value, (np.bool_, np.integer, np.floating)):
        return value.item()
    if isinstance(value, str):  # str subclasses (enum.StrEnum) as their text
        return str(value)
    raise _refuse(what, _path_, f"{type(value).__module__}.{type(value).__qualname__}"
                  if type(value).__module__ != "builtins" else type(value).__name__)


def _default(obj: Any) -> Any:
    if isinstance(obj, (np.bool_, np.integer, np.floating)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return to_json(obj)
    raise _refuse("", (), type(obj).__name__)


_ENCODER = json.JSONEncoder(sort_keys=True, separators=(",", ":"), default=_default)
_encode_any = _ENCODER.encode
_encode_str = json.encoder.encode_basestring_ascii  # what the encoder itself uses for str


def encode(obj: Any) -> str:
    """Canonical compact JSON of ``obj`` (sorted keys; numpy converted as :func:`to_json` does).

    Raises :class:`NotJSONError` for anything else that is not JSON data.
    """
    t = type(obj)
    if t is int:  # the common small payloads, without building an encoder
        return int.__repr__(obj)
    if t is str:
        return _encode_str(obj)
    return _encode_any(obj)


class JSONTextError(ValueError):
    """Text that is not JSON.  ``str()`` is one line, ``not JSON: WHY`` or ``JSON nested too
    deeply``; ``line`` is the line of a syntax error (else None), ``nested`` whether the text
    was nested too deeply to read."""

    def __init__(self, message: str, line: int | None = None, nested: bool = False) -> None:
        super().__init__(message)
        self.line = line
        self.nested = nested


def decode_json(text: str) -> Any:
    """The value of JSON ``text`` (``json.loads``); raises :class:`JSONTextError` for a syntax
    error, nesting too deep for the parser, or a value it refuses (an integer of more than
    4300 digits)."""
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise JSONTextError(f"not JSON: {exc.msg}", line=exc.lineno) from None
    except RecursionError:
        raise JSONTextError("JSON nested too deeply", nested=True) from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise JSONTextError(f"not JSON: {exc}") from None


class Recorder:
    """Collects canonical event lines into a SHA-256 digest and, optionally, a trace.

    ``buffer`` holds the lines not yet hashed, each ending in ``\\n``; the engine
    appends to it directly.  Lines are flushed in chunks: hashing one large
    string is far cheaper than hashing many small ones (and joining lines that
    already end in a newline cheaper than joining with one), and the digest is
    the same.  The trace, if any, is written the bytes that were hashed.
    """

    __slots__ = ("buffer", "_hash", "_out", "_chunk")

    def __init__(self, out: IO[bytes] | None = None, chunk: int = 4096) -> None:
        self.buffer: list[str] = []
        self._hash = hashlib.sha256()
        self._out = out
        self._chunk = chunk

    def add(self, line: str) -> None:
        """Record one event line (without its newline)."""
        buf = self.buffer
        buf.append(line + "\n")
        if len(buf) >= self._chunk:
            self.flush()

    def attach(self, out: IO[bytes]) -> None:
        """Also write every line to ``out`` (binary) from now on (before any line is
        recorded)."""
        self._out = out

    def maybe_flush(self) -> None:
        """Flush if the buffer is full (for callers that append to ``buffer`` directly)."""
        if len(self.buffer) >= self._chunk:
            self.flush()

    def flush(self) -> None:
        """Hash (and write) the buffered lines."""
        buf = self.buffer
        if not buf:
            return
        data = "".join(buf).encode()
        buf.clear()
        self._hash.update(data)
        if self._out is not None:
            self._out.write(data)

    def hexdigest(self) -> str:
        """The digest of all lines recorded so far."""
        self.flush()
        return self._hash.hexdigest()
