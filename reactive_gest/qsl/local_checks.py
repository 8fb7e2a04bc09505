"""What one node's own text can get wrong, shared by the lark route and the fast reader.

Both readers build the same tree and must report the same diagnostics in the same
words, so every check that looks at a single token or a single block lives here once.
Nothing raises: each problem is appended to ``out`` and a value is still returned.
"""

from __future__ import annotations

import math
from functools import lru_cache

from . import ast
from .diagnostics import Diagnostic, error, warning
from .vocabulary import DIRECTION_AXES

_Axes = tuple[str | None, str | None, str | None]
#: (severity, message, hint) of a direction's diagnostics, before they get a span.
_Note = tuple[str, str, str | None]


@lru_cache(maxsize=256)
def _direction(word: str) -> tuple[_Axes, tuple[_Note, ...]]:
    """A direction word's axes and notes: worked out once per spelling."""
    words = word.split("-")
    found: list[str | None] = [None, None, None]
    notes: list[_Note] = []
    for part in words:
        axis = next(i for i, ax in enumerate(DIRECTION_AXES) if part in ax)
        if found[axis] is not None:
            notes.append(
                (
                    "error",
                    f"direction '{word}' names {found[axis]!r} and {part!r}: "
                    "a direction takes at most one of left/right, forward/backward, up/down",
                    None,
                )
            )
            continue
        found[axis] = part
    written = [w for w in found if w is not None]
    name = "-".join(written)
    if len(words) == len(written) and name != word:
        hint = f"write '{name}' (lateral-sagittal-vertical)"
        notes.append(("warning", f"direction '{word}' is written out of order", hint))
    return (found[0], found[1], found[2]), tuple(notes)


def direction(word: str, span: ast.Span, out: list[Diagnostic]) -> ast.Direction:
    """Check a direction's words (one per axis at most) and normalise their order."""
    (lateral, sagittal, vertical), notes = _direction(word)
    for severity, message, hint in notes:
        out.append(error(message, span) if severity == "error" else warning(message, span, hint))
    return ast.Direction(lateral, sagittal, vertical, span)  # type: ignore[arg-type]


def number(word: str, span: ast.Span, out: list[Diagnostic]) -> float:
    value = float(word)
    if not math.isfinite(value):
        out.append(error(f"number '{word}' is too large", span))
        return 0.0
    return value


def whole(word: str, span: ast.Span, what: str, out: list[Diagnostic]) -> int:
    value = number(word, span, out)
    if value != int(value):
        out.append(error(f"{what} must be a whole number, not {word}", span))
    return int(value)


def quoted_id(word: str, span: ast.Span, out: list[Diagnostic]) -> str:
    """The id inside quotes, blanks trimmed; an empty one is an error."""
    value = word[1:-1].strip()
    if not value:
        out.append(error("an id cannot be empty", span))
    return value


def modifier_kind(word: str) -> str:
    """A modifier always keeps its ``f-``, whether written or not."""
    return word if word.startswith("f-") else "f-" + word


def fingers_twice(
    kind: str, fingers: list[tuple[str, ast.Span]], out: list[Diagnostic]
) -> tuple[str, ...]:
    names = tuple(name for name, _ in fingers)
    for i, (name, span) in enumerate(fingers):
        if name in names[:i]:
            out.append(warning(f"finger '{name}' is listed twice in {kind}", span))
    return names


def parent_typo(span: ast.Span) -> Diagnostic:
    return error(
        "'parent elementary-gesture' does not close an elementary gesture",
        span,
        hint="did you mean 'parend'? (the printed paper reads 'parent' for 'parend')",
    )


def extra_parts(
    level: str,
    ids: list[tuple[str, ast.Span]],
    arms: list[ast.Span],
    out: list[Diagnostic],
) -> None:
    """A block has one id and names its arm once: every further one is an error."""
    for name, span in ids[1:]:
        out.append(error(f"a {level} has one id; '{name}' is a second", span))
    for span in arms[1:]:
        out.append(error(f"a {level} names its arm once", span))
