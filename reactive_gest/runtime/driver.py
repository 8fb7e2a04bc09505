"""The virtual clock's fast path: one task drives every local module's tick in turn.

With every member in the engine's process and the broker on the loop, the barrier's
ping-pong through separate tasks costs several event-loop iterations per module and
tick, far more than the work. Then the coordinator announces tick k as usual, pumps the
broker synchronously, and steps each runner in a fixed order: the runner takes what its
socket holds without waiting and runs tick k once the barrier's counts are met; their
ends of tick are folded into one. Every message still goes through the real sockets and
the broker, framed and stamped as on the general path, and the barrier's rules are
unchanged, so the results are bit-for-bit the same.
A message that has not arrived yet is awaited on the runner's socket; a runner that is
asked to stop hands every runner back to its own task (the general protocol).
"""

from __future__ import annotations

import asyncio
from collections import Counter
from collections.abc import Sequence

from reactive_gest.protocols import control as ctl
from reactive_gest.protocols import topics

from .bus import Endpoint
from .loop_broker import LoopBroker
from .runner import ModuleRunner


class LocalDriver:
    """Steps ``runners`` (parked after their start) from the coordinator's task."""

    def __init__(
        self, runners: Sequence[ModuleRunner], broker: LoopBroker, endpoint: Endpoint
    ) -> None:
        self.runners = list(runners)
        self.broker, self.ep = broker, endpoint
        self.release = asyncio.Event()
        self.counts: Counter[str] = Counter()
        #: The members whose end of the tick under way the driver's `TickEnd` stands for.
        self.stepped: set[str] = set()
        for runner in self.runners:
            runner.park(self.release, self.counts)

    @property
    def active(self) -> bool:
        return not self.release.is_set()

    async def tick(self, index: int) -> bool:
        """Run tick ``index`` on every runner; False if it handed them back instead.

        The runners' ends of tick are folded into one `TickEnd` (from the engine's own
        endpoint, with the counts added up): one message on the bus instead of one each."""
        self.broker.pump()
        self.stepped.clear()
        done = True
        for runner in self.runners:
            if not await runner.drive(index):
                self.hand_back()
                done = False
                break
            self.stepped.add(runner.module.name)
        end = ctl.TickEnd(src=self.ep.name, index=index, counts=dict(self.counts))
        self.counts.clear()
        self.ep.publish(topics.TICK_END, end, count=False)
        self.broker.pump()
        return done

    def hand_back(self) -> None:
        """Let every runner run its own loop again (for stopping, or a stopping module)."""
        self.release.set()
