"""Linux timer file descriptors through libc (Python 3.11 has no ``os.timerfd_*``).

A timer fd armed with an absolute CLOCK_MONOTONIC expiry becomes readable at that
instant with the kernel's high-resolution timers (microseconds), where an event loop's
own timeouts are rounded up to whole milliseconds by epoll. ``time.perf_counter`` reads
the same clock on Linux, so its values can be used as expiries directly.
"""

from __future__ import annotations

import ctypes
import math
import os
import sys
import time

CLOCK_MONOTONIC = 1
TFD_TIMER_ABSTIME = 1
TFD_NONBLOCK = 0o4000
TFD_CLOEXEC = 0o2000000


class _Timespec(ctypes.Structure):
    _fields_ = [("tv_sec", ctypes.c_long), ("tv_nsec", ctypes.c_long)]


class _Itimerspec(ctypes.Structure):
    _fields_ = [("it_interval", _Timespec), ("it_value", _Timespec)]


class TimerFdUnavailable(OSError):
    """No timer fd here: not Linux, no libc symbol, or perf_counter is another clock."""


def _libc() -> ctypes.CDLL:
    if not sys.platform.startswith("linux"):
        raise TimerFdUnavailable(f"timer fds are Linux only (this is {sys.platform})")
    if "CLOCK_MONOTONIC" not in time.get_clock_info("perf_counter").implementation:
        raise TimerFdUnavailable("time.perf_counter does not read CLOCK_MONOTONIC here")
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        create, settime = libc.timerfd_create, libc.timerfd_settime
    except (OSError, AttributeError) as exc:
        raise TimerFdUnavailable(f"libc has no timerfd_create: {exc}") from exc
    create.argtypes, create.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    settime.argtypes = [
        ctypes.c_int,
        ctypes.c_int,
        ctypes.POINTER(_Itimerspec),
        ctypes.POINTER(_Itimerspec),
    ]
    settime.restype = ctypes.c_int
    return libc


def _errno_error(call: str) -> OSError:
    err = ctypes.get_errno()
    return OSError(err, f"{call}: {os.strerror(err)}")


class TimerFd:
    """One non-blocking, close-on-exec CLOCK_MONOTONIC timer fd, armed one expiry at a time."""

    def __init__(self) -> None:
        self._lib = _libc()
        fd = self._lib.timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC)
        if fd < 0:
            raise TimerFdUnavailable(*_errno_error("timerfd_create").args)
        self.fd: int = fd
        self._spec = _Itimerspec()  # reused: arming allocates nothing
        self._spec_ref = ctypes.byref(self._spec)

    @property
    def closed(self) -> bool:
        return self.fd < 0

    def arm_at(self, when: float) -> None:
        """Expire once at ``when`` (perf_counter seconds), rounded up to the nanosecond.

        Rounding up keeps the expiry never before ``when``; one in the past expires at once.
        """
        ns = max(math.ceil(when * 1e9), 1)
        self._set(ns // 1_000_000_000, ns % 1_000_000_000)

    def disarm(self) -> None:
        self._set(0, 0, flags=0)

    def _set(self, sec: int, nsec: int, flags: int = TFD_TIMER_ABSTIME) -> None:
        if self.fd < 0:
            raise ValueError("the timer fd is closed")
        self._spec.it_value.tv_sec, self._spec.it_value.tv_nsec = sec, nsec
        if self._lib.timerfd_settime(self.fd, flags, self._spec_ref, None) != 0:
            raise _errno_error("timerfd_settime")

    def expirations(self) -> int:
        """Expirations since the last read (0 if none: the fd is non-blocking)."""
        try:
            data = os.read(self.fd, 8)
        except BlockingIOError:
            return 0
        return int.from_bytes(data, sys.byteorder)

    def close(self) -> None:
        if self.fd >= 0:
            fd, self.fd = self.fd, -1
            os.close(fd)
