"""The recorder: the pose stream and the events, kept for a motion file.

It only listens, to single frames and blocks of them alike; `motion()` builds the `Motion`
of docs/motion-file.md from what it heard, computing every frame's position with the
avatar's forward kinematics (batched).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..avatar import Avatar, metacarpus_direction, palm_normal
from ..motion import Motion, MotionEvent
from ..protocols import topics
from ..protocols.messages import Event, PoseBlock, PoseFrame
from ..runtime.module import Module


class RecorderModule(Module):
    """Subscribes to `pose` and `event`; never ticks."""

    subscriptions = (topics.POSE, topics.EVENT)
    receives_ticks = False

    def __init__(self, avatar: Avatar, name: str = "recorder") -> None:
        super().__init__(name)
        self.avatar = avatar
        self.times: list[float] = []
        self.poses: list[np.ndarray] = []
        self.events: list[MotionEvent] = []

    async def on_message(self, topic: str, message: Any) -> None:
        if isinstance(message, PoseFrame):
            self.times.append(message.t)
            self.poses.append(np.array(message.q, dtype=np.float64))
        elif isinstance(message, PoseBlock):
            q = np.array(message.q, dtype=np.float64)
            if q.ndim == 2 and len(q) == len(message.t):
                self.times.extend(message.t)
                self.poses.extend(q)
        elif isinstance(message, Event):
            self.events.append(
                MotionEvent(
                    t=message.t,
                    kind=message.kind,
                    id=message.description_id,
                    arm=message.arm,
                    key=message.key or None,
                    chain=message.chain,
                    index=message.index,
                )
            )

    def keep(self, frames: int, events: int) -> None:
        """Forget all but the first ``frames`` poses and ``events`` events."""
        del self.times[frames:], self.poses[frames:], self.events[events:]

    def motion(self, score_text: str, rate: float, t0: float = 0.0) -> Motion:
        """The motion heard so far, times counted from `t0` (the performance start)."""
        a = self.avatar
        q = np.array(self.poses, dtype=np.float64).reshape(-1, len(a.joint_names))
        points, r = a.frame_points(q, ("left_palm", "right_palm"))
        events = tuple(
            MotionEvent(e.t - t0, e.kind, e.id, e.arm, e.key, e.chain, e.index) for e in self.events
        )
        return Motion(
            t=np.array(self.times, dtype=np.float64) - t0,
            joint_names=a.joint_names,
            q=q,
            q_min=np.asarray(a.q_min, dtype=np.float64),
            q_max=np.asarray(a.q_max, dtype=np.float64),
            point_names=a.frame_names,
            points=points,
            palm_normal=palm_normal(r),
            metacarpus=metacarpus_direction(r),
            location_names=a.location_names,
            locations=np.asarray(a.locations, dtype=np.float64),
            events=events,
            score=score_text,
            rate=rate,
            height=a.height,
            dominant=a.dominant,
        )
