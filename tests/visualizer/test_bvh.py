"""BVH export checked by an independent reader: its joint positions are the file's points."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from visualizer_motions import phrase_motion

from reactive_gest.visualizer.bvh import TO_BVH, UNITS, euler_zxy, write_bvh


def _walk(joint: object) -> list[object]:
    out = [joint]
    for child in joint.Children:  # type: ignore[attr-defined]
        out += _walk(child)
    return out


def test_independent_reader_reproduces_points_within_a_millimetre(tmp_path: Path) -> None:
    bvhio = pytest.importorskip("bvhio")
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


def _read_bvh(text: str) -> tuple[list[dict[str, object]], np.ndarray]:  # type: ignore[type-arg]
    """A minimal BVH reader written from the format alone: joints, offsets, channels."""
    toks = text.split()
    joints: list[dict[str, object]] = []
    stack: list[int] = []
    i = 1
    while toks[i] != "MOTION":
        tok = toks[i]
        if tok in ("ROOT", "JOINT", "End"):
            name = None if tok == "End" else toks[i + 1]
            joints.append({"name": name, "parent": stack[-1] if stack else -1, "channels": []})
            i += 2
        elif tok == "{":
            stack.append(len(joints) - 1)
            i += 1
        elif tok == "}":
            stack.pop()
            i += 1
        elif tok == "OFFSET":
            joints[-1]["offset"] = np.array([float(x) for x in toks[i + 1 : i + 4]])
            i += 4
        else:  # CHANNELS n names...
            n = int(toks[i + 1])
            joints[-1]["channels"] = toks[i + 2 : i + 2 + n]
            i += 2 + n
    frames = int(toks[i + 2])
    values = np.array([float(x) for x in toks[i + 6 :]]).reshape(frames, -1)
    return joints, values


def _axis(name: str, degrees: float) -> np.ndarray:  # type: ignore[type-arg]
    a = np.radians(degrees)
    c, s = np.cos(a), np.sin(a)
    return {
        "X": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
        "Y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
        "Z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]),
    }[name]


def test_a_reader_written_from_the_format_agrees_too(tmp_path: Path) -> None:
    motion = phrase_motion(12, 20.0)
    path = tmp_path / "m.bvh"
    write_bvh(path, motion)
    joints, values = _read_bvh(path.read_text())
    worst = 0.0
    for frame in range(motion.frames):
        k = 0
        world: list[np.ndarray] = []  # type: ignore[type-arg]
        pos: list[np.ndarray] = []  # type: ignore[type-arg]
        seen: dict[str, np.ndarray] = {}  # type: ignore[type-arg]
        for j in joints:
            local, here = np.eye(3), np.array(j["offset"], dtype=float)
            for channel in j["channels"]:  # type: ignore[attr-defined]
                if channel.endswith("position"):
                    here["XYZ".index(channel[0])] += values[frame, k]
                else:
                    local = local @ _axis(channel[0], values[frame, k])
                k += 1
            parent = int(j["parent"])  # type: ignore[call-overload]
            if parent >= 0:
                here = pos[parent] + world[parent] @ np.array(j["offset"], dtype=float)
                local = world[parent] @ local
            world.append(local)
            pos.append(here)
            if j["name"]:
                seen[str(j["name"])] = here
        for i, name in enumerate(motion.point_names):
            worst = max(
                worst, float(np.abs(seen[name] / UNITS - TO_BVH @ motion.points[frame, i]).max())
            )
    assert worst < 1e-3
