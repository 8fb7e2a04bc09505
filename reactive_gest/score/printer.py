"""A Score as .score text, in the canonical layout that the parser reads back exactly.

Clauses that hold their default value are left out (a part that starts with its parent,
runs once, has no name...); every target prints all of its fields. Floats are printed with
their shortest repr, so that ``parse_score(format_score(s)) == s`` holds bit for bit.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterator

from . import model as m
from .comments import Comments
from .locate import SCORE, WHOLE, Place
from .units import format_number, format_quantity

#: Child keys are wrapped onto further `children` lines past this width.
_WIDTH = 100
_BARE_PATH = re.compile(r'[^\s"#]+')
#: The item of a `children` line after the first (comments go with the first).
_CONTINUED = -2


def quote(text: str) -> str:
    """A key or name as a string literal (JSON escapes)."""
    return json.dumps(text, ensure_ascii=False)


def format_origin(origin: m.Origin) -> str:
    path = origin.path if _BARE_PATH.fullmatch(origin.path) else quote(origin.path)
    return f"{path}:{origin.line}:{origin.column}"


def format_vector(values: tuple[float, ...]) -> str:
    return "(" + ", ".join(format_number(v) for v in values) + ")"


def format_trigger(trigger: m.Trigger) -> str:
    if isinstance(trigger, m.WithParent):
        return "with-parent"
    if isinstance(trigger, m.AfterEnd):
        return f"after-end {quote(trigger.ref)}"
    if isinstance(trigger, m.AfterStart):
        return f"after-start {quote(trigger.ref)} + {format_quantity(trigger.delay, 'time')}"
    if isinstance(trigger, m.AtProgress):
        return f"at-progress {quote(trigger.ref)} {format_quantity(trigger.fraction, 'fraction')}"
    return f"at {format_quantity(trigger.seconds, 'time')}"


def format_target(target: m.Target) -> str:
    if isinstance(target, m.SpatialTarget):
        head = f"spatial {format_vector(target.position)} m"
        accuracy = format_quantity(target.accuracy, "length")
    elif isinstance(target, m.OrientationTarget):
        head = (
            f"orientation palm {format_vector(target.palm)} "
            f"metacarpus {format_vector(target.metacarpus)} {target.frame}"
        )
        accuracy = format_quantity(target.accuracy, "angle")
    else:
        head = f"configuration {format_vector(target.angles)} rad"
        accuracy = format_quantity(target.accuracy, "angle")
    line = f"{head} accuracy {accuracy} window {format_quantity(target.window, 'time')}"
    return line + (f" from {format_origin(target.origin)}" if target.origin else "")


def format_score(score: m.Score, comments: Comments | None = None) -> str:
    """The whole score, one block per part in the order of ``score.parts``.

    ``comments`` (from :func:`read_score` of a file) are put back beside the lines they
    annotated.
    """
    head = f"score root {quote(score.root)}"
    lines: list[tuple[Place, str] | None] = [((SCORE, "root", WHOLE), head)]
    for i, part in enumerate(score.parts):
        lines.append(None)
        lines += (((i, aspect, item), text) for aspect, item, text in _part_lines(part))
    if comments is None:
        return "\n".join("" if ln is None else ln[1] for ln in lines) + "\n"
    return _with_comments(lines, comments)


def _with_comments(lines: list[tuple[Place, str] | None], comments: Comments) -> str:
    out: list[str] = []
    for line in lines:
        if line is None:
            out.append("")
            continue
        place, text = line
        indent = text[: len(text) - len(text.lstrip())]
        out += (indent + c for c in comments.before.get(place, ()))
        trailing = comments.trailing.get(place)
        out.append(f"{text}  {trailing}" if trailing else text)
    if comments.tail:
        out += ["", *comments.tail]
    return "\n".join(out) + "\n"


def _part_lines(part: m.Part) -> Iterator[tuple[str, int, str]]:
    """(aspect, item, text) of each line of one part block."""
    yield "part", WHOLE, f"part {quote(part.key)} {part.level} {part.arm}-arm"
    if part.name is not None:
        yield "name", WHOLE, f"  name {quote(part.name)}"
    if not isinstance(part.start, m.WithParent):
        yield "start", WHOLE, f"  start {format_trigger(part.start)}"
    if part.repeat != 1:
        yield "repeat", WHOLE, f"  repeat {part.repeat}"
    if not _is_zero(part.estimate.start) or not _is_zero(part.estimate.duration):
        start = format_quantity(part.estimate.start, "time")
        duration = format_quantity(part.estimate.duration, "time")
        yield "estimate", WHOLE, f"  estimate at {start} for {duration}"
    if part.origin is not None:
        yield "origin", WHOLE, f"  from {format_origin(part.origin)}"
    for n, text in enumerate(_children_lines(part.children)):
        yield "children", WHOLE if n == 0 else _CONTINUED, text
    if part.track is not None:
        track = part.track
        coarticulated = " coarticulated" if track.coarticulated else ""
        yield "track", WHOLE, f"  track {track.chain}{coarticulated}"
        for t, target in enumerate(track.targets):
            yield "target", t, f"    {format_target(target)}"


def _children_lines(children: tuple[str, ...]) -> Iterator[str]:
    line = ""
    for key in children:
        word = quote(key)
        if line and len(line) + 1 + len(word) > _WIDTH:
            yield line
            line = ""
        line = f"{line} {word}" if line else f"  children {word}"
    if line:
        yield line


def _is_zero(value: float) -> bool:
    """0.0 itself: -0.0 is printed, so that it reads back with its sign."""
    return value == 0.0 and not math.copysign(1.0, value) < 0
