"""Reading ZMTP frame headers to bound whole messages (`doors/frames.py`): the
outcome does not depend on how the stream is cut into chunks, and matches the bounds
counted on the frames themselves."""

from __future__ import annotations

import struct

import pytest
from hypothesis import given
from hypothesis import strategies as st

from reactive_gest.doors.frames import (
    COMMAND,
    LONG,
    MAX_COMMAND_BYTES,
    MORE,
    Cut,
    FrameCounter,
    MessageBound,
)

GREETING = b"\xff" + b"\0" * 8 + b"\x7f" + b"\x03\x01" + b"NULL".ljust(20, b"\0") + b"\0" * 32
BOUND = MessageBound(bytes=1000, frames=4)

#: (is a command, marked more, body size, written long)
Frame = tuple[bool, bool, int, bool]


def _wire(frames: list[Frame]) -> bytes:
    out = bytearray(GREETING)
    for command, more, size, long in frames:
        flags = (COMMAND if command else 0) | (MORE if more else 0)
        if long or size > 255:
            out += bytes([flags | LONG]) + struct.pack(">Q", size)
        else:
            out += bytes([flags, size])
        out += b"\x07" * size
    return bytes(out)


def _expected(frames: list[Frame]) -> int | None:
    """Whole messages before the first breach of `BOUND`, or None if one is breached."""
    size = count = messages = 0
    for command, more, body, _ in frames:
        if command:
            if more or body > MAX_COMMAND_BYTES:
                return None
            continue
        size, count = size + body, count + 1
        if size > BOUND.bytes or count > BOUND.frames:
            return None
        if not more:
            size = count = 0
            messages += 1
    return messages


def _outcome(data: bytes, cuts: list[int]) -> int | None:
    counter = FrameCounter(BOUND)
    at = 0
    try:
        for cut in [*sorted(cuts), len(data)]:
            counter.feed(data[at:cut])
            at = cut
    except Cut:
        return None
    return counter.messages


frames_st = st.lists(
    st.tuples(
        st.booleans(),
        st.booleans(),
        st.integers(0, 400),
        st.booleans(),
    ),
    max_size=30,
)


@given(frames_st, st.lists(st.integers(0, 20_000), max_size=12))
def test_any_chunking_gives_the_outcome_of_the_frames(frames: list[Frame], cuts: list[int]) -> None:
    data = _wire(frames)
    cuts = [c % (len(data) + 1) for c in cuts]
    assert _outcome(data, cuts) == _expected(frames)
    assert _outcome(data, list(range(len(data)))) == _expected(frames)  # byte by byte


def test_frames_marked_more_forever_are_cut_at_the_bound() -> None:
    counter = FrameCounter(MessageBound(bytes=8 << 20, frames=10**9))
    counter.feed(GREETING)
    frame = bytes([MORE | LONG]) + struct.pack(">Q", 65536) + b"\0" * 65536
    with pytest.raises(Cut, match="more than 8388608 bytes"):
        for _ in range(200):
            counter.feed(frame)


def test_many_empty_frames_are_cut_at_the_frame_bound() -> None:
    counter = FrameCounter(MessageBound(bytes=1 << 20, frames=16))
    counter.feed(GREETING)
    with pytest.raises(Cut, match="more than 16 frames"):
        counter.feed(bytes([MORE, 0]) * 17)


@pytest.mark.parametrize(
    ("greeting", "reason"),
    [
        (b"GET / HTTP/1.1\r\n" + b"\0" * 48, "not a ZMTP 3 greeting"),
        (GREETING[:10] + b"\x02\x00" + GREETING[12:], "ZMTP 2.0"),
        (GREETING[:12] + b"CURVE".ljust(20, b"\0") + GREETING[32:], "'CURVE' mechanism"),
    ],
)
def test_what_is_not_zmtp_3_with_null_is_cut(greeting: bytes, reason: str) -> None:
    with pytest.raises(Cut, match=reason):
        FrameCounter(BOUND).feed(greeting)


def test_reserved_flag_bits_and_long_commands_are_cut() -> None:
    with pytest.raises(Cut, match="reserved"):
        FrameCounter(BOUND).feed(GREETING + b"\x08\x00")
    long_command = bytes([COMMAND | LONG]) + struct.pack(">Q", MAX_COMMAND_BYTES + 1)
    with pytest.raises(Cut, match="a command of"):
        FrameCounter(BOUND).feed(GREETING + long_command)
