"""The glTF export: a file the Khronos validator passes, read back by a reader of our own
(tests/visualizer/glb_reader.py, from the specification): the frames where the motion file
puts them, the mesh where the renderer draws it, the captions as markers."""

from __future__ import annotations

from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest
from glb_reader import Gltf
from gltf_validator import validate

from reactive_gest.avatar import load_avatar
from reactive_gest.motion import Motion
from reactive_gest.visualizer.captions import caption_at
from reactive_gest.visualizer.frames import avatar_for
from reactive_gest.visualizer.gltf import GltfTooLarge, motion_gltf, write_gltf
from reactive_gest.visualizer.rig import Rig

#: The avatar frame (z up, facing +y) in glTF's axes (y up, facing +z).
TO_GLTF = np.array([[-1.0, 0, 0], [0, 0, 1], [0, 1, 0]])


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory, thanks: Motion) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("gltf")
    motion = thanks
    files = {}
    for suffix in (".glb", ".gltf"):
        files[suffix] = out / f"phrase{suffix}"
        write_gltf(files[suffix], motion)
    return files


@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_the_validator_finds_no_error_or_warning(exported: dict[str, Path], suffix: str) -> None:
    report = validate(exported[suffix])
    assert report["numErrors"] == 0, report["messages"]
    assert report["numWarnings"] == 0, report["messages"]


@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_frames_sit_on_the_motion_files_points(
    exported: dict[str, Path], thanks: Motion, suffix: str
) -> None:
    motion = thanks
    gltf = Gltf.read(exported[suffix])
    root = gltf.doc["nodes"][gltf.doc["scenes"][0]["nodes"][0]]
    assert np.array_equal(root["extras"]["avatar_to_gltf"], TO_GLTF)  # said in the file
    times = gltf.times()
    assert len(times) == motion.frames
    assert np.allclose(times, motion.t - motion.t[0], atol=1e-5)  # the motion's own rate
    for key in np.linspace(0, motion.frames - 1, 7).round().astype(int):
        world = gltf.world_matrices(int(key))
        for k, name in enumerate(motion.point_names):
            got = world[gltf.node_index(name)][:3, 3]
            assert np.linalg.norm(got - TO_GLTF @ motion.points[key, k]) < 1e-3, (name, key)


def test_the_mesh_is_the_renderers_character(exported: dict[str, Path], thanks: Motion) -> None:
    motion = thanks
    rig = Rig(avatar_for(motion))
    gltf = Gltf.read(exported[".glb"])
    for key in (0, motion.frames // 2):
        rot, pos = rig.avatar.frame_poses(motion.q[key : key + 1])
        a, b = rig.character.world_maps(rot[0], pos[0])
        expected = [
            template.vertices @ a[k].T + b[k]
            for k, (template, _) in enumerate(rig.character.part_shapes)
        ]
        got = gltf.mesh_vertices(key)
        assert np.abs(got - np.concatenate(expected) @ TO_GLTF.T).max() < 1e-4


def test_captions_and_signs_are_markers_of_the_animation(
    exported: dict[str, Path], thanks: Motion
) -> None:
    motion = thanks
    extras = Gltf.read(exported[".glb"]).doc["animations"][0]["extras"]
    assert extras["fps"] == motion.rate
    captions = [m["caption"] for m in extras["markers"]]
    assert any(captions) and all(a != b for a, b in pairwise(captions))
    for marker in extras["markers"]:
        t = motion.t[0] + marker["time"]
        assert caption_at(motion.events, t) == marker["caption"]
    named = {e.id for e in motion.events if e.kind == "started" and "/" not in e.id}
    assert named <= {s["name"] for s in extras["signs"]}


def test_exactly_the_frames_a_joint_carries_are_animated() -> None:
    avatar = load_avatar()
    rig = Rig(avatar)
    frames = {c.node for c in rig.channels if c.node < rig.frames}
    jointed = {i for i, link in enumerate(avatar.tree.links) if link.q_index >= 0}
    assert frames == jointed
    assert all(c.path == "rotation" for c in rig.channels if c.node < rig.frames)
    parts = {rig.names[c.node] for c in rig.channels if c.node >= rig.frames}
    assert parts == {"left_palm:palm", "right_palm:palm"}  # spanned by finger knuckles


def test_a_motion_too_long_for_a_file_is_refused_before_it_is_built(
    thanks: Motion, monkeypatch: pytest.MonkeyPatch
) -> None:
    import reactive_gest.visualizer.gltf as gltf

    monkeypatch.setattr(gltf, "MAX_BYTES", 1 << 20)
    with pytest.raises(GltfTooLarge, match="cut the motion shorter"):
        motion_gltf(thanks)


def test_export_and_render_write_gltf_and_refuse_other_suffixes(
    tmp_path: Path, thanks: Motion
) -> None:
    import subprocess
    import sys

    from reactive_gest.motion import write_motion

    motion_file = tmp_path / "m.npz"
    write_motion(motion_file, thanks)

    def cli(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run([sys.executable, "-m", "reactive_gest", *args],
                              capture_output=True, text=True, timeout=120)  # fmt: skip

    for command in ("export", "render"):
        out = tmp_path / f"{command}.glb"
        done = cli(command, str(motion_file), "-o", str(out))
        assert done.returncode == 0, done.stderr
        assert len(Gltf.read(out).times()) == thanks.frames
    bad = cli("export", str(motion_file), "-o", str(tmp_path / "m.obj"))
    assert bad.returncode != 0 and "Traceback" not in bad.stderr
    assert bad.stderr.strip().count("\n") == 0 and ".glb" in bad.stderr


def test_the_live_stream_is_the_files_animation_values() -> None:
    avatar = load_avatar()
    rig = Rig(avatar)
    rng = np.random.default_rng(7)
    q = avatar.apply_mimic(
        avatar.q_min + rng.random((12, len(avatar.q_min))) * (avatar.q_max - avatar.q_min)
    )
    every = rig.values(q)
    expected = np.concatenate([every.of(c) for c in rig.channels], axis=1).astype(np.float32)
    assert rig.stream(q).shape == (12, rig.stream_width)
    assert np.array_equal(rig.stream(q), expected)
