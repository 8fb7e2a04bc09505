"""Positioned errors and warnings, printed the way compilers print them.

Every user mistake becomes a :class:`Diagnostic`; the only exception the QSL layer lets
escape is :class:`QslError`, which carries them all.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

from .ast import Position, Span

Severity = Literal["error", "warning"]

#: Shown source lines are cut to this width around the caret.
_MAX_SHOWN = 120


@dataclass(frozen=True)
class Diagnostic:
    """One message about one place in a source."""

    severity: Severity
    message: str
    span: Span
    hint: str | None = None
    related: tuple[tuple[str, Span], ...] = ()

    @property
    def is_error(self) -> bool:
        return self.severity == "error"

    def headline(self) -> str:
        return f"{self.span}: {self.severity}: {self.message}"


class QslError(Exception):
    """Raised when a source has errors; holds every diagnostic found (warnings too)."""

    def __init__(self, diagnostics: Sequence[Diagnostic]) -> None:
        self.diagnostics = tuple(diagnostics)
        errors = [d for d in self.diagnostics if d.is_error] or list(self.diagnostics)
        super().__init__(errors[0].headline() if errors else "QSL error")


def error(
    message: str,
    span: Span,
    hint: str | None = None,
    related: tuple[tuple[str, Span], ...] = (),
) -> Diagnostic:
    return Diagnostic("error", message, span, hint, related)


def warning(message: str, span: Span, hint: str | None = None) -> Diagnostic:
    return Diagnostic("warning", message, span, hint)


def did_you_mean(word: str, choices: Iterable[str]) -> str | None:
    """A hint naming the closest choice, or None when nothing is close."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else None


def point_span(source: str, line: int, column: int, length: int = 1) -> Span:
    return Span(source, Position(line, column), Position(line, column + max(length, 1)))


def render(diagnostic: Diagnostic, text: str | None) -> str:
    """``path:line:col: severity: message``, the source line, a caret and the hints."""
    out = [diagnostic.headline()]
    out += _excerpt(diagnostic.span, text)
    for label, span in diagnostic.related:
        out.append(f"  note: {label} at {span}")
    if diagnostic.hint:
        out.append(f"  hint: {diagnostic.hint}")
    return "\n".join(out)


@lru_cache(maxsize=2)
def lines_of(text: str) -> tuple[str, ...]:
    """A text's lines, split once however many diagnostics quote it."""
    return tuple(text.splitlines())


def _excerpt(span: Span, text: str | None) -> list[str]:
    if text is None:
        return []
    lines = lines_of(text)
    if not 1 <= span.start.line <= len(lines):
        return []
    line = lines[span.start.line - 1].expandtabs(1)
    col = span.start.column - 1
    width = span.end.column - span.start.column if span.end.line == span.start.line else 1
    width = max(1, min(width, len(line) - col)) if col < len(line) else 1
    offset = max(0, col - _MAX_SHOWN // 2) if len(line) > _MAX_SHOWN else 0
    shown = line[offset : offset + _MAX_SHOWN]
    shown = "".join(ch if ch.isprintable() else "?" for ch in shown)
    gutter = f"{span.start.line:>5} | "
    caret = " " * (col - offset) + "^" + "~" * (min(width, _MAX_SHOWN) - 1)
    return [gutter + shown, " " * (len(gutter) - 2) + "| " + caret]
