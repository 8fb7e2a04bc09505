"""Where a listening socket meets the world: one rule for every bind, and whole messages
bounded at the door.

`listen` is how every socket of the service binds (the command socket, the broker's two
ports): the endpoint passes `check_bind` (off loopback only with CURVE) and, for an ipc
path, an `IpcClaim`. Without CURVE the ZeroMQ socket itself binds a private ipc path (in
a directory only this user may enter) and a `FrontDoor` listens on the public endpoint
instead. The door passes every byte both ways unchanged and reads the frame headers of
what each peer sends (`doors.frames.FrameCounter`): a message past its `MessageBound`
(bytes or frames), a command past its bound, or a stream that is not ZMTP 3 with NULL
closes that connection, and libzmq drops what it held of it. libzmq bounds only frames,
and keeps every frame of a message until the last: without the door, frames marked
"more" sent forever grow the service without bound.

With CURVE (the only way off loopback) the frames are sealed and the socket binds the
public endpoint itself: its peers are the holders of authorised keys.

The doors run in a process of their own (`reactive_gest.doors.server`), started with
the first door and ended with this one: on the engine's event loop, a door forwarded
each pose to a subscriber only after the rest of the tick's work (1.9 ms at the median
instead of 0.6), and on a thread of the engine's process it waited for the interpreter's
lock as long. The listening socket is bound here (its errors raised here) and handed
over; a connection that comes before the doors' process takes it waits in the kernel's
backlog.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import socket
import stat
import subprocess
import sys
import tempfile
import threading
import time
from typing import Any

import zmq

from ..doors.frames import MessageBound
from ..doors.server import MAX_ORDER
from .ipc_claim import IpcClaim
from .security import check_bind

#: Connections the kernel may hold for a door before the doors' process takes them.
BACKLOG = 128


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
    zsocket: zmq.Socket[Any], endpoint: str, *, secured: bool, bound: MessageBound
) -> Listening:
    """Bind ``zsocket`` for peers at ``endpoint``: behind a `FrontDoor` unless ``secured``
    or in-process. Raises `PublicBindError`, `PathInUse` (before anything is bound), or
    `OSError` with the endpoint."""
    check_bind(endpoint, secured)
    claim = IpcClaim.take(endpoint)
    try:
        if secured or endpoint.startswith("inproc://"):
            zsocket.bind(endpoint)
            return Listening(zsocket.getsockopt_string(zmq.LAST_ENDPOINT), claim, None)
        door = FrontDoor(endpoint, bound)
        try:
            zsocket.bind(door.inside)
        except zmq.ZMQError:
            door.close()
            raise
        return Listening(door.address, claim, door)
    except (zmq.ZMQError, OSError) as exc:
        claim.release()
        raise OSError(f"cannot listen on {endpoint}: {exc}") from None


class FrontDoor:
    """Listen at ``endpoint`` (tcp on loopback, or ipc) and pass each connection on to
    the private ipc path `inside`, within ``bound``."""

    def __init__(self, endpoint: str, bound: MessageBound) -> None:
        self._dir = tempfile.mkdtemp(prefix="rg-door-")  # mode 0700: this user only
        #: where the ZeroMQ socket binds
        self.inside = f"ipc://{os.path.join(self._dir, 'socket')}"
        try:
            listening, self.address = _bind(endpoint, self._dir)
            try:
                self._key = _DOORS.open(listening, self.inside.removeprefix("ipc://"), bound)
            finally:
                listening.close()  # the doors' process holds it now
        except BaseException:
            shutil.rmtree(self._dir, ignore_errors=True)
            raise

    def close(self) -> None:
        """Stop listening and close every connection (once the doors' process says so)."""
        _DOORS.close(self._key)
        shutil.rmtree(self._dir, ignore_errors=True)


def _bind(endpoint: str, private_dir: str) -> tuple[socket.socket, str]:
    """A listening socket at ``endpoint`` and its address as a ZeroMQ endpoint."""
    if endpoint.startswith("ipc://"):
        path = endpoint.removeprefix("ipc://")
        if path == "*":
            path = os.path.join(private_dir, "public")
        listening = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            if path.startswith("@"):
                listening.bind("\0" + path[1:])
            else:
                with contextlib.suppress(FileNotFoundError):  # left behind (the path is claimed)
                    if stat.S_ISSOCK(os.stat(path).st_mode):
                        os.unlink(path)
                listening.bind(path)
            listening.listen(BACKLOG)
        except OSError:
            listening.close()
            raise
        return listening, f"ipc://{path}"
    host, _, port = endpoint.removeprefix("tcp://").rpartition(":")
    host = host.strip("[]")
    host = "127.0.0.1" if host == "localhost" else host
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    listening = socket.socket(family, socket.SOCK_STREAM)
    try:
        listening.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        listening.bind((host, 0 if port in ("*", "0") else int(port)))
        listening.listen(BACKLOG)
    except (OSError, ValueError):
        listening.close()
        raise
    listening.setblocking(False)
    bound_port = listening.getsockname()[1]
    return listening, (
        f"tcp://[{host}]:{bound_port}" if ":" in host else f"tcp://{host}:{bound_port}"
    )


class _DoorsProcess:
    """The doors' process of this one (started with the first door, again after a fork
    or if it died), and the orders sent to it."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._orders: socket.socket | None = None
        self._proc: subprocess.Popen[bytes] | None = None
        self._pid = 0
        self._next = 0

    def open(self, listening: socket.socket, inside: str, bound: MessageBound) -> int:
        """Hand ``listening`` over as a new door, and wait until it serves; its key.
        (So an address that is printed or returned is served, not only listened at.)"""
        with self._lock:
            orders = self._running()
            key = self._next = self._next + 1
            order = {"open": key, "inside": inside, "bytes": bound.bytes, "frames": bound.frames}
            socket.send_fds(orders, [json.dumps(order).encode()], [listening.fileno()])
            if not _answered(orders, "opened", key, OPEN_WAIT):
                raise OSError(f"the doors' process did not take the door within {OPEN_WAIT:g} s")
            return key

    def close(self, key: int) -> None:
        """Close door ``key`` and wait (a while) until the process has."""
        with self._lock:
            orders = self._orders
            if orders is None or self._pid != os.getpid():
                return
            with contextlib.suppress(OSError):
                orders.send(json.dumps({"close": key}).encode())
                _answered(orders, "closed", key, CLOSE_WAIT)

    def _running(self) -> socket.socket:
        alive = self._proc is not None and self._proc.poll() is None
        if self._orders is not None and alive and self._pid == os.getpid():
            return self._orders
        ours, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
        self._proc = subprocess.Popen(
            [sys.executable, "-m", "reactive_gest.doors.server", str(theirs.fileno())],
            pass_fds=[theirs.fileno()],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
        )
        theirs.close()
        self._orders, self._pid = ours, os.getpid()
        return ours


def _answered(orders: socket.socket, what: str, key: int, timeout: float) -> bool:
    """Whether the doors' process answers ``{what: key}`` within ``timeout`` s (records
    left from an earlier wait that gave up are skipped)."""
    deadline = time.monotonic() + timeout
    try:
        while (left := deadline - time.monotonic()) > 0:
            orders.settimeout(left)
            record = orders.recv(MAX_ORDER)
            if not record:
                return False
            if json.loads(record).get(what) == key:
                return True
    except (OSError, ValueError):
        pass
    return False


#: Seconds a new door waits for the doors' process to serve it (it may be starting).
OPEN_WAIT = 30.0
#: Seconds a door's close waits for the doors' process to confirm it.
CLOSE_WAIT = 2.0
_DOORS = _DoorsProcess()
