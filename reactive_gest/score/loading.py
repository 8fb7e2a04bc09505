"""Reading .score files from disk: sizes bounded, bytes that are not UTF-8 located."""

from __future__ import annotations

from pathlib import Path

from ..qsl.sources import SourceText, read_text_file
from .locate import SpanTable
from .model import Score
from .parser import MAX_SCORE_CHARS, ParsedScore, ScoreError, read_score

#: Larger files are refused before they are read (UTF-8 takes up to 4 bytes a character).
MAX_SCORE_BYTES = 4 * MAX_SCORE_CHARS


def read_score_text(path: str | Path) -> SourceText:
    """A file's text, or the diagnostic that says why it could not be read."""
    return read_text_file(path, MAX_SCORE_BYTES)


def read_score_file(path: str | Path, validate: bool = True) -> tuple[SourceText, ParsedScore]:
    """The file's text and what parsing it found; never raises on a user mistake."""
    src = read_score_text(path)
    if src.text is None:
        return src, ParsedScore(None, SpanTable(src.name), src.diagnostics)
    return src, read_score(src.text, src.name, validate)


def load_score(path: str | Path, validate: bool = True) -> Score:
    """The Score a .score file holds, or :class:`ScoreError` with every diagnostic."""
    _, parsed = read_score_file(path, validate)
    if not parsed.ok or parsed.score is None:
        raise ScoreError(parsed.diagnostics)
    return parsed.score
