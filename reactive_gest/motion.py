"""The motion file (docs/motion-file.md): its reference reader and writer.

The engine writes what it performed with `write_motion`; `render`, `plot` and `export`
read it with `read_motion`. The reader checks every array against the contract, so a
tool never meets a half-valid motion: a bad file is one `MotionFileError` naming the file,
the array and what is wrong.
"""

from __future__ import annotations

import json
import math
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from reactive_gest.files import UnreadableFile, check_regular

Arr = NDArray[np.float64]

#: Bounds on what a file may make us allocate (a day at 1 kHz; a generous avatar).
MAX_TICKS = 2_000_000
MAX_NAMES = 10_000
MAX_EVENTS = 1_000_000
MAX_BYTES = 4 << 30  # uncompressed, all arrays together
EVENT_KINDS = ("started", "ended", "reached", "unreachable", "rest")
_HAND_SIDES = 2


class MotionFileError(ValueError):
    """A motion file that cannot be read or breaks the contract."""


@dataclass(frozen=True)
class MotionEvent:
    """One event of the performance: a part started or ended, a target reached, rest."""

    t: float
    kind: str
    id: str
    arm: str | None = None
    key: str | None = None
    chain: str | None = None
    index: int | None = None

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"t": self.t, "kind": self.kind, "id": self.id, "arm": self.arm}
        for name in ("key", "chain", "index"):
            value = getattr(self, name)
            if value is not None:
                out[name] = value
        return out


@dataclass(frozen=True, eq=False)
class Motion:
    """Everything a motion file holds, arrays as in the contract (see docs/motion-file.md)."""

    t: Arr
    joint_names: tuple[str, ...]
    q: Arr
    q_min: Arr
    q_max: Arr
    point_names: tuple[str, ...]
    points: Arr
    palm_normal: Arr
    metacarpus: Arr
    location_names: tuple[str, ...]
    locations: Arr
    events: tuple[MotionEvent, ...] = ()
    score: str = ""
    rate: float = 100.0
    height: float = 1.75
    dominant: str = "right"
    source: str = field(default="<motion>", compare=False)

    @property
    def frames(self) -> int:
        return int(self.t.shape[0])

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0]) if self.frames else 0.0

    def point(self, name: str) -> Arr:
        """(N, 3) positions of one named frame."""
        if name not in self.point_names:
            raise MotionFileError(f"{self.source}: no point {name!r} in point_names")
        return self.points[:, self.point_names.index(name)]

    def __post_init__(self) -> None:
        validate(self)


def _fail(source: str, message: str) -> MotionFileError:
    return MotionFileError(f"{source}: {message}")


def _check_float(source: str, name: str, a: Arr, shape: tuple[int, ...]) -> None:
    if a.dtype != np.float64:
        raise _fail(source, f"array {name!r} has dtype {a.dtype}, expected float64")
    if a.shape != shape:
        raise _fail(source, f"array {name!r} has shape {a.shape}, expected {shape}")
    if not np.all(np.isfinite(a)):
        raise _fail(source, f"array {name!r} holds a NaN or an infinite value")


def _check_names(source: str, name: str, names: tuple[str, ...]) -> None:
    if len(names) > MAX_NAMES:
        raise _fail(source, f"{name!r} has {len(names)} names, more than {MAX_NAMES}")
    seen: set[str] = set()
    for n in names:
        if not n or n in seen:
            raise _fail(source, f"{name!r} has {'an empty' if not n else 'a duplicate'} name {n!r}")
        seen.add(n)


def validate(m: Motion) -> None:
    """Raise MotionFileError unless ``m`` keeps every rule of the contract."""
    s = m.source
    n = m.t.shape[0] if m.t.ndim == 1 else -1
    if n < 1 or n > MAX_TICKS:
        raise _fail(s, f"array 't' must be (N,) with 1 <= N <= {MAX_TICKS}, got {m.t.shape}")
    j, p, l_ = len(m.joint_names), len(m.point_names), len(m.location_names)
    for name, names in (("joint_names", m.joint_names), ("point_names", m.point_names)):
        _check_names(s, name, names)
    _check_names(s, "location_names", m.location_names)
    _check_float(s, "t", m.t, (n,))
    if n > 1 and not np.all(np.diff(m.t) > 0):
        k = int(np.argmax(np.diff(m.t) <= 0))
        raise _fail(s, f"array 't' is not increasing at row {k + 1}")
    for name, a, shape in (
        ("q", m.q, (n, j)),
        ("q_min", m.q_min, (j,)),
        ("q_max", m.q_max, (j,)),
        ("points", m.points, (n, p, 3)),
        ("palm_normal", m.palm_normal, (n, _HAND_SIDES, 3)),
        ("metacarpus", m.metacarpus, (n, _HAND_SIDES, 3)),
        ("locations", m.locations, (l_, 3)),
    ):
        _check_float(s, name, a, shape)
    if np.any(m.q_min > m.q_max):
        k = int(np.argmax(m.q_min > m.q_max))
        raise _fail(s, f"joint {m.joint_names[k]!r} has q_min > q_max")
    if not (math.isfinite(m.rate) and m.rate > 0):
        raise _fail(s, f"'rate' must be a positive number, got {m.rate}")
    if not (math.isfinite(m.height) and m.height > 0):
        raise _fail(s, f"'height' must be a positive number, got {m.height}")
    if m.dominant not in ("left", "right"):
        raise _fail(s, f"'dominant' must be 'left' or 'right', got {m.dominant!r}")
    if len(m.events) > MAX_EVENTS:
        raise _fail(s, f"'events' has {len(m.events)} events, more than {MAX_EVENTS}")


# ---- writing ---------------------------------------------------------------------------


def write_motion(path: Path | str, m: Motion) -> None:
    """Write ``m`` as a motion file (compressed ``.npz``, no pickled objects)."""
    validate(m)
    arrays: dict[str, NDArray[Any]] = {
        "t": m.t,
        "joint_names": _str_array(m.joint_names),
        "q": m.q,
        "q_min": m.q_min,
        "q_max": m.q_max,
        "point_names": _str_array(m.point_names),
        "points": m.points,
        "palm_normal": m.palm_normal,
        "metacarpus": m.metacarpus,
        "location_names": _str_array(m.location_names),
        "locations": m.locations,
        "events": np.array(json.dumps([e.to_json() for e in m.events])),
        "score": np.array(m.score),
        "rate": np.array(m.rate, dtype=np.float64),
        "height": np.array(m.height, dtype=np.float64),
        "dominant": np.array(m.dominant),
    }
    write_arrays(path, arrays)


def write_arrays(path: Path | str, arrays: dict[str, NDArray[Any]]) -> None:
    """A compressed ``.npz`` of ``arrays`` (no pickled objects), written entry by entry with
    a fixed date, so that the same arrays always give the same bytes (numpy's savez stamps
    each entry with the time it was written)."""
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name, array in arrays.items():
            entry = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            entry.compress_type = zipfile.ZIP_DEFLATED
            with z.open(entry, "w", force_zip64=True) as f:
                np.lib.format.write_array(f, np.asanyarray(array), allow_pickle=False)


def _str_array(names: tuple[str, ...]) -> NDArray[np.str_]:
    return np.array(names, dtype=np.str_) if names else np.zeros(0, dtype="<U1")


# ---- reading ---------------------------------------------------------------------------

_FLOATS = ("t", "q", "q_min", "q_max", "points", "palm_normal", "metacarpus", "locations")
_NAMES = ("joint_names", "point_names", "location_names")
_SCALARS = ("events", "score", "rate", "height", "dominant")


def read_motion(path: Path | str) -> Motion:
    """Read and check a motion file; any fault is a MotionFileError naming the file."""
    source = str(path)
    try:
        check_regular(path, MAX_BYTES)
        with zipfile.ZipFile(path) as archive:
            size = sum(info.file_size for info in archive.infolist())
            if size > MAX_BYTES:
                raise _fail(source, f"holds {size} bytes of arrays, more than {MAX_BYTES}")
            _check_declared(source, archive)
        with np.load(path, allow_pickle=False) as data:
            missing = [k for k in (*_FLOATS, *_NAMES, *_SCALARS) if k not in data.files]
            if missing:
                raise _fail(source, f"missing array {missing[0]!r} (see docs/motion-file.md)")
            raw = {k: data[k] for k in (*_FLOATS, *_NAMES, *_SCALARS)}
    except MotionFileError:
        raise
    except FileNotFoundError:
        raise _fail(source, "no such file") from None
    except UnreadableFile as exc:
        raise _fail(source, str(exc)) from None
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise _fail(source, f"not a readable .npz motion file ({exc})") from None
    return Motion(
        t=_float(source, "t", raw["t"]),
        joint_names=_names(source, "joint_names", raw["joint_names"]),
        q=_float(source, "q", raw["q"]),
        q_min=_float(source, "q_min", raw["q_min"]),
        q_max=_float(source, "q_max", raw["q_max"]),
        point_names=_names(source, "point_names", raw["point_names"]),
        points=_float(source, "points", raw["points"]),
        palm_normal=_float(source, "palm_normal", raw["palm_normal"]),
        metacarpus=_float(source, "metacarpus", raw["metacarpus"]),
        location_names=_names(source, "location_names", raw["location_names"]),
        locations=_float(source, "locations", raw["locations"]),
        events=_events(source, _text(source, "events", raw["events"])),
        score=_text(source, "score", raw["score"]),
        rate=_number(source, "rate", raw["rate"]),
        height=_number(source, "height", raw["height"]),
        dominant=_text(source, "dominant", raw["dominant"]),
        source=source,
    )


def _check_declared(source: str, archive: zipfile.ZipFile) -> None:
    """Bound what the arrays' headers declare before numpy allocates it (a small file
    can declare billions of elements)."""
    total = 0
    for info in archive.infolist():
        name = info.filename.removesuffix(".npy")
        with archive.open(info) as f:
            version = np.lib.format.read_magic(f)
            read = (
                np.lib.format.read_array_header_1_0
                if version == (1, 0)
                else np.lib.format.read_array_header_2_0
            )
            shape, _, dtype = read(f)
        count = math.prod(shape)
        if shape and shape[0] > MAX_TICKS:
            raise _fail(source, f"array {name!r} declares {shape[0]} rows, more than {MAX_TICKS}")
        total += count * dtype.itemsize
        if total > MAX_BYTES:
            raise _fail(source, f"its arrays declare more than {MAX_BYTES} bytes")


def _float(source: str, name: str, a: NDArray[Any]) -> Arr:
    if a.dtype.kind not in "fiu":
        raise _fail(source, f"array {name!r} has dtype {a.dtype}, expected float64")
    return np.asarray(a, dtype=np.float64)


def _names(source: str, name: str, a: NDArray[Any]) -> tuple[str, ...]:
    if a.ndim != 1 or (a.dtype.kind != "U" and a.size):
        raise _fail(source, f"array {name!r} must be a 1-D string array, got {a.dtype} {a.shape}")
    return tuple(str(x) for x in a)


def _text(source: str, name: str, a: NDArray[Any]) -> str:
    if a.ndim != 0 or a.dtype.kind != "U":
        raise _fail(source, f"array {name!r} must be a 0-d string, got {a.dtype} {a.shape}")
    return str(a[()])


def _number(source: str, name: str, a: NDArray[Any]) -> float:
    if a.ndim != 0 or a.dtype.kind not in "fiu":
        raise _fail(source, f"array {name!r} must be a 0-d number, got {a.dtype} {a.shape}")
    return float(a[()])


def _events(source: str, text: str) -> tuple[MotionEvent, ...]:
    try:
        items = json.loads(text)
    except RecursionError:
        raise _fail(source, "'events' is JSON nested too deep") from None
    except ValueError as exc:  # not JSON, or an integer of thousands of digits
        raise _fail(source, f"'events' is not JSON: {exc}") from None
    if not isinstance(items, list):
        raise _fail(source, "'events' must be a JSON list")
    if len(items) > MAX_EVENTS:
        raise _fail(source, f"'events' has {len(items)} events, more than {MAX_EVENTS}")
    return tuple(_event(source, k, item) for k, item in enumerate(items))


def _event(source: str, k: int, item: Any) -> MotionEvent:
    where = f"event {k}"
    if not isinstance(item, dict):
        raise _fail(source, f"{where} is not a JSON object")
    t, kind, id_ = item.get("t"), item.get("kind"), item.get("id")
    if isinstance(t, bool) or not isinstance(t, int | float) or not math.isfinite(t):
        raise _fail(source, f"{where}: 't' must be a number, got {t!r}")
    if kind not in EVENT_KINDS:
        raise _fail(source, f"{where}: 'kind' {kind!r} is not one of {', '.join(EVENT_KINDS)}")
    if not isinstance(id_, str):
        raise _fail(source, f"{where}: 'id' must be a string, got {id_!r}")
    opt: dict[str, Any] = {}
    for name, kinds in (("arm", str), ("key", str), ("chain", str), ("index", int)):
        value = item.get(name)
        if value is not None and (not isinstance(value, kinds) or isinstance(value, bool)):
            raise _fail(source, f"{where}: {name!r} has the wrong type ({value!r})")
        opt[name] = value
    return MotionEvent(t=float(t), kind=kind, id=id_, **opt)
