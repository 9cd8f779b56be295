"""C ``sscanf`` as glibc runs it, for the server's ``sscanf``-parsed messages.

The coach, trainer and init-port parsers of the reference server are
``sscanf`` calls (``coach.cpp``, ``stadium.cpp``); reading them with the same
format strings keeps their quirks: whitespace in the format matches any
whitespace or none, ``%d`` and ``%lf`` skip leading whitespace, ``%s`` reads up
to whitespace, ``%N[...]`` does not skip whitespace and reads a scanset
(``+-_`` is the *range* ``'+'..'_'``), trailing text is ignored, and the
result counts the conversions made before the first mismatch (``-1`` when the
text ran out before the first one).
"""

from __future__ import annotations

import re
from functools import lru_cache

_SPACE = " \t\n\r\f\v"
_INT = re.compile(r"[+-]?[0-9]+")
_FLOAT = re.compile(
    r"[+-]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|inf(?:inity)?|nan)", re.IGNORECASE
)
_DIRECTIVE = re.compile(r"%(\d*)(lf|d|s|n|\[\^?\]?[^\]]*\])")


def _scanset(spec: str) -> tuple[frozenset[str], bool]:
    """Characters of a ``[...]`` scanset (glibc rules) and whether it is negated."""
    body = spec[1:-1]
    negate = body.startswith("^")
    if negate:
        body = body[1:]
    chars: set[str] = set()
    i = 0
    while i < len(body):
        if 0 < i < len(body) - 1 and body[i] == "-":
            lo, hi = body[i - 1], body[i + 1]
            chars.update(chr(c) for c in range(ord(lo), ord(hi) + 1))
            i += 2
            continue
        chars.add(body[i])
        i += 1
    return frozenset(chars), negate


@lru_cache(maxsize=64)
def _compile(fmt: str) -> tuple[tuple, ...]:
    steps: list[tuple] = []
    i = 0
    while i < len(fmt):
        c = fmt[i]
        if c in _SPACE:
            steps.append(("space",))
            while i < len(fmt) and fmt[i] in _SPACE:
                i += 1
            continue
        if c == "%":
            m = _DIRECTIVE.match(fmt, i)
            if m is None:
                raise ValueError(f"scanf: unsupported directive in {fmt!r} at {i}")
            width = int(m.group(1)) if m.group(1) else None
            kind = m.group(2)
            if kind.startswith("["):
                steps.append(("set", width, *_scanset(kind)))
            else:
                steps.append((kind, width))
            i = m.end()
            continue
        steps.append(("lit", c))
        i += 1
    return tuple(steps)


def scanf(text: str, fmt: str) -> tuple[int, list, int | None]:
    """Run ``sscanf(text, fmt)``: ``(count, values, n)`` with ``count`` as sscanf returns it,
    the converted ``values`` in order and ``n`` the position stored by a ``%n`` (or ``None``)."""
    values: list = []
    n_pos: int | None = None
    pos, end = 0, len(text)
    for step in _compile(fmt):
        kind = step[0]
        if kind == "space":
            while pos < end and text[pos] in _SPACE:
                pos += 1
            continue
        if kind == "n":
            n_pos = pos
            continue
        if kind in ("d", "lf", "s"):
            while pos < end and text[pos] in _SPACE:
                pos += 1
        if pos >= end:
            return (len(values) if values else -1), values, n_pos
        if kind == "lit":
            if text[pos] != step[1]:
                break
            pos += 1
            continue
        width = step[1]
        limit = end if width is None else min(end, pos + width)
        if kind == "d" or kind == "lf":
            m = (_INT if kind == "d" else _FLOAT).match(text, pos, limit)
            if m is None:
                break
            values.append(int(m.group()) if kind == "d" else float(m.group()))
            pos = m.end()
        elif kind == "s":
            start = pos
            while pos < limit and text[pos] not in _SPACE:
                pos += 1
            values.append(text[start:pos])
        else:  # scanset
            chars, negate = step[2], step[3]
            start = pos
            while pos < limit and ((text[pos] in chars) != negate):
                pos += 1
            if pos == start:
                break
            values.append(text[start:pos])
    return len(values), values, n_pos
