"""Reading the frame headers of a ZMTP 3 stream (NULL mechanism), to bound whole messages.

libzmq bounds each frame it receives (``ZMQ_MAXMSGSIZE``) but not a message: it keeps
every frame of a message until the last one arrives, so frames marked "more", sent
forever, grow the receiving process without bound. `FrameCounter` follows what a peer
sends (the greeting, then each frame's flags and size; the bodies are only counted) and
says when a message, or a command, goes past its `MessageBound`.

The wire format is ZMTP 3.0/3.1 (rfc.zeromq.org/spec/23 and /37): a 64-byte greeting,
then frames of one flags byte (MORE 0x01, LONG 0x02, COMMAND 0x04; the other bits are
reserved, zero), a size (one byte, or eight big-endian when LONG) and the body.
"""

from __future__ import annotations

from dataclasses import dataclass

GREETING_BYTES = 64
MORE, LONG, COMMAND = 0x01, 0x02, 0x04
_RESERVED = 0xF8
#: The longest command a peer may send (a READY with its metadata, a PING, a
#: SUBSCRIBE): a READY of any libzmq peer is a few hundred bytes.
MAX_COMMAND_BYTES = 64 * 1024


class Cut(ValueError):
    """What a peer sent breaks a bound or the protocol: its connection is to be closed."""


@dataclass(frozen=True)
class MessageBound:
    """The most a whole message may hold: its bytes (all frames) and its frames."""

    bytes: int
    frames: int


class FrameCounter:
    """``feed`` each chunk a peer sends, in order; `Cut` when it breaks the bound."""

    def __init__(self, bound: MessageBound) -> None:
        self.bound = bound
        self._greeting = bytearray()
        #: a frame header that arrived in parts (its flags byte, then its size bytes)
        self._header = bytearray()
        #: body bytes of the current frame not yet arrived
        self._body_left = 0
        #: the message in progress: its bytes and frames so far
        self._bytes = 0
        self._frames = 0
        #: whole messages seen (for tests and counts)
        self.messages = 0

    def feed(self, data: bytes | memoryview) -> None:
        view = memoryview(data)
        at = 0
        if len(self._greeting) < GREETING_BYTES:
            at = min(GREETING_BYTES - len(self._greeting), len(view))
            self._greeting += view[:at]
            if len(self._greeting) == GREETING_BYTES:
                _check_greeting(bytes(self._greeting))
        end = len(view)
        while at < end:
            if self._body_left:
                step = min(self._body_left, end - at)
                self._body_left -= step
                at += step
                continue
            at = self._read_header(view, at, end)

    def _read_header(self, view: memoryview, at: int, end: int) -> int:
        """Take header bytes from ``view[at:end]``; where the header's bytes end."""
        header = self._header
        if not header:
            flags = view[at]
            if flags & _RESERVED:
                raise Cut(f"a frame with reserved flag bits set (0x{flags:02x})")
            if not flags & LONG and end - at >= 2:  # the usual case, whole in one chunk
                self._frame(flags, view[at + 1])
                return at + 2
            header.append(flags)
            at += 1
        need = 9 if header[0] & LONG else 2
        take = min(need - len(header), end - at)
        header += view[at : at + take]
        at += take
        if len(header) == need:
            flags, size = header[0], int.from_bytes(header[1:], "big")
            header.clear()
            self._frame(flags, size)
        return at

    def _frame(self, flags: int, size: int) -> None:
        """A frame header read: check it against the bounds and expect its body."""
        if flags & COMMAND:
            if flags & MORE:
                raise Cut("a command frame marked 'more'")
            if size > MAX_COMMAND_BYTES:
                raise Cut(f"a command of {size} bytes (at most {MAX_COMMAND_BYTES})")
        else:
            self._bytes += size
            self._frames += 1
            if self._bytes > self.bound.bytes:
                raise Cut(f"a message of more than {self.bound.bytes} bytes")
            if self._frames > self.bound.frames:
                raise Cut(f"a message of more than {self.bound.frames} frames")
            if not flags & MORE:
                self._bytes = self._frames = 0
                self.messages += 1
        self._body_left = size


def _check_greeting(greeting: bytes) -> None:
    """ZMTP 3 with the NULL mechanism, or `Cut`."""
    if greeting[0] != 0xFF or greeting[9] != 0x7F:
        raise Cut("not a ZMTP 3 greeting")
    if greeting[10] < 3:
        raise Cut(f"ZMTP {greeting[10]}.{greeting[11]} (3.0 or later is spoken here)")
    mechanism = greeting[12:32].rstrip(b"\0")
    if mechanism != b"NULL":
        raise Cut(f"the {mechanism.decode('ascii', 'replace')!r} mechanism (NULL here)")
