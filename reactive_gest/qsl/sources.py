"""Reading QSL files from disk: sizes bounded, bytes that are not UTF-8 located."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..files import UnreadableFile, read_bounded
from .diagnostics import Diagnostic, error, point_span

#: Larger files are refused before they are read: QSL parses at about 1 MB a second here,
#: and a command answers within a few seconds (a lexicon is a folder of files).
MAX_SOURCE_BYTES = 2 * 1024 * 1024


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


def read_file_bytes(path: str | Path, limit: int) -> bytes | Diagnostic:
    """A file's bytes (at most ``limit``), or the diagnostic that says why it could not
    be read."""
    name = str(path)
    try:
        return read_bounded(path, limit)
    except UnreadableFile as exc:
        return error(str(exc), point_span(name, 1, 1))
    except OSError as exc:
        return error(f"cannot read the file: {exc.strerror or exc}", point_span(name, 1, 1))


def read_text_file(path: str | Path, limit: int) -> SourceText:
    """A file's UTF-8 text, or the diagnostic that says why it could not be read."""
    data = read_file_bytes(path, limit)
    if isinstance(data, Diagnostic):
        return SourceText(str(path), None, (data,))
    return decode(data, str(path))


def read_source(path: str | Path) -> SourceText:
    """Read one QSL file, turning every way of failing into a diagnostic."""
    return read_text_file(path, MAX_SOURCE_BYTES)
