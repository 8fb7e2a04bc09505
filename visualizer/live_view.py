"""The live window's loop: the newest pose of a `PoseFeed`, drawn at the window's pace.

Each turn takes at most one pose (the newest) from the feed's slot and draws it with the
caption of what is running; when the stream has been silent for ``silence`` seconds the
last pose stays up under "waiting for the engine" (drawn once, not every turn). Offscreen,
a `FrameSink` keeps the frames drawn as numbered PNGs with a JSON index, which is how the
live viewer is tested without a display.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from PIL import Image as PILImage

from .live_caption import WAITING
from .live_feed import PoseFeed
from .viewer import PoseViewer, ViewPose

Image = NDArray[np.uint8]
#: The engine publishes a pose every tick: this long without one means it is gone.
SILENCE = 1.0
MAX_FRAMES = 100_000


@dataclass(frozen=True)
class DrawnFrame:
    """What one drawn frame showed: the pose's sequence number and time, the caption."""

    seq: int
    t: float
    caption: str
    waiting: bool


class FrameSink:
    """Writes drawn frames as ``frame-00000.png``... and ``frames.json`` into a folder."""

    def __init__(self, folder: Path, limit: int) -> None:
        if not 1 <= limit <= MAX_FRAMES:
            raise ValueError(f"--offscreen {limit}: give 1 to {MAX_FRAMES} frames")
        folder.mkdir(parents=True, exist_ok=True)
        self.folder, self.limit = folder, limit
        self.frames: list[DrawnFrame] = []

    @property
    def full(self) -> bool:
        return len(self.frames) >= self.limit

    def add(self, image: Image, frame: DrawnFrame) -> None:
        PILImage.fromarray(image).save(self.folder / f"frame-{len(self.frames):05d}.png")
        self.frames.append(frame)

    def close(self) -> None:
        index = [{"file": f"frame-{k:05d}.png", **asdict(f)} for k, f in enumerate(self.frames)]
        (self.folder / "frames.json").write_text(json.dumps(index, indent=1) + "\n")


class LiveView:
    """Draws a feed into a viewer; ``on_caption`` hears each new caption (the terminal)."""

    def __init__(self, viewer: PoseViewer, feed: PoseFeed, *, silence: float = SILENCE,
                 sink: FrameSink | None = None,
                 on_caption: Callable[[str], None] | None = None) -> None:  # fmt: skip
        self.viewer, self.feed, self.silence, self.sink = viewer, feed, silence, sink
        self.on_caption = on_caption
        self._waiting: bool | None = None
        self._caption: str | None = None
        self._rest = ViewPose(t=0.0, seq=-1, q=viewer.avatar.rest_q)
        self._restarts = 0

    def step(self) -> tuple[bool, bool]:
        """One turn: (the window is still open, a frame was drawn)."""
        alive = self.viewer.scene.renderer.poll()
        pose = self.feed.slot.take()
        waiting = pose is None and self.feed.silent_for() > self.silence
        if pose is None and waiting == self._waiting:
            return alive, False
        self._waiting = waiting
        if pose is not None and self.feed.restarts != self._restarts:
            self._restarts = self.feed.restarts
            self.viewer.restart()
        caption = WAITING if waiting else self.feed.caption_text()
        if caption != self._caption:
            self._caption = caption
            if self.on_caption is not None:
                self.on_caption(caption)
        shown = pose or self.viewer.last or self._rest
        self.viewer.caption = caption if self.viewer.options.captions else ""
        image = self.viewer.show(shown)
        if self.sink is not None:
            self.sink.add(image, DrawnFrame(shown.seq, shown.t, caption, waiting))
        return alive, True

    def run(self, stop: Callable[[], bool], idle: float = 0.005) -> None:
        """Draw until ``stop()``, the window closes or the sink is full."""
        while not stop() and not (self.sink is not None and self.sink.full):
            alive, drew = self.step()
            if not alive:
                break
            if not drew:
                time.sleep(idle)
