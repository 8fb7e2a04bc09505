"""The virtual clock's fast path: one task drives every local module's tick in turn.

With every member in the engine's process and the broker on the loop, the barrier's
ping-pong through separate tasks costs several event-loop iterations per module and
tick, far more than the work. Then the coordinator announces tick k as usual, pumps the
broker synchronously, and steps each runner in a fixed order: the runner takes what its
socket holds without waiting and runs tick k once the barrier's counts are met. Every
message still goes through the real sockets and the broker, framed and stamped as on the
slow path, and the barrier's rules are unchanged, so the results are bit-for-bit the same.
A message that has not arrived yet is awaited on the runner's socket; a runner that is
asked to stop hands every runner back to its own task (the general protocol).
"""

from __future__ import annotations

import asyncio
from collections.abc import Sequence

from .loop_broker import LoopBroker
from .runner import ModuleRunner


class LocalDriver:
    """Steps ``runners`` (parked after their start) from the coordinator's task."""

    def __init__(self, runners: Sequence[ModuleRunner], broker: LoopBroker) -> None:
        self.runners = list(runners)
        self.broker = broker
        self.release = asyncio.Event()
        for runner in self.runners:
            runner.park(self.release)

    @property
    def active(self) -> bool:
        return not self.release.is_set()

    async def tick(self, index: int) -> bool:
        """Run tick ``index`` on every runner; False if it handed them back instead."""
        self.broker.pump()
        for runner in self.runners:
            if not await runner.drive(index):
                self.hand_back()
                return False
        self.broker.pump()
        return True

    def hand_back(self) -> None:
        """Let every runner run its own loop again (for stopping, or a stopping module)."""
        self.release.set()
