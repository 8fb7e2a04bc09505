"""The base class of every reactive module: subscriptions, publications and four hooks.

A module is written once and runs under either clock, in the engine's process or in its
own. The runtime calls its hooks one at a time (never two at once), so a module needs no
locks. Under the virtual clock, the messages published during tick k are handed to
`on_message` at the start of tick k + 1, sorted by (publisher, sequence number), before
`on_tick`; under the real clock, they are handed over as they arrive.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar

from reactive_gest.protocols.topics import CONTROL_PREFIX, check_topic

from .clock import Tick

Publisher = Callable[[str, Any], bool]
#: A `Module.sleep_until` that only a message ends.
UNTIL_MESSAGE = 2**62


class Module:
    """Subclass, set ``subscriptions`` and override the hooks you need."""

    #: Topics this module receives (a topic also matches its dotted children).
    subscriptions: ClassVar[tuple[str, ...]] = ()
    #: Whether `on_tick` is called each tick (a purely reactive module may say False).
    receives_ticks: ClassVar[bool] = True

    def __init__(self, name: str) -> None:
        if check_topic(name).startswith(CONTROL_PREFIX) or name == "engine":
            raise ValueError(f"module name {name!r} is reserved for the runtime")
        self.name = name
        self.tick = Tick(-1, 1.0)
        #: Whether the engine's clock is virtual (set by the runtime when the module joins):
        #: a module may then publish only from its hooks.
        self.virtual = True
        #: Under the virtual clock, the runtime may leave out `on_tick` before tick
        #: ``sleep_until`` while no message comes for the module (a task at rest, one that
        #: acts every few ticks): a message or that tick wakes it, and ``self.tick.index``
        #: then tells how many ticks went by. 0 (the default): every tick.
        self.sleep_until = 0
        self._publish: Publisher | None = None

    def topics(self) -> tuple[str, ...]:
        """The topics to subscribe to; override when they depend on the instance."""
        return self.subscriptions

    def publish(self, topic: str, message: Any) -> bool:
        """Send ``message`` on ``topic`` now; False if a full queue dropped it."""
        if self._publish is None:
            raise RuntimeError(f"module {self.name!r} publishes before it has started")
        return self._publish(topic, message)

    def attach(self, publish: Publisher | None) -> None:
        """Called by the runtime: where `publish` sends (None once stopped)."""
        self._publish = publish

    async def on_start(self) -> None:
        """Every module is connected; what is published here arrives before tick 0."""

    async def on_tick(self, tick: Tick) -> None:
        """Tick ``tick.index`` at time ``tick.t``."""

    async def on_message(self, topic: str, message: Any) -> None:
        """A message on one of the subscribed topics."""

    async def on_stop(self) -> None:
        """The engine is stopping; publish last words or flush files here."""
