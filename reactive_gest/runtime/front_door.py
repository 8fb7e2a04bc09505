"""Where a listening socket meets the world: one rule for every bind, and whole messages
bounded at the door.

`listen` is how every socket of the service binds (the command socket, the broker's two
ports): the endpoint passes `check_bind` (off loopback only with CURVE) and, for an ipc
path, an `IpcClaim`. Without CURVE the ZeroMQ socket itself binds a private ipc path (in
a directory only this user may enter) and a `FrontDoor` listens on the public endpoint
instead. The door passes every byte both ways unchanged and reads the frame headers of
what each peer sends (`zmtp_frames.FrameCounter`): a message past its `MessageBound`
(bytes or frames), a command past its bound, or a stream that is not ZMTP 3 with NULL
closes that connection, and libzmq drops what it held of it. libzmq bounds only frames,
and keeps every frame of a message until the last: without the door, frames marked
"more" sent forever grow the service without bound.

With CURVE (the only way off loopback) the frames are sealed and the socket binds the
public endpoint itself: its peers are the holders of authorised keys.

Every door of a process runs on one thread of its own with its own event loop, so the
bytes it moves never wait for a tick of the engine, nor delay one.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import contextlib
import os
import shutil
import tempfile
import threading
from collections.abc import Coroutine
from typing import Any, TypeVar

import zmq

from .ipc_claim import IpcClaim, PathInUse
from .security import PublicBindError, check_bind
from .zmtp_frames import Cut, FrameCounter, MessageBound

#: Connections one door holds at once; past it a new one is closed at once.
MAX_CONNECTIONS = 1024
#: Bytes queued for one side before the other side is no longer read (flow control).
HIGH_WATER = 1 << 20
_T = TypeVar("_T")


class Listening:
    """A socket bound by `listen`: its public ``address``; `close` after the socket."""

    def __init__(self, address: str, claim: IpcClaim, door: FrontDoor | None) -> None:
        self.address = address
        self._claim = claim
        self.door = door

    def close(self) -> None:
        if self.door is not None:
            self.door.close()
        self._claim.release()


def listen(
    socket: zmq.Socket[Any], endpoint: str, *, secured: bool, bound: MessageBound
) -> Listening:
    """Bind ``socket`` for peers at ``endpoint``: behind a `FrontDoor` unless ``secured``
    or in-process. Raises `PublicBindError`, `PathInUse`, or `OSError` with the endpoint."""
    check_bind(endpoint, secured)
    claim = IpcClaim.take(endpoint)
    try:
        if secured or endpoint.startswith("inproc://"):
            socket.bind(endpoint)
            return Listening(socket.getsockopt_string(zmq.LAST_ENDPOINT), claim, None)
        door = FrontDoor(endpoint, bound)
        try:
            socket.bind(door.inside)
        except zmq.ZMQError:
            door.close()
            raise
        return Listening(door.address, claim, door)
    except (PublicBindError, PathInUse):
        claim.release()
        raise
    except (zmq.ZMQError, OSError) as exc:
        claim.release()
        raise OSError(f"cannot listen on {endpoint}: {exc}") from None


class FrontDoor:
    """Listen at ``endpoint`` (tcp on loopback, or ipc) and pass each connection on to
    the private ipc path `inside`, within ``bound``."""

    def __init__(self, endpoint: str, bound: MessageBound) -> None:
        self.bound = bound
        self._dir = tempfile.mkdtemp(prefix="rg-door-")  # mode 0700: this user only
        self._inner_path = os.path.join(self._dir, "socket")
        #: where the ZeroMQ socket binds
        self.inside = f"ipc://{self._inner_path}"
        #: connections closed for what they sent, and the last reason
        self.cut = 0
        self.last_cut = ""
        self._connections: set[_Outer] = set()
        self._server: asyncio.AbstractServer | None = None
        try:
            self.address = _DOOR_LOOP.run(self._open(endpoint))
        except BaseException:
            shutil.rmtree(self._dir, ignore_errors=True)
            raise

    async def _open(self, endpoint: str) -> str:
        loop = asyncio.get_running_loop()
        if endpoint.startswith("ipc://"):
            path = endpoint.removeprefix("ipc://")
            if path == "*":
                path = os.path.join(self._dir, "public")
            where = "\0" + path[1:] if path.startswith("@") else path
            self._server = await loop.create_unix_server(lambda: _Outer(self), where)
            return f"ipc://{path}"
        host, _, port = endpoint.removeprefix("tcp://").rpartition(":")
        host = host.strip("[]")
        host = "127.0.0.1" if host == "localhost" else host
        self._server = await loop.create_server(
            lambda: _Outer(self), host, 0 if port in ("*", "0") else int(port)
        )
        bound_port = self._server.sockets[0].getsockname()[1]
        return f"tcp://[{host}]:{bound_port}" if ":" in host else f"tcp://{host}:{bound_port}"

    def close(self) -> None:
        """Stop listening and close every connection."""
        with contextlib.suppress(RuntimeError, concurrent.futures.TimeoutError):
            _DOOR_LOOP.run(self._close())
        shutil.rmtree(self._dir, ignore_errors=True)

    async def _close(self) -> None:
        if self._server is not None:
            self._server.close()
        for connection in list(self._connections):
            connection.abort()

    def _refuse(self, reason: str) -> None:
        self.cut += 1
        self.last_cut = reason


class _Outer(asyncio.Protocol):
    """A peer's connection at the door; its bytes go on to an `_Inner` connection."""

    def __init__(self, door: FrontDoor) -> None:
        self.door = door
        self.counter = FrameCounter(door.bound)
        self.transport: asyncio.Transport | None = None
        self.inner: _Inner | None = None

    def connection_made(self, transport: asyncio.BaseTransport) -> None:
        assert isinstance(transport, asyncio.Transport)
        self.transport = transport
        if len(self.door._connections) >= MAX_CONNECTIONS:
            self.door._refuse(f"more than {MAX_CONNECTIONS} connections")
            transport.abort()
            return
        self.door._connections.add(self)
        transport.set_write_buffer_limits(high=HIGH_WATER)
        transport.pause_reading()  # until the inner connection is up
        self._connecting = asyncio.ensure_future(self._connect_inside())

    async def _connect_inside(self) -> None:
        loop = asyncio.get_running_loop()
        try:
            _, inner = await loop.create_unix_connection(
                lambda: _Inner(self), self.door._inner_path
            )
        except OSError:
            self.abort()
            return
        self.inner = inner
        if self.transport is not None and not self.transport.is_closing():
            self.transport.resume_reading()

    def data_received(self, data: bytes) -> None:
        try:
            self.counter.feed(data)
        except Cut as cut:
            self.door._refuse(str(cut))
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
        self.door._connections.discard(self)
        if self.inner is not None and self.inner.transport is not None:
            self.inner.transport.close()

    def abort(self) -> None:
        self.door._connections.discard(self)
        if self.transport is not None:
            self.transport.abort()
        if self.inner is not None and self.inner.transport is not None:
            self.inner.transport.abort()


class _Inner(asyncio.Protocol):
    """The door's connection to the ZeroMQ socket inside, for one `_Outer`."""

    def __init__(self, outer: _Outer) -> None:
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


class _DoorLoop:
    """The thread every door of this process runs on (started with the first door)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._pid = 0

    def run(self, coro: Coroutine[Any, Any, _T], timeout: float = 10.0) -> _T:
        """Run ``coro`` on the doors' loop and wait for its result."""
        return asyncio.run_coroutine_threadsafe(coro, self._running()).result(timeout)

    def _running(self) -> asyncio.AbstractEventLoop:
        with self._lock:
            if self._loop is None or self._pid != os.getpid():  # none yet, or forked
                loop = asyncio.new_event_loop()
                thread = threading.Thread(target=loop.run_forever, name="front-doors", daemon=True)
                thread.start()
                self._loop, self._pid = loop, os.getpid()
            return self._loop


_DOOR_LOOP = _DoorLoop()
