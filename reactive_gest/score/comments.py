"""The `#` comments of a .score file, tied to the lines they annotate so that `score fmt`
keeps them: a comment on its own line goes with the next element (part header, clause,
track or target line), one at the end of a line stays at the end of that element's line.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from dataclasses import dataclass, field

from .locate import SCORE, WHOLE, Place, SpanTable

#: The places that the printer writes as lines of their own.
_LINE_ASPECTS = frozenset(
    {"root", "part", "name", "start", "repeat", "estimate", "origin", "children", "track"}
)


@dataclass(frozen=True)
class Comments:
    before: dict[Place, tuple[str, ...]] = field(default_factory=dict)
    trailing: dict[Place, str] = field(default_factory=dict)
    tail: tuple[str, ...] = ()


def find_comments(text: str) -> list[tuple[int, str, bool]]:
    """(line, comment text, whether code stands before it) for each comment."""
    out = []
    for number, line in enumerate(text.splitlines(), start=1):
        if "#" not in line:
            continue
        quoted, col = False, 0
        while col < len(line):
            ch = line[col]
            if quoted and ch == "\\":
                col += 1  # the escaped character cannot end the string
            elif ch == '"':
                quoted = not quoted
            elif ch == "#" and not quoted:
                out.append((number, line[col:].rstrip(), bool(line[:col].strip())))
                break
            col += 1
    return out


def _line_places(table: SpanTable) -> list[tuple[int, Place]]:
    """Each printed element with the line it starts on, in the order of the file."""
    found = []
    for place, where in table.spans.items():
        part, aspect, item = place
        printed = aspect == "target" or (aspect in _LINE_ASPECTS and item == WHOLE)
        if printed and (part != SCORE or aspect == "root"):
            found.append((table.resolve(where).start.line, place))
    found.sort(key=lambda lp: (lp[0], lp[1][0], lp[1][1] != "part"))
    return found


def collect_comments(text: str, table: SpanTable) -> Comments:
    places = _line_places(table)
    lines = [n for n, _ in places]
    before: dict[Place, list[str]] = {}
    trailing: dict[Place, str] = {}
    tail: list[str] = []
    for line, comment, after_code in find_comments(text):
        at = bisect_left(lines, line)
        if after_code and at < len(lines) and lines[at] == line:
            trailing.setdefault(places[at][1], comment)
            continue
        nxt = bisect_right(lines, line)
        if nxt == len(lines):
            tail.append(comment)
        else:
            before.setdefault(places[nxt][1], []).append(comment)
    return Comments({p: tuple(c) for p, c in before.items()}, trailing, tuple(tail))
