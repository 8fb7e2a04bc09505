"""Arrays on the wire: a ``{"dtype", "shape"}`` map in the header, raw bytes as payload.

Protocol version 1 carries float64 little-endian arrays only (``"<f8"``), of 1 to 4
dimensions. Decoded arrays are read-only views on the received frame (no copy).
"""

from __future__ import annotations

import math
import threading
from typing import Any

import numpy as np

from .messages import FloatArray

DTYPE = "<f8"
MAX_NDIM = 4
SPEC_KEYS = frozenset({"dtype", "shape"})


class _Slot(threading.local):
    """The payload of the message being encoded or decoded on this thread."""

    def __init__(self) -> None:
        self.payload: Any = None
        self.used = False


slot = _Slot()


def spec_of(array: Any) -> dict[str, Any]:
    """Header form of ``array``; its bytes are left in `slot` as the payload."""
    if slot.used:
        raise ValueError("a message carries at most one array")
    arr = np.ascontiguousarray(array, dtype=DTYPE)
    if not 1 <= arr.ndim <= MAX_NDIM:
        raise ValueError(f"arrays have 1 to {MAX_NDIM} dimensions, not {arr.ndim}")
    slot.payload = arr
    slot.used = True
    return {"dtype": DTYPE, "shape": list(arr.shape)}


def array_of(obj: Any) -> FloatArray:
    """The array a header spec describes, viewed on the payload in `slot`."""
    if type(obj) is not dict or len(obj) != 2 or obj.keys() != SPEC_KEYS:
        raise ValueError('an array is described by a map with keys "dtype" and "shape"')
    dtype, shape = obj["dtype"], obj["shape"]
    if dtype != DTYPE:
        raise ValueError(f"array dtype {dtype!r} is not supported (protocol 1 sends {DTYPE!r})")
    if type(shape) is not list or not 1 <= len(shape) <= MAX_NDIM:
        raise ValueError(f"array shape must be a list of 1 to {MAX_NDIM} sizes")
    vector = len(shape) == 1 and type(shape[0]) is int and shape[0] >= 0  # most arrays
    if not vector and not all(type(n) is int and n >= 0 for n in shape):
        raise ValueError("array sizes must be whole numbers >= 0")
    if slot.used:
        raise ValueError("a message carries at most one array")
    payload = memoryview(slot.payload if slot.payload is not None else b"")
    expected = math.prod(shape) * 8
    if payload.nbytes != expected:
        raise ValueError(
            f"payload holds {payload.nbytes} bytes but shape {shape} of {DTYPE} needs {expected}"
        )
    slot.used = True
    out: FloatArray = np.frombuffer(payload, dtype=DTYPE).reshape(shape)
    out.flags.writeable = False
    return out


ARRAY_SCHEMA: dict[str, Any] = {
    "type": "object",
    "description": "an array: its raw little-endian bytes are the payload frame",
    "properties": {
        "dtype": {"enum": [DTYPE]},
        "shape": {
            "type": "array",
            "items": {"type": "integer", "minimum": 0},
            "minItems": 1,
            "maxItems": MAX_NDIM,
        },
    },
    "required": ["dtype", "shape"],
    "additionalProperties": False,
}
