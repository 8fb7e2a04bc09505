"""What the runtime asks of a socket security scheme (CURVE, in `modules.curve`).

The broker's sockets are servers, every endpoint's are clients; `close` runs before the
ZeroMQ context ends (an authenticator thread holds a socket on it).
"""

from __future__ import annotations

from typing import Any, Protocol

import zmq


class SocketSecurity(Protocol):
    def server(self, socket: zmq.Socket[Any]) -> None:
        """Make ``socket`` (before it binds) accept only authorised peers."""

    def client(self, socket: zmq.Socket[Any]) -> None:
        """Give ``socket`` (before it connects) the keys that let it in."""

    def close(self) -> None:
        """Stop whatever `server` started."""
