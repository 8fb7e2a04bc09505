"""Knowing when a fresh connection works: a module's probe must come back to it.

ZeroMQ connects in the background and a PUB drops what it sends before the connection
(and the subscriptions behind it) are up. The broker forwards everything it receives and
filters at its XPUB side; subscriptions travel over one pipe in order, so when a probe
sent after subscribing comes back, every earlier subscription is in place too.
"""

from __future__ import annotations

import time

from reactive_gest.protocols import topics
from reactive_gest.protocols.control import Probe

from .bus import Endpoint
from .errors import JoinFailed

PROBE_INTERVAL = 0.005


async def wire(
    endpoint: Endpoint, subscriptions: tuple[str, ...], timeout: float, where: str
) -> None:
    """Subscribe, then probe until the probe returns; `JoinFailed` after ``timeout`` s."""
    for topic in subscriptions:
        endpoint.subscribe(topic)
    mine = topics.probe(endpoint.name)
    endpoint.subscribe(mine)
    deadline = time.monotonic() + timeout
    n = 0
    while time.monotonic() < deadline:
        endpoint.publish(mine, Probe(src=endpoint.name, n=n), count=False)
        n += 1
        for incoming in await endpoint.receive(timeout=PROBE_INTERVAL):
            if incoming.topic == mine:
                return
    raise JoinFailed(
        f"{endpoint.name!r} could not reach the broker at {where} within "
        f"{timeout:g} s (is it running?)"
    )
