"""The recorder turns what it heard into a motion file, however long the performance."""

from __future__ import annotations

import asyncio

import numpy as np

from reactive_gest.avatar import load_avatar
from reactive_gest.modules.recorder import RecorderModule
from reactive_gest.protocols.messages import PoseBlock, PoseFrame


def test_a_performance_longer_than_one_kinematics_batch_is_recorded_whole() -> None:
    # 100 s at 100 Hz: more poses than `frame_poses` takes in one call (a simulate of a
    # long phrase once failed here, after the whole run)
    avatar = load_avatar()
    recorder = RecorderModule(avatar)
    rest = np.asarray(avatar.rest_q, dtype=np.float64)
    asyncio.run(recorder.on_message("pose", PoseFrame(t=0.0, seq=0, q=rest)))
    for first in range(1, 10_241, 32):
        block = PoseBlock(
            seq=first, t=[i / 100 for i in range(first, first + 32)], q=np.tile(rest, (32, 1))
        )
        asyncio.run(recorder.on_message("pose", block))
    motion = recorder.motion("", 100.0)
    assert motion.q.shape == (10_241, len(avatar.joint_names))
    assert motion.points.shape == (10_241, len(avatar.frame_names), 3)
    assert np.array_equal(motion.t, np.arange(10_241) / 100)
    assert np.array_equal(motion.points[-1], avatar.frame_positions(avatar.rest_q))
