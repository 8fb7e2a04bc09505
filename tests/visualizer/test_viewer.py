"""The live viewer's drawing loop, in a process of its own as it will run: it always
draws the newest pose, skips rather than queues, and survives the engine's restart."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from reactive_gest.visualizer.viewer import LatestPose, ViewPose

pytest.importorskip("open3d")

SCRIPT = r"""
import json, threading
import numpy as np
from reactive_gest.avatar import load_avatar
from reactive_gest.visualizer.frames import FrameOptions
from reactive_gest.visualizer.viewer import LatestPose, PoseViewer, ViewPose

avatar = load_avatar()
viewer = PoseViewer(avatar, FrameOptions(320, 240), visible=True)
slot = LatestPose()
arm = list(avatar.arm_indices("right"))
done = threading.Event()

def produce():
    seq = 0
    for run in range(2):  # the engine restarts: its clock begins again at 0
        for k in range(150):
            q = avatar.rest_q.copy()
            q[arm[0]] += 1.2 * k / 150
            slot.offer(ViewPose(t=k / 100, seq=seq, q=q))
            seq += 1
    done.set()

thread = threading.Thread(target=produce)
thread.start()
viewer.run(slot, stop=lambda: done.is_set() and viewer.last is not None
           and viewer.last.seq == 299)
thread.join()
image = viewer.show(viewer.last)
print(json.dumps({"drawn": viewer.drawn - 1, "offered": slot.offered, "skipped": slot.skipped,
                  "last": viewer.last.seq, "figure": float((image.std(axis=2) > 8).mean())}))
"""


def test_viewer_draws_the_newest_pose_and_skips_the_rest(tmp_path: Path) -> None:
    result = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True,
                            cwd=tmp_path, timeout=120)  # fmt: skip
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout.strip().splitlines()[-1])
    assert report["last"] == 299  # the newest pose is the one on screen at the end
    assert report["drawn"] + report["skipped"] == report["offered"] == 300
    assert report["figure"] > 0.01  # the window shows the signer


def test_latest_pose_keeps_only_the_newest() -> None:
    slot = LatestPose()
    assert slot.take() is None
    for seq in range(5):
        slot.offer(ViewPose(seq / 100, seq, np.zeros(3)))
    pose = slot.take()
    assert pose is not None and pose.seq == 4
    assert slot.take() is None and slot.skipped == 4 and slot.offered == 5
