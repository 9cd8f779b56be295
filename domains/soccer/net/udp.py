"""Datagrams as the server sends and reads them.

Every message is one UDP datagram, terminated by a NUL byte (the server
writes ``std::ends`` and sends ``strlen + 1`` bytes).  What arrives is read
as a C string: up to the first NUL, at most :data:`MAX_DATAGRAM` bytes (the
server's receive buffer); bytes that are not ASCII are kept as they are
(Latin-1), so garbage reaches the command parser and gets its error.

**Compression.**  After ``(ok compression N)`` (N in 0..9) a client's traffic is
deflated as ``gzstreambuf::writeData`` and ``Decompressor`` do it: every datagram
is a zlib stream of its own -- deflated at level N with ``Z_SYNC_FLUSH`` and the
stream reset after each message (the payload includes the NUL) -- and every
datagram received is inflated on its own before it is read.  A negative level
sends and reads plain text again (:func:`compression_ack` tells the level from
the acknowledgement, as rcssclient's ``parseMsg`` does).
"""

from __future__ import annotations

import re
import socket
import zlib

#: the server's receive buffer (``MaxMesg``): longer datagrams are refused
MAX_DATAGRAM = 8192


#: no compression (the server's ``M_comp_level`` before ``(compression N)``)
PLAIN = -1
_ACK = re.compile(r"\(ok compression (-?\d+)\)")


class DatagramTooLong(ValueError):
    """A datagram longer than :data:`MAX_DATAGRAM` bytes."""


class NotDeflated(ValueError):
    """A datagram from a compressing client that does not inflate."""


def open_socket(host: str, port: int = 0) -> socket.socket:
    """A non-blocking UDP socket bound to ``(host, port)`` (0: any free port)."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        sock.bind((host, port))
    except OSError:
        sock.close()
        raise
    sock.setblocking(False)
    return sock


def encode(text: str) -> bytes:
    """``text`` as the server sends it: its bytes and a NUL."""
    return text.encode("latin-1", "replace") + b"\0"


def deflate(data: bytes, level: int) -> bytes:
    """``data`` as one datagram of a client at compression ``level`` (0..9): a zlib stream
    of its own, sync-flushed (``PLAIN``, or any negative level: ``data`` unchanged)."""
    if level < 0:
        return data
    c = zlib.compressobj(level)
    return c.compress(data) + c.flush(zlib.Z_SYNC_FLUSH)


def inflate(data: bytes) -> bytes:
    """One datagram of a compressing client, inflated on its own (at most
    :data:`MAX_DATAGRAM` bytes of text).  Raises :class:`NotDeflated` if it is not a
    zlib stream, :class:`DatagramTooLong` if it inflates to more."""
    d = zlib.decompressobj()
    try:
        out = d.decompress(data, MAX_DATAGRAM + 1)
    except zlib.error as exc:
        raise NotDeflated(f"a datagram that does not inflate ({exc})") from None
    if len(out) > MAX_DATAGRAM:
        raise DatagramTooLong(f"a datagram inflating to more than {MAX_DATAGRAM} bytes")
    if not out and data:
        raise NotDeflated("a datagram that inflates to nothing")
    return out


def compression_ack(text: str) -> int | None:
    """The level a ``(ok compression N)`` reply sets (the client's traffic is deflated
    from the next datagram on; negative: plain again), or ``None`` for any other text
    (the server never acknowledges a level over 9)."""
    m = _ACK.fullmatch(text)
    return int(m.group(1)) if m and int(m.group(1)) <= 9 else None


def decode(data: bytes, level: int = PLAIN) -> str:
    """A received datagram as text: inflated first if the client compresses
    (``level`` >= 0), then up to the first NUL, as C reads it.

    Raises :class:`DatagramTooLong` for more than :data:`MAX_DATAGRAM` bytes,
    :class:`NotDeflated` for a compressing client's datagram that does not inflate.
    """
    if len(data) > MAX_DATAGRAM:
        raise DatagramTooLong(f"a datagram of more than {MAX_DATAGRAM} bytes")
    if level >= 0:
        data = inflate(data)
    end = data.find(b"\0")
    if end >= 0:
        data = data[:end]
    return data.decode("latin-1")


def receive(sock: socket.socket) -> tuple[bytes, tuple[str, int]] | None:
    """One datagram (its bytes, at most ``MAX_DATAGRAM + 1`` to tell an oversized one)
    and its sender, or ``None`` if nothing waits.  ``ConnectionRefusedError`` means the
    peer of a connected socket is gone (its port answered "unreachable")."""
    try:
        return sock.recvfrom(MAX_DATAGRAM + 1)
    except (BlockingIOError, InterruptedError):
        return None


def send(sock: socket.socket, text: str, addr: tuple[str, int] | None = None,
         level: int = PLAIN) -> None:
    """Send ``text`` as one datagram (to ``addr``, or to the connected peer), deflated
    at ``level`` if that is 0..9.

    A full send buffer drops the datagram, as UDP does; ``ConnectionRefusedError``
    (the peer is gone) propagates.
    """
    data = deflate(encode(text), level)
    try:
        if addr is None:
            sock.send(data)
        else:
            sock.sendto(data, addr)
    except (BlockingIOError, InterruptedError):
        pass
