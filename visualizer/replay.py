"""A motion file replayed in the viewer's window at its own speed (`render --show`).

The window draws as fast as it can and shows, each time, the motion at the time the wall
clock has reached (joint angles interpolated between ticks), so a slow window drops
frames instead of slowing the motion down.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from ..motion import Motion
from .captions import caption_at
from .frames import sample_q
from .viewer import PoseViewer, ViewPose

#: The last pose stays up this long (wall seconds) before the window closes.
HOLD = 1.0


def replay(motion: Motion, viewer: PoseViewer, *, speed: float = 1.0,
           stop: Callable[[], bool] = lambda: False,
           clock: Callable[[], float] = time.monotonic) -> int:  # fmt: skip
    """Show ``motion`` once in ``viewer``; the number of frames drawn."""
    if not speed > 0:
        raise ValueError(f"replay speed {speed} must be positive")
    t0, t1 = float(motion.t[0]), float(motion.t[-1])
    start = clock()
    drawn = 0
    t = t0
    while not stop():
        if not viewer.scene.renderer.poll():
            break
        elapsed = (clock() - start) * speed
        t = min(t1, t0 + elapsed)
        q = sample_q(motion, np.array([t]))[0]
        viewer.caption = caption_at(motion.events, t) if viewer.options.captions else ""
        viewer.show(ViewPose(t=t, seq=drawn, q=q))
        drawn += 1
        if t >= t1 and elapsed >= (t1 - t0) + HOLD * speed:
            break
    return drawn
