"""Datagrams as the server sends and reads them.

Every message is one UDP datagram, terminated by a NUL byte (the server
writes ``std::ends`` and sends ``strlen + 1`` bytes).  What arrives is read
as a C string: up to the first NUL, at most :data:`MAX_DATAGRAM` bytes (the
server's receive buffer); bytes that are not ASCII are kept as they are
(Latin-1), so garbage reaches the command parser and gets its error.
"""

from __future__ import annotations

import socket

#: the server's receive buffer (``MaxMesg``): longer datagrams are refused
MAX_DATAGRAM = 8192


class DatagramTooLong(ValueError):
    """A datagram longer than :data:`MAX_DATAGRAM` bytes."""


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


def decode(data: bytes) -> str:
    """A received datagram as text: up to the first NUL, as C reads it.

    Raises :class:`DatagramTooLong` for more than :data:`MAX_DATAGRAM` bytes.
    """
    if len(data) > MAX_DATAGRAM:
        raise DatagramTooLong(f"a datagram of more than {MAX_DATAGRAM} bytes")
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


def send(sock: socket.socket, text: str, addr: tuple[str, int] | None = None) -> None:
    """Send ``text`` as one datagram (to ``addr``, or to the connected peer).

    A full send buffer drops the datagram, as UDP does; ``ConnectionRefusedError``
    (the peer is gone) propagates.
    """
    data = encode(text)
    try:
        if addr is None:
            sock.send(data)
        else:
            sock.sendto(data, addr)
    except (BlockingIOError, InterruptedError):
        pass
