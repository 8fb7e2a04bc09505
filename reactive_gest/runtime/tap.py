"""A tap: the messages on some topics as they arrive, for a program that embeds an engine.

A tap is not a module: it takes no part in the tick barrier and sees messages as soon as
they arrive (under the virtual clock too). Use it to watch events or poses from the code
that drives the engine: ``async with engine.tap("event") as events: ...``.
"""

from __future__ import annotations

from collections import deque
from types import TracebackType

from reactive_gest.protocols.topics import CONTROL_PREFIX, matches_any

from .bus import Endpoint, Incoming
from .wiring import wire


class Tap:
    """An async iterator over `Incoming` messages on ``subscriptions``."""

    def __init__(
        self, endpoint: Endpoint, subscriptions: tuple[str, ...], where: str, timeout: float = 10.0
    ) -> None:
        self._ep, self._subs, self._where, self._timeout = endpoint, subscriptions, where, timeout
        self._queue: deque[Incoming] = deque()

    async def __aenter__(self) -> Tap:
        await wire(self._ep, self._subs, self._timeout, self._where)
        return self

    async def __aexit__(
        self, et: type[BaseException] | None, ev: BaseException | None, tb: TracebackType | None
    ) -> None:
        self._ep.close()

    def __aiter__(self) -> Tap:
        return self

    async def __anext__(self) -> Incoming:
        while not self._queue:
            self._queue.extend(i for i in await self._ep.receive() if self._wanted(i.topic))
        return self._queue.popleft()

    async def get(self, timeout: float) -> Incoming | None:
        """The next message, or None after ``timeout`` seconds."""
        if not self._queue:
            batch = await self._ep.receive(timeout=timeout)
            self._queue.extend(i for i in batch if self._wanted(i.topic))
        return self._queue.popleft() if self._queue else None

    def _wanted(self, topic: str) -> bool:
        return not topic.startswith(CONTROL_PREFIX) and matches_any(self._subs, topic)
