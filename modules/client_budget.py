"""How many commands a second each client of the gateway may send.

One client sending status requests as fast as it can (thousands a second, each a few
hundred microseconds of work on the engine's loop) would hold the real-time clock back;
past its budget a client is answered ``busy`` at once (a few microseconds) until it slows
down. A token bucket per client: `RATE` a second on average, bursts of `BURST`.
"""

from __future__ import annotations

import time
from collections import OrderedDict

#: Commands a second a client may send on average, and at once.
RATE = 200.0
BURST = 50.0
#: Clients remembered at most (the least recently heard are forgotten first).
MAX_CLIENTS = 4096


class ClientBudget:
    """``budget.allows(client_id)``: whether this client may send a command now."""

    def __init__(self, rate: float = RATE, burst: float = BURST) -> None:
        self.rate, self.burst = rate, burst
        self._tokens: OrderedDict[bytes, tuple[float, float]] = OrderedDict()

    def allows(self, client: bytes, now: float | None = None) -> bool:
        now = time.monotonic() if now is None else now
        tokens, then = self._tokens.pop(client, (self.burst, now))
        tokens = min(self.burst, tokens + (now - then) * self.rate)
        allowed = tokens >= 1.0
        self._tokens[client] = (tokens - 1.0 if allowed else tokens, now)
        if len(self._tokens) > MAX_CLIENTS:
            self._tokens.popitem(last=False)
        return allowed
