"""The live service: one avatar's modules and the command gateway on a running clock.

``tcp://HOST:PORT`` puts the gateway at PORT and the broker at PORT + 1 (where modules
publish) and PORT + 2 (where modules and clients subscribe: the event, pose and system
streams); port 0 picks free ports. ``ipc://PATH`` puts the gateway at ``PATH.cmd`` and the
broker at ``PATH.in`` / ``PATH.out``. Anything but loopback or ipc needs CURVE keys.
"""

from __future__ import annotations

import asyncio
import re
import socket
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING

from ..avatar import Avatar
from ..runtime.address import AddressError, BrokerAddress
from ..runtime.clock import Clock, RealTimeClock
from ..runtime.engine import Engine
from ..runtime.module import Module
from ..runtime.security import check_bind
from .assembly import embedded_modules
from .curve import Curve
from .gateway import GatewayModule

if TYPE_CHECKING:
    from .web import WebModule

DEFAULT_BIND = "tcp://127.0.0.1:5570"
_TCP = re.compile(r"^tcp://(?P<host>[^:/]+|\[[0-9a-fA-F:]+\]):(?P<port>\d+)$")
#: Ticks run between two looks at whether to stop.
CHUNK = 10


@dataclass(frozen=True)
class Addresses:
    """Where a client sends commands, where it subscribes, and the broker for `run`."""

    commands: str
    streams: str
    broker: str
    #: the web viewer's page (`serve --web`), or ""
    web: str = ""


def free_port(host: str) -> int:
    """A TCP port nobody listens on now (a bind to port 0, released)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as s:
        s.bind((host.strip("[]"), 0))
        return int(s.getsockname()[1])


def plan(bind: str) -> tuple[str, str]:
    """The gateway's address and the broker's, from one ``--bind`` address."""
    if bind.startswith("ipc://"):
        BrokerAddress.parse(bind)
        return f"{bind}.cmd", bind
    m = _TCP.match(bind)
    if m is None:
        raise AddressError(f"bind address {bind!r} is not tcp://HOST:PORT or ipc://PATH")
    host, port = m["host"], int(m["port"])
    if port == 0:
        one, two, three = (free_port(host) for _ in range(3))
        return f"tcp://{host}:{one}", f"tcp://{host}:{two},tcp://{host}:{three}"
    if not 1 <= port <= 65533:
        raise AddressError(f"bind address {bind!r}: the port must be 1-65533 (it uses 3)")
    return bind, f"tcp://{host}:{port + 1}"


def security_for(bind: str, curve_keys: str | Path | None) -> Curve | None:
    """CURVE for this bind: required off loopback (every endpoint of a ``A,B`` list),
    used whenever keys are given."""
    if curve_keys is None:
        for endpoint in bind.split(","):
            check_bind(endpoint.strip(), secured=False)
        return None
    return Curve.from_folder(curve_keys, serving=True)


class Service:
    """``async with Service(avatar) as s: await s.serve(stop_event)``.

    ``bus`` overrides the broker's address (an ``inproc://`` bus when nothing outside the
    process needs it); ``web`` (``HOST:PORT``) serves the web viewer too."""

    def __init__(
        self,
        avatar: Avatar,
        bind: str | None = DEFAULT_BIND,
        *,
        clock: Clock | None = None,
        curve_keys: str | Path | None = None,
        extra: Sequence[Module] = (),
        bus: str | None = None,
        web: str | None = None,
    ) -> None:
        where = bind or "tcp://127.0.0.1:0"
        gateway_bind, broker = plan(where)
        broker = bus or broker
        self.security = security_for(where, curve_keys)
        gateway_security = security_for(where, curve_keys)
        self.gateway = GatewayModule(avatar, gateway_bind if bind else None, curve=gateway_security)
        self.gateway.roster = lambda: self.engine.coordinator.members
        self.gateway.lateness = lambda: self.clock.lateness()
        mods = embedded_modules(avatar)
        self.rtc = mods.rtc
        # the pose frame first (see EmbeddedModules), then commands, so that what the
        # gateway takes in reaches the RTC and the control loops in the same tick
        local: list[Module] = [mods.pose, self.gateway, mods.rtc, *mods.sms]
        self.web: WebModule | None = None
        if web is not None:
            from .web import WebModule  # aiohttp: only when a page is served

            self.web = WebModule(avatar, web, self.gateway)
            local.append(self.web)
        self.clock = clock or RealTimeClock(100.0)
        self.engine = Engine([*local, *extra], self.clock, broker=broker, security=self.security)
        self.addresses = Addresses("", "", "")

    async def __aenter__(self) -> Service:
        await self.engine.__aenter__()
        bus = self.engine.address
        page = self.web.address if self.web is not None else ""
        self.addresses = Addresses(self.gateway.address, bus.subscribe, str(bus), page)
        self.gateway.streams = bus.subscribe
        return self

    async def serve(self, stop: asyncio.Event) -> None:
        """Run the clock until ``stop`` is set."""
        while not stop.is_set():
            await self.engine.run(CHUNK)

    async def __aexit__(
        self, et: type[BaseException] | None, ev: BaseException | None, tb: TracebackType | None
    ) -> None:
        try:
            await self.engine.__aexit__(et, ev, tb)
        finally:
            self.clock.close()  # its timer fd (lateness can still be read)
