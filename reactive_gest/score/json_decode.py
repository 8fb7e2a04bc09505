"""Parsed JSON to Score, with every shape problem named by its JSON path.

Only the shape is checked here (types, required and unknown fields, closed word lists);
the values are left to the validator, which the caller runs with a JSON-path locator.
"""

from __future__ import annotations

import math
from typing import Any, Final, cast

from . import model as m
from .limits import MAX_PARTS

Problems = list[tuple[str, str]]

_TARGET_FIELDS: Final = {
    "spatial": ({"position", "accuracy"}, {"window", "origin"}),
    "orientation": ({"palm", "metacarpus"}, {"frame", "accuracy", "window", "origin"}),
    "configuration": ({"angles"}, {"accuracy", "window", "origin"}),
}
_TRIGGER_FIELDS: Final = {
    "with-parent": set(),
    "after-end": {"ref"},
    "after-start": {"ref", "delay"},
    "at-progress": {"ref", "fraction"},
    "at": {"seconds"},
}
_PART_OPTIONAL: Final = {"name", "start", "repeat", "estimate", "origin", "children", "track"}


def _kind(value: Any) -> str:
    if value is None:
        return "null"
    names = {bool: "a boolean", int: "a number", float: "a number", str: "a string"}
    names.update({list: "an array", dict: "an object"})
    return names.get(type(value), type(value).__name__)


class _Decoder:
    def __init__(self) -> None:
        self.problems: Problems = []

    def fail(self, path: str, message: str) -> None:
        self.problems.append((path, message))

    def fields(self, value: Any, path: str, required: set[str], optional: set[str]) -> bool:
        if not isinstance(value, dict):
            self.fail(path, f"expected an object, found {_kind(value)}")
            return False
        ok = True
        for name in sorted(required - value.keys()):
            self.fail(path, f"missing field '{name}'")
            ok = False
        for name in sorted(k for k in value if k not in required | optional):
            self.fail(f"{path}.{name}" if isinstance(name, str) else path, "unknown field")
            ok = False
        return ok

    def string(self, value: Any, path: str, choices: tuple[str, ...] = ()) -> str:
        if not isinstance(value, str):
            self.fail(path, f"expected a string, found {_kind(value)}")
            return ""
        if choices and value not in choices:
            self.fail(path, f"expected one of {', '.join(choices)}, found {value!r}")
        return value

    def number(self, value: Any, path: str) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            self.fail(path, f"expected a number, found {_kind(value)}")
            return 0.0
        try:
            return float(value)
        except OverflowError:
            self.fail(path, "number too large")
            return 0.0

    def whole(self, value: Any, path: str) -> int:
        if isinstance(value, int) and not isinstance(value, bool):
            return value
        number = self.number(value, path)
        if isinstance(value, float) and not (math.isfinite(number) and number.is_integer()):
            self.fail(path, f"expected a whole number, found {value!r}")
            return 1
        return int(number)

    def array(self, value: Any, path: str) -> list[Any]:
        if not isinstance(value, list):
            self.fail(path, f"expected an array, found {_kind(value)}")
            return []
        return value

    def numbers(self, value: Any, path: str, size: int | None = None) -> tuple[float, ...]:
        items = self.array(value, path)
        if size is not None and isinstance(value, list) and len(items) != size:
            self.fail(path, f"expected {size} numbers, found {len(items)}")
            return (0.0,) * size
        return tuple(self.number(v, f"{path}[{i}]") for i, v in enumerate(items))

    def vec3(self, value: Any, path: str) -> m.Vec3:
        x, y, z = self.numbers(value, path, 3) if isinstance(value, list) else (0.0,) * 3
        if not isinstance(value, list):
            self.array(value, path)
        return (x, y, z)

    def origin(self, value: Any, path: str) -> m.Origin | None:
        if value is None or not self.fields(value, path, {"path", "line", "column"}, set()):
            return None
        path_ = self.string(value["path"], path + ".path")
        line = self.whole(value["line"], path + ".line")
        return m.Origin(path_, line, self.whole(value["column"], path + ".column"))

    def trigger(self, value: Any, path: str) -> m.Trigger:
        kind = value.get("type") if isinstance(value, dict) else None
        if not isinstance(kind, str) or kind not in _TRIGGER_FIELDS:
            if isinstance(value, dict):
                self.string(value.get("type"), path + ".type", tuple(_TRIGGER_FIELDS))
            else:
                self.fail(path, f"expected an object, found {_kind(value)}")
            return m.WithParent()
        if not self.fields(value, path, {"type", *_TRIGGER_FIELDS[kind]}, set()):
            return m.WithParent()
        if kind == "with-parent":
            return m.WithParent()
        if kind == "at":
            return m.AtTime(self.number(value["seconds"], path + ".seconds"))
        ref = self.string(value["ref"], path + ".ref")
        if kind == "after-end":
            return m.AfterEnd(ref)
        if kind == "after-start":
            return m.AfterStart(ref, self.number(value["delay"], path + ".delay"))
        return m.AtProgress(ref, self.number(value["fraction"], path + ".fraction"))

    def target(self, value: Any, path: str) -> m.Target | None:
        kind = value.get("type") if isinstance(value, dict) else None
        if not isinstance(kind, str) or kind not in _TARGET_FIELDS:
            if isinstance(value, dict):
                self.string(kind, path + ".type", tuple(_TARGET_FIELDS))
            else:
                self.fail(path, f"expected an object, found {_kind(value)}")
            return None
        required, optional = _TARGET_FIELDS[kind]
        if not self.fields(value, path, {"type", *required}, optional):
            return None
        common: dict[str, Any] = {"origin": self.origin(value.get("origin"), path + ".origin")}
        for name in ("accuracy", "window"):
            if name in value:
                common[name] = self.number(value[name], f"{path}.{name}")
        if kind == "spatial":
            return m.SpatialTarget(self.vec3(value["position"], path + ".position"), **common)
        if kind == "configuration":
            return m.ConfigurationTarget(self.numbers(value["angles"], path + ".angles"), **common)
        frame = self.string(
            value.get("frame", "relative"), path + ".frame", ("relative", "absolute")
        )
        palm = self.vec3(value["palm"], path + ".palm")
        metacarpus = self.vec3(value["metacarpus"], path + ".metacarpus")
        return m.OrientationTarget(palm, metacarpus, cast(m.Frame, frame), **common)

    def track(self, value: Any, path: str) -> m.Track | None:
        if value is None:
            return None
        if not self.fields(value, path, {"chain", "targets"}, {"coarticulated"}):
            return None
        chain = self.string(value["chain"], path + ".chain", m.CHAINS)
        coarticulated = value.get("coarticulated", False)
        if not isinstance(coarticulated, bool):
            self.fail(path + ".coarticulated", f"expected a boolean, found {_kind(coarticulated)}")
        items = self.array(value["targets"], path + ".targets")
        targets = [self.target(t, f"{path}.targets[{i}]") for i, t in enumerate(items)]
        found = tuple(t for t in targets if t is not None)
        return m.Track(cast(m.Chain, chain), found, coarticulated is True)

    def part(self, value: Any, path: str) -> m.Part | None:
        if not self.fields(value, path, {"key", "level", "arm"}, _PART_OPTIONAL):
            return None
        estimate = m.Estimate(0.0, 0.0)
        if "estimate" in value and self.fields(
            value["estimate"], path + ".estimate", {"start", "duration"}, set()
        ):
            e = value["estimate"]
            estimate = m.Estimate(
                self.number(e["start"], path + ".estimate.start"),
                self.number(e["duration"], path + ".estimate.duration"),
            )
        name = value.get("name")
        children = self.array(value.get("children", []), path + ".children")
        return m.Part(
            key=self.string(value["key"], path + ".key"),
            level=cast(m.Level, self.string(value["level"], path + ".level", m.LEVELS)),
            arm=cast(m.Side, self.string(value["arm"], path + ".arm", ("left", "right"))),
            start=self.trigger(value.get("start", {"type": "with-parent"}), path + ".start"),
            children=tuple(self.string(c, f"{path}.children[{i}]") for i, c in enumerate(children)),
            track=self.track(value.get("track"), path + ".track"),
            repeat=self.whole(value.get("repeat", 1), path + ".repeat"),
            name=None if name is None else self.string(name, path + ".name"),
            estimate=estimate,
            origin=self.origin(value.get("origin"), path + ".origin"),
        )


def decode_score(obj: Any, format_: str, version: int) -> tuple[m.Score | None, Problems]:
    dec = _Decoder()
    if not dec.fields(obj, "$", {"format", "version", "root", "parts"}, set()):
        return None, dec.problems
    if obj["format"] != format_:
        dec.fail("$.format", f"expected {format_!r}, found {obj['format']!r}")
    if obj["version"] != version or isinstance(obj["version"], bool):
        dec.fail("$.version", f"this reader knows version {version}, found {obj['version']!r}")
    root = dec.string(obj["root"], "$.root")
    items = dec.array(obj["parts"], "$.parts")
    if len(items) > MAX_PARTS:
        dec.fail("$.parts", f"{len(items)} parts (limit {MAX_PARTS})")
        return None, dec.problems
    parts = [dec.part(p, f"$.parts[{i}]") for i, p in enumerate(items)]
    if dec.problems:
        return None, dec.problems
    return m.Score(root, tuple(p for p in parts if p is not None)), dec.problems
