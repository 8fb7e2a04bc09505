"""The live viewer's drawing side: a window that shows the newest pose it has been given.

Whatever feeds it (the pose stream's subscriber, a thread of its own) only `offer`s poses
to a `LatestPose` slot, which keeps the newest and counts the ones it replaced; the
drawing loop takes at most one pose per drawn frame. So the window never falls behind a
100 Hz stream: when drawing is slower than the stream, poses are skipped, never queued.
Where no display exists open3d draws offscreen (EGL), which is how this is tested.
"""

from __future__ import annotations

import threading
import time
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from reactive_gest.avatar import Avatar

from .frames import TRAIL_SECONDS, FrameOptions, Scene, TargetSphere
from .renderer import Renderer

Arr = NDArray[np.float64]
Image = NDArray[np.uint8]


@dataclass(frozen=True)
class ViewPose:
    """One pose to show: time (s), sequence number, the avatar's joint angles (J,)."""

    t: float
    seq: int
    q: Arr


class LatestPose:
    """A one-slot mailbox: `offer` from any thread, `take` the newest (or None) to draw."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._pose: ViewPose | None = None
        self.offered = 0
        self.skipped = 0  # poses replaced before they were drawn

    def offer(self, pose: ViewPose) -> None:
        with self._lock:
            if self._pose is not None:
                self.skipped += 1
            self._pose = pose
            self.offered += 1

    def take(self) -> ViewPose | None:
        with self._lock:
            pose, self._pose = self._pose, None
            return pose


class PoseViewer:
    """A window on one avatar, drawing poses with the hands' trails, targets and a caption."""

    def __init__(self, avatar: Avatar, options: FrameOptions | None = None,
                 visible: bool = True, title: str = "reactive-gest") -> None:  # fmt: skip
        self.options = options or FrameOptions()
        self.avatar = avatar
        window = Renderer(self.options.width, self.options.height, visible=visible, title=title)
        self.scene = Scene(avatar, self.options, window)
        self.targets: Sequence[TargetSphere] = ()
        self.caption = ""
        self.drawn = 0
        self.last: ViewPose | None = None
        self._palms = {s: avatar.frame_index(f"{s}_palm") for s in ("left", "right")}
        self._trail: deque[tuple[float, Arr]] = deque(maxlen=512)

    def show(self, pose: ViewPose) -> Image:
        """Draw one pose now; the frame drawn is returned (what the window shows)."""
        if pose.q.shape != (len(self.avatar.joint_names),):
            raise ValueError(
                f"pose {pose.seq} has {pose.q.shape} joint angles, "
                f"the avatar has {len(self.avatar.joint_names)}"
            )
        rot, pos = self.avatar.frame_poses(pose.q[None])
        positions = pos[0]
        if self.last is not None and pose.t < self.last.t:
            self._trail.clear()  # the engine restarted: its clock began again
        self._trail.append((pose.t, positions[list(self._palms.values())]))
        while self._trail and self._trail[0][0] < pose.t - TRAIL_SECONDS:
            self._trail.popleft()
        trail = None
        if self.options.trail and len(self._trail) >= 2:
            palms = np.array([p for _, p in self._trail])
            trail = {side: palms[:, k] for k, side in enumerate(self._palms)}
        self.last = pose
        self.drawn += 1
        return self.scene.draw(rot[0], positions, trail, self.targets, self.caption)

    def restart(self) -> None:
        """Forget the trail and the last pose: the next pose is from a new run of the engine."""
        self._trail.clear()
        self.last = None

    def step(self, source: LatestPose) -> tuple[bool, bool]:
        """Handle window events and draw the newest pose if there is one.

        Returns (the window is still open, a pose was drawn).
        """
        alive = self.scene.renderer.poll()
        pose = source.take()
        if pose is not None:
            self.show(pose)
        return alive, pose is not None

    def run(self, source: LatestPose, stop: Callable[[], bool], idle: float = 0.005) -> None:
        """Draw until ``stop()`` or the window is closed; sleeps ``idle`` s when no pose came."""
        while not stop():
            alive, drew = self.step(source)
            if not alive:
                break
            if not drew:
                time.sleep(idle)

    def close(self) -> None:
        self.scene.renderer.close()
