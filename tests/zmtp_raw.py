"""A raw ZMTP 3.0 peer on a plain TCP socket (NULL mechanism), for hostile tests.

libzmq's own sockets keep what they send (an XSUB stores its subscriptions, and a huge one
can crash the sender too), so an attacker is written here from the wire format itself.
"""

from __future__ import annotations

import socket
import struct

MORE, LONG = 0x01, 0x02


def _frame(body: bytes, more: bool = False) -> bytes:
    flags = MORE if more else 0
    if len(body) > 255:
        return bytes([flags | LONG]) + struct.pack(">Q", len(body)) + body
    return bytes([flags, len(body)]) + body


def connect(address: str, socket_type: str) -> socket.socket:
    """A ZMTP peer of ``socket_type`` (``SUB``, ``PUB``, ``DEALER``) at ``tcp://HOST:PORT``."""
    host, _, port = address.removeprefix("tcp://").rpartition(":")
    s = socket.create_connection((host.strip("[]"), int(port)), timeout=5)
    s.sendall(b"\xff" + b"\0" * 8 + b"\x7f" + b"\x03\x00" + b"NULL".ljust(20, b"\0") + b"\0" * 32)
    kind = socket_type.encode()
    ready = b"\x05READY" + b"\x0bSocket-Type" + struct.pack(">I", len(kind)) + kind
    s.sendall(bytes([0x04, len(ready)]) + ready)
    # libzmq takes what arrives before its own READY has gone out for more handshake
    # (and drops the connection): wait for the other side's greeting and READY first
    _read_exactly(s, 64)
    flags, size = _read_exactly(s, 2)
    if flags & LONG:
        size = struct.unpack(">Q", bytes([size]) + _read_exactly(s, 7))[0]
    _read_exactly(s, size)
    return s


def _read_exactly(s: socket.socket, n: int) -> bytes:
    data = b""
    while len(data) < n:
        part = s.recv(n - len(data))
        if not part:
            raise ConnectionError("the peer closed during the handshake")
        data += part
    return data


def frames(bodies: list[bytes], last: bool = False) -> bytes:
    """``bodies`` as the frames of one message on the wire (``last=False`` leaves it open:
    every frame MORE)."""
    return b"".join(
        _frame(body, more=(not last) or i < len(bodies) - 1) for i, body in enumerate(bodies)
    )


def subscribe(s: socket.socket, topic: bytes) -> None:
    s.sendall(_frame(b"\x01" + topic))
