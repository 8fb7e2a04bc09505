"""Reading QSL files from disk: sizes bounded, bytes that are not UTF-8 located."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .diagnostics import Diagnostic, error, point_span

#: Larger files are refused before parsing (a lexicon of 10 MB reads in seconds).
MAX_SOURCE_BYTES = 64 * 1024 * 1024


@dataclass(frozen=True)
class SourceText:
    """A file's name for diagnostics and its text (None when it could not be read)."""

    name: str
    text: str | None
    diagnostics: tuple[Diagnostic, ...] = ()


def decode(data: bytes, name: str) -> SourceText:
    """Decode UTF-8 (a BOM is allowed); a bad byte is an error at its line and column."""
    try:
        return SourceText(name, data.decode("utf-8-sig"))
    except UnicodeDecodeError as exc:
        good = data[: exc.start].decode("utf-8", errors="replace")
        line = good.count("\n") + 1
        column = len(good) - (good.rfind("\n") + 1) + 1
        message = f"the file is not UTF-8 text (byte 0x{data[exc.start]:02x})"
        return SourceText(name, None, (error(message, point_span(name, line, column)),))


def read_source(path: str | Path) -> SourceText:
    """Read one file, turning every way of failing into a diagnostic."""
    name = str(path)
    where = point_span(name, 1, 1)
    try:
        p = Path(path)
        if p.is_dir():
            return SourceText(name, None, (error("is a folder, not a QSL file", where),))
        size = p.stat().st_size
        if size > MAX_SOURCE_BYTES:
            limit = MAX_SOURCE_BYTES // (1024 * 1024)
            return SourceText(
                name, None, (error(f"file too large ({size} bytes; limit {limit} MiB)", where),)
            )
        data = p.read_bytes()
    except OSError as exc:
        return SourceText(name, None, (error(f"cannot read the file: {exc.strerror}", where),))
    return decode(data, name)
