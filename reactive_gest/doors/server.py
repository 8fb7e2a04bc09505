"""The doors' process: each door a listening socket handed over by the engine's process,
each connection passed on, byte for byte both ways, to the private ipc path of the
ZeroMQ socket behind the door, within the door's `MessageBound`.

Run as ``python -m reactive_gest.doors.server FD``: FD is one end of a SOCK_SEQPACKET
socket pair, over which the engine sends its orders, one JSON record each:
``{"open": KEY, "inside": PATH, "bytes": N, "frames": N}`` with the listening socket
attached (SCM_RIGHTS), answered ``{"opened": KEY}`` once the door serves, and
``{"close": KEY}``, answered ``{"closed": KEY}`` once it no longer listens. The process
ends when the engine's end closes (the engine ended, or died): its doors close with it.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import signal
import socket
import sys
from typing import Any

from .frames import Cut, FrameCounter, MessageBound

#: Connections one door holds at once; past it a new one is closed at once.
MAX_CONNECTIONS = 1024
#: Bytes queued for one side before the other side is no longer read (flow control).
HIGH_WATER = 1 << 20
#: The longest order record.
MAX_ORDER = 4096


class Door:
    """One listening socket and its connections."""

    def __init__(self, listening: socket.socket, inside: str, bound: MessageBound) -> None:
        self.listening = listening
        self.inside = inside
        self.bound = bound
        self.connections: set[Outer] = set()
        self.server: asyncio.AbstractServer | None = None
        self.closed = False

    async def serve(self) -> None:
        loop = asyncio.get_running_loop()
        if self.closed:
            self.listening.close()
            return
        self.listening.setblocking(False)
        try:
            if self.listening.family == socket.AF_UNIX:
                server = await loop.create_unix_server(lambda: Outer(self), sock=self.listening)
            else:
                server = await loop.create_server(lambda: Outer(self), sock=self.listening)
        except (OSError, ValueError):  # closed before it could listen
            return
        self.server = server
        if self.closed:  # closed while it was being set up
            server.close()

    def close(self) -> None:
        """Stop listening (the socket is closed now) and close every connection."""
        self.closed = True
        if self.server is not None:  # (else `serve`, about to run or running, closes it)
            self.server.close()
        for connection in list(self.connections):
            connection.abort()


class Outer(asyncio.Protocol):
    """A peer's connection at the door; its bytes go on to an `Inner` connection."""

    def __init__(self, door: Door) -> None:
        self.door = door
        self.counter = FrameCounter(door.bound)
        self.transport: asyncio.Transport | None = None
        self.inner: Inner | None = None
        self._connecting: asyncio.Future[None] | None = None

    def connection_made(self, transport: asyncio.BaseTransport) -> None:
        assert isinstance(transport, asyncio.Transport)
        self.transport = transport
        if len(self.door.connections) >= MAX_CONNECTIONS:
            transport.abort()
            return
        self.door.connections.add(self)
        transport.set_write_buffer_limits(high=HIGH_WATER)
        transport.pause_reading()  # until the inner connection is up
        self._connecting = asyncio.ensure_future(self._connect_inside())

    async def _connect_inside(self) -> None:
        loop = asyncio.get_running_loop()
        try:
            _, inner = await loop.create_unix_connection(lambda: Inner(self), self.door.inside)
        except OSError:
            self.abort()
            return
        self.inner = inner
        if self.transport is not None and not self.transport.is_closing():
            self.transport.resume_reading()

    def data_received(self, data: bytes) -> None:
        try:
            self.counter.feed(data)
        except Cut:
            self.abort()
            return
        if self.inner is not None and self.inner.transport is not None:
            self.inner.transport.write(data)

    def pause_writing(self) -> None:  # the peer reads slowly: stop reading inside
        if self.inner is not None and self.inner.transport is not None:
            self.inner.transport.pause_reading()

    def resume_writing(self) -> None:
        if self.inner is not None and self.inner.transport is not None:
            self.inner.transport.resume_reading()

    def connection_lost(self, exc: Exception | None) -> None:
        self.door.connections.discard(self)
        if self.inner is not None and self.inner.transport is not None:
            self.inner.transport.close()

    def abort(self) -> None:
        self.door.connections.discard(self)
        if self.transport is not None:
            self.transport.abort()
        if self.inner is not None and self.inner.transport is not None:
            self.inner.transport.abort()


class Inner(asyncio.Protocol):
    """The door's connection to the ZeroMQ socket inside, for one `Outer`."""

    def __init__(self, outer: Outer) -> None:
        self.outer = outer
        self.transport: asyncio.Transport | None = None

    def connection_made(self, transport: asyncio.BaseTransport) -> None:
        assert isinstance(transport, asyncio.Transport)
        self.transport = transport
        transport.set_write_buffer_limits(high=HIGH_WATER)

    def data_received(self, data: bytes) -> None:
        outer = self.outer.transport
        if outer is not None and not outer.is_closing():
            outer.write(data)

    def pause_writing(self) -> None:  # the socket inside is behind: stop reading the peer
        if self.outer.transport is not None:
            self.outer.transport.pause_reading()

    def resume_writing(self) -> None:
        if self.outer.transport is not None and not self.outer.transport.is_closing():
            self.outer.transport.resume_reading()

    def connection_lost(self, exc: Exception | None) -> None:
        if self.outer.transport is not None:
            self.outer.transport.close()


async def serve(orders: socket.socket) -> None:
    """Follow the engine's ``orders`` until its end closes."""
    loop = asyncio.get_running_loop()
    doors: dict[int, Door] = {}
    ended: asyncio.Future[None] = loop.create_future()
    tasks: set[asyncio.Task[None]] = set()

    def take_order() -> None:
        try:
            data, fds, _, _ = socket.recv_fds(orders, MAX_ORDER, 1)
        except OSError:
            data, fds = b"", []
        if not data:
            if not ended.done():
                ended.set_result(None)
            return
        order: dict[str, Any] = json.loads(data)
        if "open" in order and fds:
            bound = MessageBound(order["bytes"], order["frames"])
            door = Door(socket.socket(fileno=fds[0]), order["inside"], bound)
            doors[order["open"]] = door
            task = loop.create_task(door.serve())
            tasks.add(task)
            task.add_done_callback(tasks.discard)
            task.add_done_callback(lambda _: answer({"opened": order["open"]}))
        elif "close" in order:
            closing = doors.pop(order["close"], None)
            if closing is not None:
                closing.close()
            answer({"closed": order["close"]})

    def answer(record: dict[str, int]) -> None:
        with contextlib.suppress(OSError):
            orders.send(json.dumps(record).encode())

    orders.setblocking(False)
    loop.add_reader(orders.fileno(), take_order)
    await ended
    for door in doors.values():
        door.close()


def main(argv: list[str]) -> int:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the engine's end closing ends this
    orders = socket.socket(fileno=int(argv[0]))
    asyncio.run(serve(orders))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
