"""Encode and decode messages: ``[topic, header, payload]`` frames, validated.

Decoding never lets an exception other than `ProtocolError` escape, whatever the bytes:
the error's ``reason`` is a short code and its text says what is wrong and where
(``$.field`` paths as msgspec reports them).
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import Any, Literal, TypeAlias

import msgspec
import numpy as np

from . import arrays
from .control import Control
from .messages import PROTOCOL_VERSION, Command, Message, Reply, Stream
from .topics import TopicError, check_topic

#: No frame, and no whole message, may be larger than this.
MAX_MESSAGE_BYTES = 4 * 1024 * 1024

AnyMessage: TypeAlias = Command | Reply | Stream | Control
Buffer: TypeAlias = bytes | memoryview
Reason = Literal["malformed", "oversized", "version", "unknown-type", "invalid", "framing"]


class ProtocolError(ValueError):
    """A message that cannot be accepted; ``reason`` classifies it for counters and replies."""

    def __init__(self, reason: Reason, message: str) -> None:
        super().__init__(message)
        self.reason: Reason = reason


def _enc_hook(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return arrays.spec_of(obj)
    raise NotImplementedError(f"cannot encode {type(obj).__name__}")


def _dec_hook(tp: Any, obj: Any) -> Any:
    if getattr(tp, "__origin__", tp) is np.ndarray:
        return arrays.array_of(obj)
    raise NotImplementedError(f"cannot decode {tp}")


_ENCODER = msgspec.msgpack.Encoder(enc_hook=_enc_hook)


@lru_cache(maxsize=16)
def _decoder(types: Any) -> msgspec.msgpack.Decoder[Any]:
    return msgspec.msgpack.Decoder(types, dec_hook=_dec_hook)


_ANY_DECODER = _decoder(AnyMessage)


def encode(msg: Message) -> tuple[bytes, Buffer]:
    """The header bytes and the payload (the array's bytes, or empty) of ``msg``."""
    arrays.slot.payload, arrays.slot.used = None, False
    try:
        header = _ENCODER.encode(msg)
        payload = arrays.slot.payload
    finally:
        arrays.slot.payload, arrays.slot.used = None, False
    body: Buffer = b"" if payload is None or not payload.size else payload.data.cast("B")
    if len(header) + len(body) > MAX_MESSAGE_BYTES:
        raise ProtocolError(
            "oversized",
            f"message of {len(header) + len(body)} bytes is larger "
            f"than the {MAX_MESSAGE_BYTES} byte limit",
        )
    return header, body


def encode_frames(topic: str, msg: Message) -> list[Buffer]:
    """``[topic, header, payload]`` ready for ``send_multipart``."""
    header, payload = encode(msg)
    return [check_topic(topic).encode(), header, payload]


def decode(header: Buffer, payload: Buffer = b"", types: Any = AnyMessage) -> Any:
    """The message in ``header`` (+ ``payload``), one of ``types`` (a union of Structs)."""
    size = len(header) + len(payload)
    if size > MAX_MESSAGE_BYTES:
        raise ProtocolError(
            "oversized",
            f"message of {size} bytes is larger than the {MAX_MESSAGE_BYTES} byte limit",
        )
    arrays.slot.payload, arrays.slot.used = payload, False
    try:
        decoder = _ANY_DECODER if types is AnyMessage else _decoder(types)
        msg = decoder.decode(header)
        used = arrays.slot.used
    except msgspec.ValidationError as exc:
        raise _diagnose(header, types, exc) from None
    except (msgspec.DecodeError, RecursionError, ValueError, TypeError) as exc:
        raise ProtocolError("malformed", f"header is not a msgpack message: {exc}") from None
    finally:
        arrays.slot.payload, arrays.slot.used = None, False
    if msg.v != PROTOCOL_VERSION:
        raise ProtocolError(
            "version",
            f"protocol version {msg.v} is not supported (this side speaks {PROTOCOL_VERSION})",
        )
    if len(payload) and not used:
        raise ProtocolError(
            "framing",
            f"a {_tag(msg)!r} message carries no array but "
            f"{len(payload)} payload bytes came with it",
        )
    return msg


def decode_frames(frames: Sequence[Buffer], types: Any = AnyMessage) -> tuple[str, Any]:
    """``(topic, message)`` from ``[topic, header, payload]``."""
    if len(frames) != 3:
        raise ProtocolError(
            "framing", f"expected 3 frames [topic, header, payload], got {len(frames)}"
        )
    return decode_topic(frames[0]), decode(frames[1], frames[2], types)


def decode_topic(frame: Buffer) -> str:
    """The topic name in a topic frame, checked."""
    try:
        return check_topic(bytes(frame).decode("ascii"))
    except (UnicodeDecodeError, TopicError) as exc:
        raise ProtocolError("framing", f"bad topic frame: {exc}") from None


def _tag(msg: Any) -> str:
    return str(msg.__struct_config__.tag)


def _tags(types: Any) -> list[str]:
    members = getattr(types, "__args__", (types,))
    return sorted(str(t.__struct_config__.tag) for t in members)


def _diagnose(header: Buffer, types: Any, exc: msgspec.ValidationError) -> ProtocolError:
    """Say first what matters most: a wrong version, then an unknown type, then the field."""
    try:
        raw = msgspec.msgpack.decode(header)
    except (msgspec.DecodeError, RecursionError, ValueError):
        return ProtocolError("invalid", str(exc))
    if not isinstance(raw, dict):
        return ProtocolError("invalid", f"a message is a map, not {type(raw).__name__}")
    version = raw.get("v", PROTOCOL_VERSION)
    if version != PROTOCOL_VERSION:
        return ProtocolError(
            "version",
            f"protocol version {version!r} is not supported (this side speaks {PROTOCOL_VERSION})",
        )
    kind = raw.get("type")
    if kind not in _tags(types):
        known = ", ".join(_tags(types))
        return ProtocolError(
            "unknown-type", f"unknown message type {kind!r} (expected one of: {known})"
        )
    return ProtocolError("invalid", f"{kind} message: {exc}")
