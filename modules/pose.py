"""The pose aggregator: every chain's state into one full-body pose per tick.

It publishes the pose stream (time, sequence number, all joint angles in the avatar
URDF's `joint_names` order, mimic joints at their coupled values) that the recorder, the
viewer and any client subscribe to. A chain that has said nothing yet holds its rest
angles, so the first frame is the rest posture.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..avatar import Avatar
from ..protocols import topics
from ..protocols.messages import ChainState, PoseFrame
from ..runtime.clock import Tick
from ..runtime.module import Module


class PoseModule(Module):
    """Gathers `state.*` and publishes `pose` each tick."""

    subscriptions = (topics.STATE,)

    def __init__(self, avatar: Avatar, name: str = "pose") -> None:
        super().__init__(name)
        self.avatar = avatar
        self.q = np.array(avatar.rest_q, dtype=np.float64)
        self.t = 0.0
        self._slots: dict[str, slice | list[int]] = {}
        self._sizes: dict[str, int] = {}
        for side in ("left", "right"):
            for chain, idx in (
                (f"{side}-arm", avatar.arm_indices(side)),
                (f"{side}-hand", avatar.hand_indices(side)),
            ):
                self._slots[chain] = _as_slice(list(idx))
                self._sizes[chain] = len(idx)
        self._pose = avatar.apply_mimic(self.q)
        self._changed = False

    async def on_message(self, topic: str, message: Any) -> None:
        if not isinstance(message, ChainState):
            return
        slots = self._slots.get(message.chain)
        q = np.asarray(message.q, dtype=np.float64)
        if slots is None or q.shape != (self._sizes[message.chain],):
            return
        if not np.isfinite(q).all():
            return
        self.q[slots] = q
        self.t = max(self.t, message.t)
        self._changed = True

    async def on_tick(self, tick: Tick) -> None:
        if self._changed:  # chains publish only when they move: most ticks change little
            self._pose = self.avatar.apply_mimic(self.q)
            self._changed = False
        self.publish(topics.POSE, PoseFrame(t=tick.t, seq=tick.index, q=self._pose))


def _as_slice(indices: list[int]) -> slice | list[int]:
    """A run of consecutive indices as a slice (a view, cheaper to assign than a list)."""
    if indices and indices == list(range(indices[0], indices[0] + len(indices))):
        return slice(indices[0], indices[0] + len(indices))
    return indices
