"""Reading users' files: regular files only, and never more than a bound.

A path given on the command line may be a device (``/dev/zero`` never ends), a FIFO (an
open waits for a writer), or a file whose header claims more than it holds: each reader
goes through here before it allocates anything.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path


class UnreadableFile(ValueError):
    """A path that is not a regular file, or one larger than the reader's bound."""


def read_bounded(path: str | Path, limit: int) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes: a folder, a device, a pipe
    or a socket is refused before any read (a FIFO is opened without waiting for a
    writer), and a file never costs more than ``limit`` bytes of memory, even one that
    grows while it is read. `OSError` or `UnreadableFile` says why not."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    try:
        _check_fd(fd, limit)
        chunks, size = [], 0
        while chunk := os.read(fd, min(1 << 20, limit + 1 - size)):
            chunks.append(chunk)
            size += len(chunk)
            if size > limit:
                raise UnreadableFile(_too_large(size, limit))
        return b"".join(chunks)
    finally:
        os.close(fd)


def _check_fd(fd: int, limit: int) -> None:
    st = os.fstat(fd)
    if stat.S_ISDIR(st.st_mode):
        raise UnreadableFile("is a folder, not a file")
    if not stat.S_ISREG(st.st_mode):
        raise UnreadableFile("is not a regular file (a device, a pipe or a socket)")
    if st.st_size > limit:
        raise UnreadableFile(_too_large(st.st_size, limit))


def _too_large(size: int, limit: int) -> str:
    return f"file too large ({size} bytes; limit {limit / (1024 * 1024):g} MiB)"


def check_regular(path: str | Path, limit: int) -> None:
    """Raise `UnreadableFile` (or `OSError`) unless ``path`` is a regular file of at most
    ``limit`` bytes (for readers that open the file themselves, such as zip archives)."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    try:
        _check_fd(fd, limit)
    finally:
        os.close(fd)
