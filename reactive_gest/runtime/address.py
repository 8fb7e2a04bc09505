"""Where the broker listens: one address for publishers, one for subscribers.

A single base address names both, so a module needs one ``--broker`` argument:
``inproc://N`` and ``ipc://PATH`` get ``.in`` / ``.out`` suffixes, ``tcp://HOST:PORT``
uses PORT (publishers) and PORT + 1 (subscribers); ``tcp://HOST:*`` (or port 0) lets the
broker pick two free ports (its ``address`` then says which). Two explicit endpoints may also be
given as ``PUBLISH,SUBSCRIBE`` (what `str` of an address gives back).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

_TCP = re.compile(r"^tcp://(?P<host>[^:/]+|\[[0-9a-fA-F:]+\]):(?P<port>\d+|\*)$")
MAX_IPC_PATH = 100


def wants_ipv6(address: str) -> int:
    """1 when ``address`` names an IPv6 host (``tcp://[::1]:P``): libzmq refuses those
    unless its IPV6 option is on, and with it on names an IPv4 bind ``::ffff:...``."""
    return int("[" in address)


class AddressError(ValueError):
    """A broker address that cannot be used."""


@dataclass(frozen=True, slots=True)
class BrokerAddress:
    """``publish``: where PUB sockets connect (XSUB); ``subscribe``: where SUBs connect."""

    publish: str
    subscribe: str

    @classmethod
    def parse(cls, base: str) -> BrokerAddress:
        """The two endpoints for a base address (see the module docstring)."""
        if "," in base:
            publish, _, subscribe = base.partition(",")
            one, two = cls.parse(publish), cls.parse(subscribe)
            return cls(one.publish, two.publish)
        if base.startswith(("inproc://", "ipc://")):
            scheme, _, rest = base.partition("://")
            if not rest:
                raise AddressError(f"broker address {base!r} has no name after '{scheme}://'")
            if scheme == "ipc" and len(rest) + 4 > MAX_IPC_PATH:
                raise AddressError(
                    f"ipc path {rest!r} is too long ({len(rest)} chars; keep it under "
                    f"{MAX_IPC_PATH - 4}): use a shorter folder"
                )
            return cls(f"{base}.in", f"{base}.out")
        m = _TCP.match(base)
        if m and m["port"] in ("*", "0"):
            anywhere = f"tcp://{m['host']}:*"
            return cls(anywhere, anywhere)
        if m:
            port = int(m["port"])
            if not 1 <= port <= 65534:
                raise AddressError(f"broker address {base!r}: port must be 1-65534")
            return cls(base, f"tcp://{m['host']}:{port + 1}")
        raise AddressError(
            f"broker address {base!r} is not inproc://NAME, ipc://PATH or tcp://HOST:PORT"
        )

    def __str__(self) -> str:
        return f"{self.publish},{self.subscribe}"
