"""`render --show`'s replay: the whole motion once, at its own speed, ending on its last pose."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from visualizer_motions import phrase_motion

from reactive_gest.visualizer.frames import FrameOptions, avatar_for
from reactive_gest.visualizer.replay import HOLD, replay
from reactive_gest.visualizer.viewer import PoseViewer

pytest.importorskip("open3d")


def test_replay_follows_the_clock_and_ends_on_the_last_pose() -> None:
    motion = phrase_motion(10, 10.0)
    viewer = PoseViewer(avatar_for(motion), FrameOptions(160, 120), visible=False)
    ticks = itertools.count()
    step = 0.25  # each call of the clock is a quarter second later: draws are time-driven
    drawn = replay(motion, viewer, clock=lambda: next(ticks) * step)
    duration = float(motion.t[-1] - motion.t[0])
    assert drawn == pytest.approx((duration + HOLD) / step, abs=2)
    assert viewer.last is not None and viewer.last.t == pytest.approx(float(motion.t[-1]))
    np.testing.assert_allclose(viewer.last.q, motion.q[-1], atol=1e-9)
    viewer.close()


def test_replay_refuses_a_speed_that_is_not_positive() -> None:
    with pytest.raises(ValueError, match="must be positive"):
        replay(phrase_motion(10, 10.0), None, speed=0)  # type: ignore[arg-type]
