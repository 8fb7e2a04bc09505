"""The codec: every message round-trips; no bytes make it raise anything but ProtocolError."""

from __future__ import annotations

from typing import Any

import msgspec
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from protocols_strategies import any_message

from reactive_gest.protocols import codec
from reactive_gest.protocols.codec import ProtocolError
from reactive_gest.protocols.messages import Command, Perform, PoseFrame, Status


def same(a: Any, b: Any) -> bool:
    """Field-by-field equality, arrays compared by value, dtype and shape."""
    if type(a) is not type(b):
        return False
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b)
    if isinstance(a, msgspec.Struct):
        return all(same(getattr(a, f), getattr(b, f)) for f in a.__struct_fields__)
    if isinstance(a, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


@settings(max_examples=300, deadline=None)
@given(any_message())
def test_every_message_type_round_trips_through_frames(msg: Any) -> None:
    frames = codec.encode_frames("some.topic", msg)
    topic, back = codec.decode_frames([bytes(f) for f in frames])
    assert topic == "some.topic"
    assert same(back, msg)


def test_arrays_travel_as_raw_little_endian_bytes_with_dtype_and_shape() -> None:
    q = np.arange(6.0).reshape(2, 3)
    header, payload = codec.encode(PoseFrame(t=0.5, seq=7, q=q))
    assert bytes(payload) == q.astype("<f8").tobytes()
    assert msgspec.msgpack.decode(header)["q"] == {"dtype": "<f8", "shape": [2, 3]}
    assert codec.decode(header, payload).q.flags.writeable is False


def test_non_float64_and_non_contiguous_arrays_are_sent_as_float64() -> None:
    q = np.arange(8, dtype=">i4")[::2]
    header, payload = codec.encode(PoseFrame(t=0.0, seq=0, q=q))
    assert np.array_equal(codec.decode(header, payload).q, [0.0, 2.0, 4.0, 6.0])


@settings(max_examples=500, deadline=None)
@given(st.binary(max_size=300), st.binary(max_size=64))
def test_random_bytes_give_a_protocol_error_and_nothing_else(header: bytes, payload: bytes) -> None:
    try:
        codec.decode(header, payload)
    except ProtocolError as exc:
        assert exc.reason in ("malformed", "invalid", "version", "unknown-type", "framing")
        assert str(exc)


@settings(max_examples=300, deadline=None)
@given(any_message(), st.data())
def test_corrupted_headers_give_a_protocol_error_and_nothing_else(msg: Any, data: Any) -> None:
    header, payload = codec.encode(msg)
    i = data.draw(st.integers(0, len(header) - 1))
    flipped = header[:i] + bytes([header[i] ^ data.draw(st.integers(1, 255))]) + header[i + 1 :]
    try:
        codec.decode(flipped, payload)
    except ProtocolError as exc:
        assert str(exc)


def reason(header: bytes, payload: bytes = b"", types: Any = codec.AnyMessage) -> str:
    with pytest.raises(ProtocolError) as info:
        codec.decode(header, payload, types)
    return f"{info.value.reason}: {info.value}"


def test_a_wrong_version_is_reported_as_such() -> None:
    header = msgspec.msgpack.encode({"type": "status", "v": 2})
    assert reason(header) == "version: protocol version 2 is not supported (this side speaks 1)"


def test_an_unknown_operation_names_the_known_ones() -> None:
    header = msgspec.msgpack.encode({"type": "dance", "v": 1})
    assert reason(header, types=Command) == (
        "unknown-type: unknown message type 'dance' (expected one of: "
        "bml, estimate, interrupt, load, perform, place, status)"
    )


def test_a_bad_field_is_named_with_its_path() -> None:
    header = msgspec.msgpack.encode({"type": "perform", "v": 1, "mode": "sometime"})
    assert reason(header, types=Command) == (
        "invalid: perform message: Invalid enum value 'sometime' - at `$.mode`"
    )


def test_an_unknown_field_is_refused() -> None:
    header = msgspec.msgpack.encode({"type": "status", "v": 1, "verbose": True})
    assert reason(header).startswith("invalid: status message: Object contains unknown field")


def test_a_payload_of_the_wrong_size_is_refused() -> None:
    header, payload = codec.encode(PoseFrame(t=0.0, seq=0, q=np.zeros(4)))
    assert reason(header, bytes(payload)[:-8]).endswith(
        "payload holds 24 bytes but shape [4] of <f8 needs 32 - at `$.q`"
    )


def test_a_payload_on_a_message_without_array_is_refused() -> None:
    header, _ = codec.encode(Status())
    assert reason(header, b"\0" * 8).startswith("framing: a 'status' message carries no array")


def test_other_dtypes_are_refused_on_input() -> None:
    header = msgspec.msgpack.encode(
        {"type": "pose", "v": 1, "t": 0.0, "seq": 0, "q": {"dtype": "<f4", "shape": [2]}}
    )
    assert "array dtype '<f4' is not supported" in reason(header, b"\0" * 8)


def test_oversized_messages_are_refused_both_ways() -> None:
    big = "x" * (codec.MAX_MESSAGE_BYTES + 1)
    assert reason(big.encode()).startswith("oversized: message of")
    with pytest.raises(ProtocolError, match="larger than"):
        codec.encode(PoseFrame(t=0.0, seq=0, q=np.zeros(codec.MAX_MESSAGE_BYTES // 8 + 1)))


def test_text_fields_have_a_bound() -> None:
    header = msgspec.msgpack.encode({"type": "perform", "v": 1, "qsl": "x" * (2**20 + 1)})
    assert "Expected `str` of length <= 1048576 - at `$.qsl`" in reason(header)


def test_frames_must_be_three_with_a_valid_topic() -> None:
    header, payload = codec.encode(Perform(qsl="begin"))
    with pytest.raises(ProtocolError, match="expected 3 frames"):
        codec.decode_frames([b"command", header])
    with pytest.raises(ProtocolError, match="bad topic frame"):
        codec.decode_frames([b"no spaces", header, payload])
