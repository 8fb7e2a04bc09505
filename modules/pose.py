"""The pose aggregator: every chain's state into one full-body pose per tick.

It publishes the pose stream (time, sequence number, all joint angles in the avatar
URDF's `joint_names` order, mimic joints at their coupled values) that the recorder, the
viewer and any client subscribe to. A chain that has said nothing yet holds its rest
angles, so the first frame is the rest posture.

Frame k holds the states the chains published during tick k - 1 (their state at t_k).
Streaming in blocks of B ticks (under the virtual clock, `block` > 1), the frames are the
same, sent B at a time as one `PoseBlock`: frame 0 alone at tick 0, then at tick k B the
frames k B - B + 1 .. k B, once the chains' `StateBlock`s of ticks k B - B .. k B - 1 are in.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..avatar import Avatar
from ..protocols import topics
from ..protocols.messages import MAX_BLOCK_TICKS, ChainState, PoseBlock, PoseFrame, StateBlock
from ..runtime.clock import Tick
from ..runtime.module import Module

#: A state for the pose: (frame index, where in the pose, the chain's angles).
Update = tuple[int, slice | list[int], np.ndarray]


class PoseModule(Module):
    """Gathers `state.*` and publishes `pose` each tick (or each block of ticks)."""

    subscriptions = (topics.STATE,)

    def __init__(self, avatar: Avatar, name: str = "pose", *, block: int = 1) -> None:
        super().__init__(name)
        if not 1 <= block <= MAX_BLOCK_TICKS:
            raise ValueError(f"a pose block holds 1 to {MAX_BLOCK_TICKS} ticks, not {block}")
        self.avatar = avatar
        #: Ticks per pose message under the virtual clock (1 under the real clock).
        self.block = block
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
        self._updates: list[Update] = []

    async def on_start(self) -> None:
        if not self.virtual:
            self.block = 1  # live subscribers see every frame as it happens

    async def on_message(self, topic: str, message: Any) -> None:
        if isinstance(message, ChainState):
            slots = self._slots.get(message.chain)
            q = np.asarray(message.q, dtype=np.float64)
            if slots is None or q.shape != (self._sizes[message.chain],):
                return
            if not np.isfinite(q).all():
                return
            if self.block > 1:  # published during the tick before: it belongs to this frame
                self._updates.append((self.tick.index, slots, q))
            else:
                self.q[slots] = q
                self._changed = True
            self.t = max(self.t, message.t)
        elif isinstance(message, StateBlock):
            self._take_block(message)

    def _take_block(self, message: StateBlock) -> None:
        slots = self._slots.get(message.chain)
        q = np.asarray(message.q, dtype=np.float64)
        k = len(message.ticks)
        if slots is None or k != len(message.t) or q.shape != (k, self._sizes[message.chain]):
            return
        if not np.isfinite(q).all():
            return
        self._updates.extend(zip([i + 1 for i in message.ticks], [slots] * k, q, strict=True))
        if message.t:
            self.t = max(self.t, max(message.t))

    async def on_tick(self, tick: Tick) -> None:
        if self.block > 1:
            self._publish_block(tick)
            self.sleep_until = (tick.index // self.block + 1) * self.block  # the next block
            return
        if self._changed:  # chains publish only when they move: most ticks change little
            self._pose = self.avatar.apply_mimic(self.q)
            self._changed = False
        self.publish(topics.POSE, PoseFrame(t=tick.t, seq=tick.index, q=self._pose))

    def _publish_block(self, tick: Tick) -> None:
        """At tick 0 and every `block` ticks, the frames since the last block."""
        k, b = tick.index, self.block
        if k % b:
            return
        first = max(k - b + 1, 0)
        rows = np.tile(self.q, (k - first + 1, 1))
        later: list[Update] = []
        for frame, slots, q in sorted(self._updates, key=lambda u: u[0]):  # stable
            if frame > k:
                later.append((frame, slots, q))  # not a frame of this block yet
            else:
                rows[max(frame - first, 0) :, slots] = q
        self._updates = later
        self.q = rows[-1].copy()
        rate = tick.rate_hz
        times = [i / rate for i in range(first, k + 1)]  # each frame's `Tick.t`
        pose = self.avatar.apply_mimic(rows)
        self.publish(topics.POSE, PoseBlock(seq=first, t=times, q=pose))


def _as_slice(indices: list[int]) -> slice | list[int]:
    """A run of consecutive indices as a slice (a view, cheaper to assign than a list)."""
    if indices and indices == list(range(indices[0], indices[0] + len(indices))):
        return slice(indices[0], indices[0] + len(indices))
    return indices
