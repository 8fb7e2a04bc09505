"""Reading .score files from disk: sizes bounded, bytes that are not UTF-8 located."""

from __future__ import annotations

from pathlib import Path

from ..qsl.diagnostics import error, point_span
from ..qsl.sources import SourceText, decode
from .locate import SpanTable
from .model import Score
from .parser import MAX_SCORE_CHARS, ParsedScore, ScoreError, read_score

#: Larger files are refused before they are read (UTF-8 takes up to 4 bytes a character).
MAX_SCORE_BYTES = 4 * MAX_SCORE_CHARS


def read_score_text(path: str | Path) -> SourceText:
    """A file's text, or the diagnostic that says why it could not be read."""
    name = str(path)
    where = point_span(name, 1, 1)
    try:
        p = Path(path)
        if p.is_dir():
            return SourceText(name, None, (error("is a folder, not a .score file", where),))
        size = p.stat().st_size
        if size > MAX_SCORE_BYTES:
            limit = MAX_SCORE_BYTES // (1024 * 1024)
            message = f"file too large ({size} bytes; limit {limit} MiB)"
            return SourceText(name, None, (error(message, where),))
        data = p.read_bytes()
    except OSError as exc:
        return SourceText(name, None, (error(f"cannot read the file: {exc.strerror}", where),))
    return decode(data, name)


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
