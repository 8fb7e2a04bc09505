"""What the runtime asks of a socket security scheme (CURVE, in `modules.curve`), and the
one rule every listening socket obeys: off this machine only with security.

The broker's sockets are servers, every endpoint's are clients; `close` runs before the
ZeroMQ context ends (an authenticator thread holds a socket on it).
"""

from __future__ import annotations

import ipaddress
from typing import Any, Protocol

import zmq


class PublicBindError(ValueError):
    """A socket asked to listen beyond loopback without security."""


def is_loopback(address: str) -> bool:
    """Whether a ZeroMQ address stays on this machine (ipc, inproc, 127/8, ::1, localhost)."""
    if not address.startswith("tcp://"):
        return address.startswith(("ipc://", "inproc://"))
    return is_loopback_host(address[len("tcp://") :].rpartition(":")[0].strip("[]"))


def is_loopback_host(host: str) -> bool:
    """Whether a host name or address is this machine's loopback (127/8, ::1, localhost)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def check_bind(endpoint: str, secured: bool) -> str:
    """``endpoint`` if a socket may listen there (loopback, or ``secured``), else raise
    `PublicBindError`. Called at every bind, so no command or caller can skip it."""
    if secured or is_loopback(endpoint):
        return endpoint
    raise PublicBindError(
        f"{endpoint} is not a loopback address: give --curve-keys DIR "
        "(make them with 'reactive-gest keys DIR')"
    )


class SocketSecurity(Protocol):
    def server(self, socket: zmq.Socket[Any]) -> None:
        """Make ``socket`` (before it binds) accept only authorised peers."""

    def client(self, socket: zmq.Socket[Any]) -> None:
        """Give ``socket`` (before it connects) the keys that let it in."""

    def close(self) -> None:
        """Stop whatever `server` started."""
