"""One process per ipc path: a bind claims the path for as long as it holds it.

libzmq binds an ipc endpoint by unlinking whatever socket file is there and binding anew,
so a second service at the same path silently takes it over from the first; and it
leaves the file behind at exit. A claim holds an exclusive lock on ``PATH.lock`` (the
kernel drops it when the process ends, however it ends), refuses a path another process
holds, and removes the socket file and the lock when released.
"""

from __future__ import annotations

import contextlib
import fcntl
import os


class PathInUse(OSError):
    """An ipc path that another process is bound to."""


class IpcClaim:
    """``claim = IpcClaim.take(endpoint)`` before binding, ``claim.release()`` after closing
    (nothing to do for tcp, inproc, abstract or wildcard ipc endpoints)."""

    def __init__(self, path: str | None = None, fd: int | None = None) -> None:
        self._path, self._fd = path, fd

    @classmethod
    def take(cls, endpoint: str) -> IpcClaim:
        path = endpoint.removeprefix("ipc://")
        if path == endpoint or path.startswith("@") or path == "*":
            return cls()
        fd = os.open(f"{path}.lock", os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o600)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise PathInUse(f"{endpoint} is in use by another process") from None
        return cls(path, fd)

    def release(self) -> None:
        if self._fd is None or self._path is None:
            return
        for leftover in (self._path, f"{self._path}.lock"):
            with contextlib.suppress(FileNotFoundError):
                os.unlink(leftover)
        os.close(self._fd)
        self._fd = None
