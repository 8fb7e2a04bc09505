"""The gateway's book of requests: ids, play order and when each is expected to start.

It mirrors the RTC's queue (the RTC is told the same thing in the same order) and learns
from the event stream when a request really started and ended, so that a reply can say
at once when a new command will start: right now (`now`, or nothing playing), when what
plays is expected to end plus everything queued before it (`queue`), or when request
``after`` is expected to end (`after`). Pure: no sockets, no clock of its own.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from typing import Literal

#: Requests waiting behind the one that plays; more are refused (reason ``busy``).
MAX_PENDING = 64
#: Finished requests remembered (for ``after`` and for late events).
MAX_HISTORY = 4096

State = Literal["queued", "playing", "done"]


class BookError(ValueError):
    """A command the book refuses; ``reason`` is the error reply's reason."""

    def __init__(self, reason: Literal["busy", "unknown-id"], message: str) -> None:
        super().__init__(message)
        self.reason = reason


@dataclass
class Entry:
    request_id: int
    root: str
    duration: float
    state: State = "queued"
    started: float | None = None
    ended: float | None = None


class Book:
    """Every request the gateway has issued, pending ones in play order."""

    def __init__(self, max_pending: int = MAX_PENDING) -> None:
        self.max_pending = max_pending
        self.next_id = 1
        self.pending: list[Entry] = []
        self.history: OrderedDict[int, Entry] = OrderedDict()

    def starts(self, now: float) -> dict[int, float]:
        """The expected start of every pending request, in play order."""
        out: dict[int, float] = {}
        cursor = now
        for e in self.pending:
            if e.state == "playing" and e.started is not None:
                out[e.request_id] = e.started
                cursor = max(now, e.started + e.duration)
            else:
                out[e.request_id] = cursor
                cursor += e.duration
        return out

    def check(self, mode: str, after: int | None) -> None:
        """Raise `BookError` when a command in ``mode`` cannot be taken now."""
        if mode != "now" and len(self.pending) > self.max_pending:
            raise BookError("busy", f"{len(self.pending)} requests already wait; try later")
        if mode == "after":
            if after is None:
                raise BookError("unknown-id", "mode 'after' needs the request id to follow")
            if not 1 <= after < self.next_id:
                raise BookError("unknown-id", f"no request {after} was issued")

    def place(self, mode: str, after: int | None, root: str, duration: float, now: float) -> Entry:
        """Issue a request id and put it where the RTC will (see the module docstring)."""
        self.check(mode, after)
        entry = Entry(self.next_id, root, max(duration, 0.0))
        self.next_id += 1
        if mode == "now":
            self.cancel_all(now)
            self.pending.append(entry)
        elif mode == "after":
            self.pending.insert(self._behind(after), entry)
        else:
            self.pending.append(entry)
        self.history[entry.request_id] = entry
        while len(self.history) > MAX_HISTORY:
            self.history.popitem(last=False)
        return entry

    def _behind(self, after: int | None) -> int:
        for i, e in enumerate(self.pending):
            if e.request_id == after:
                return i + 1
        return len(self.pending)

    def cancel_all(self, now: float) -> None:
        """What `interrupt` (and `now`) do: nothing pending any more."""
        for e in self.pending:
            e.state, e.ended = "done", now
        self.pending.clear()

    def started(self, request_id: int, root: str, t: float) -> None:
        e = self.history.get(request_id)
        if e is not None and e.root == root and e.state == "queued":
            e.state, e.started = "playing", t

    def ended(self, request_id: int, root: str, t: float) -> None:
        e = self.history.get(request_id)
        if e is None or e.root != root:
            return
        e.state, e.ended = "done", t
        if e in self.pending:
            self.pending.remove(e)

    def playing(self) -> list[int]:
        return [e.request_id for e in self.pending if e.state == "playing"]

    def queued(self) -> list[int]:
        return [e.request_id for e in self.pending if e.state == "queued"]
