"""ZeroMQ CURVE keys: required to listen anywhere but loopback.

A key folder holds the server's pair (``server.key``, ``server.key_secret``), one client
pair (``client.key``, ``client.key_secret``) and ``authorized/``, the public keys of the
clients allowed in (`make_keys` puts the client's there). A client whose public key is not
in ``authorized/`` completes no handshake and gets nothing.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import zmq
import zmq.auth
from zmq.auth.thread import ThreadAuthenticator

from reactive_gest.runtime.security import PublicBindError, is_loopback

__all__ = [
    "Curve",
    "CurveError",
    "CurveKeys",
    "PublicBindError",
    "is_loopback",
    "load_keys",
    "make_keys",
]


class CurveError(ValueError):
    """A key folder that cannot be used, or a public bind without one."""


@dataclass(frozen=True)
class CurveKeys:
    """The keys a server or a client needs (z85 bytes) and where the allowed clients are."""

    public: bytes
    secret: bytes
    server_public: bytes
    authorized: Path


def make_keys(folder: str | Path) -> list[Path]:
    """Create the server and client pairs and authorise the client; the files written."""
    root = Path(folder)
    if (root / "server.key_secret").exists():
        raise CurveError(f"{root}: keys exist already (remove them to make new ones)")
    auth = root / "authorized"
    auth.mkdir(parents=True, exist_ok=True)
    server = zmq.auth.create_certificates(str(root), "server")
    client = zmq.auth.create_certificates(str(root), "client")
    shutil.copy(client[0], auth / "client.key")
    for secret in (server[1], client[1]):
        Path(secret).chmod(0o600)
    return [Path(p) for p in (*server, *client)] + [auth / "client.key"]


def load_keys(folder: str | Path, role: str) -> CurveKeys:
    """The ``server`` or ``client`` keys of a folder, with a clear error if one is missing."""
    root = Path(folder)
    try:
        public, secret = zmq.auth.load_certificate(str(root / f"{role}.key_secret"))
        server_public, _ = zmq.auth.load_certificate(str(root / "server.key"))
    except (OSError, ValueError) as exc:
        raise CurveError(
            f"{root}: cannot read the {role} keys ({exc}); make them with "
            f"'reactive-gest keys {root}'"
        ) from None
    if secret is None:
        raise CurveError(f"{root}/{role}.key_secret holds no secret key")
    return CurveKeys(public, secret, server_public, root / "authorized")


class Curve:
    """CURVE on a socket (`reactive_gest.runtime.security.SocketSecurity`): servers let in
    only the authorised clients (one authenticator per ZeroMQ context), clients use the
    folder's client pair."""

    def __init__(self, server: CurveKeys | None, client: CurveKeys | None) -> None:
        self.server_keys, self.client_keys = server, client
        self._auths: dict[int, ThreadAuthenticator] = {}

    @classmethod
    def from_folder(cls, folder: str | Path, *, serving: bool) -> Curve:
        """The client keys of ``folder``, and its server keys too when ``serving``."""
        server = load_keys(folder, "server") if serving else None
        return cls(server, load_keys(folder, "client"))

    def server(self, socket: zmq.Socket[Any]) -> None:
        keys = self.server_keys
        if keys is None:
            raise CurveError("these CURVE keys cannot serve: the server's secret key is missing")
        ctx: Any = socket.context
        if ctx.underlying not in self._auths:
            auth = ThreadAuthenticator(zmq.Context.shadow(ctx.underlying))
            auth.start()
            auth.configure_curve(domain="*", location=str(keys.authorized))
            self._auths[ctx.underlying] = auth
        socket.curve_secretkey = keys.secret
        socket.curve_publickey = keys.public
        socket.curve_server = True

    def client(self, socket: zmq.Socket[Any]) -> None:
        keys = self.client_keys
        if keys is None:
            raise CurveError("these CURVE keys hold no client pair")
        socket.curve_secretkey = keys.secret
        socket.curve_publickey = keys.public
        socket.curve_serverkey = keys.server_public

    def close(self) -> None:
        for auth in self._auths.values():
            auth.stop()
        self._auths.clear()
