"""The fast path: one task drives every local module's tick in turn, under either clock.

With the modules in the engine's process, the general protocol (each module a task that
awaits its socket, a `Tick` and a `TickEnd` on the bus per module and tick) costs
several event-loop iterations and bus messages per module and tick, far more than the
work. Instead the coordinator hands each tick to the driver, which steps each runner in
a fixed order: the runner takes what its socket holds and runs the tick.

- Virtual clock: the runner waits, as on the general path, until every message of the
  tick before has arrived (the barrier's counts travel in the `Tick` object the driver
  hands over), so the results are bit-for-bit those of the general path. The ends of
  tick are folded into the driver's counts. Neither the ticks nor their ends then cross
  the bus: they are the runtime's own messages and every member is local.
- Real clock: the runner takes what has arrived and runs the tick at once, so targets the
  RTC sends reach the SMS tasks, and their states the pose module, in the same tick (the
  engine's modules publish straight on the broker's XPUB: `LoopBroker.publisher`).

With members in other processes the ticks also go out on the bus, and the broker is
pumped after each runner so that their messages come in as they would on the general
path; with none, neither (nothing comes in through the broker's XSUB then but the
subscriptions of watchers, which the broker's own task forwards between ticks).

Every data message still goes through the real sockets and the broker, framed and
stamped as on the general path. A runner asked to stop hands every runner back to its
own task (the general protocol).
"""

from __future__ import annotations

import asyncio
from collections import Counter
from collections.abc import Sequence, Set

from reactive_gest.protocols import control as ctl

from .loop_broker import LoopBroker
from .runner import ModuleRunner


class LocalDriver:
    """Steps ``runners`` (parked after their start) from the coordinator's task."""

    def __init__(
        self, runners: Sequence[ModuleRunner], broker: LoopBroker | None, *, virtual: bool
    ) -> None:
        self.runners = list(runners)
        self.broker, self.virtual = broker, virtual
        self.release = asyncio.Event()
        self.counts: Counter[str] = Counter()
        #: The members this driver steps (the others need the bus's ticks).
        self.names = frozenset(r.module.name for r in self.runners)
        #: The members that have run the tick under way (all of them, unless one stopped).
        self.stepped: Set[str] = self.names
        for runner in self.runners:
            runner.park(self.release, self.counts)

    @property
    def active(self) -> bool:
        return not self.release.is_set()

    async def tick(self, tick: ctl.Tick, *, pump: bool = True) -> bool:
        """Run ``tick`` on every runner; False if it handed them back part way. ``pump``
        (members in other processes) forwards what the broker holds around each step."""
        broker = self.broker if pump else None
        if broker is not None:
            broker.pump()
        # a tick after one that sent nothing (the virtual clock's usual tick, under blocks)
        # has nothing for anyone: a module asleep through it is not even called
        quiet = self.virtual and not tick.counts
        for i, runner in enumerate(self.runners):
            if quiet and runner.sleeps_through(tick):
                continue
            if not await runner.drive(tick):
                self.stepped = frozenset(r.module.name for r in self.runners[:i])
                self.hand_back()
                return False
            if broker is not None and not self.virtual:
                broker.pump()
        self.stepped = self.names
        if broker is not None:
            broker.pump()
        elif self.broker is not None:
            self.broker.subscriptions()  # what the modules' sends left unread
        if not self.virtual and self.runners:
            # the first runner leads the next tick (the pose frame): what it will need is
            # taken in now, off the path from the next deadline to its publication
            await self.runners[0].take_arrived()
        return True

    def take_counts(self) -> dict[str, int]:
        """What the stepped runners published per topic since the last call."""
        if not self.counts:  # most ticks under blocks: nothing published
            return {}
        out = dict(self.counts)
        self.counts.clear()
        return out

    def hand_back(self) -> None:
        """Let every runner run its own loop again (for stopping, or a stopping module)."""
        self.release.set()
