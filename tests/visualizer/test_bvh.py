"""BVH export checked by an independent reader: its joint positions are the file's points."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from reactive_gest.visualizer.bvh import TO_BVH, UNITS, euler_zxy, write_bvh
from visualizer_motions import phrase_motion

bvhio = pytest.importorskip("bvhio")


def _walk(joint: object) -> list[object]:
    out = [joint]
    for child in joint.Children:  # type: ignore[attr-defined]
        out += _walk(child)
    return out


def test_independent_reader_reproduces_points_within_a_millimetre(tmp_path: Path) -> None:
    motion = phrase_motion(16, 20.0)
    path = tmp_path / "phrase.bvh"
    write_bvh(path, motion)
    root = bvhio.readAsHierarchy(str(path))
    joints = {j.Name: j for j in _walk(root)}  # type: ignore[attr-defined]
    assert set(motion.point_names) <= set(joints)
    worst = 0.0
    for frame in range(motion.frames):
        root.loadPose(frame)
        for k, name in enumerate(motion.point_names):
            seen = np.array(joints[name].PositionWorld) / UNITS
            worst = max(worst, float(np.abs(seen - TO_BVH @ motion.points[frame, k]).max()))
    assert worst < 1e-3


def test_header_has_frame_count_frame_time_and_one_value_per_channel(tmp_path: Path) -> None:
    motion = phrase_motion(8, 25.0)
    path = tmp_path / "m.bvh"
    write_bvh(path, motion)
    text = path.read_text()
    head, body = text.split("MOTION\n")
    channels = sum(int(line.split()[1]) for line in head.splitlines() if "CHANNELS" in line)
    lines = body.splitlines()
    assert lines[0] == "Frames: 8" and lines[1] == "Frame Time: 0.04000000"
    assert all(len(row.split()) == channels for row in lines[2:]) and len(lines) == 10


def test_euler_angles_rebuild_their_rotation() -> None:
    rng = np.random.default_rng(1)
    angles = rng.uniform(-1.5, 1.5, (50, 3))

    def r(axis: int, a: float) -> np.ndarray:  # type: ignore[type-arg]
        c, s = np.cos(a), np.sin(a)
        i, j = [k for k in range(3) if k != axis]
        m = np.eye(3)
        m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
        return m if axis != 1 else m.T

    mats = np.array([r(2, z) @ r(0, x) @ r(1, y) for z, x, y in angles])
    assert np.allclose(euler_zxy(mats), angles, atol=1e-9)
