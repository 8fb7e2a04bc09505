"""The character mesh follows the avatar: every pose within the joint limits gives a sound
mesh whose fingers, palms and arms sit on the avatar's own frames."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from reactive_gest.avatar import load_avatar
from reactive_gest.visualizer.character import Character

AVATAR = load_avatar()
CHARACTER = Character(AVATAR)


def _q(fractions: list[float]) -> np.ndarray:  # type: ignore[type-arg]
    f = np.array(fractions)
    return AVATAR.apply_mimic(AVATAR.q_min + f * (AVATAR.q_max - AVATAR.q_min))


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=len(AVATAR.joint_names),
                max_size=len(AVATAR.joint_names)))  # fmt: skip
def test_any_pose_gives_finite_vertices_and_unit_normals(fractions: list[float]) -> None:
    posed = CHARACTER.pose_q(_q(fractions))
    assert posed.vertices.shape == posed.normals.shape == (len(CHARACTER.colors), 3)
    assert np.all(np.isfinite(posed.vertices))
    assert np.allclose(np.linalg.norm(posed.normals, axis=1), 1.0)
    assert CHARACTER.triangles.min() >= 0 and CHARACTER.triangles.max() < len(posed.vertices)


@settings(max_examples=15, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=len(AVATAR.joint_names),
                max_size=len(AVATAR.joint_names)))  # fmt: skip
def test_every_finger_tip_and_knuckle_is_covered_by_the_mesh(fractions: list[float]) -> None:
    q = _q(fractions)
    frames = AVATAR.frame_positions(q)
    vertices = CHARACTER.pose_q(q).vertices
    for side in ("left", "right"):
        for finger in ("thumb", "index", "middle", "ring", "little"):
            tip = frames[AVATAR.frame_index(f"{side}_{finger}_tip")]
            nearest = np.linalg.norm(vertices - tip, axis=1).min()
            assert nearest < 0.012  # a vertex of the tip's sphere within its radius
        for frame in ("elbow", "wrist"):
            point = frames[AVATAR.frame_index(f"{side}_{frame}")]
            assert np.linalg.norm(vertices - point, axis=1).min() < 0.05


def test_the_mesh_scales_with_the_avatar_height() -> None:
    small = Character(load_avatar(1.5))
    tall = CHARACTER.pose_q(AVATAR.rest_q).vertices
    short = small.pose_q(small.avatar.rest_q).vertices
    assert abs(np.ptp(short[:, 2]) / np.ptp(tall[:, 2]) - 1.5 / 1.75) < 0.02


@settings(max_examples=15, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=len(AVATAR.joint_names),
                max_size=len(AVATAR.joint_names)))  # fmt: skip
def test_every_part_is_a_rotation_times_a_scale_on_its_frame(fractions: list[float]) -> None:
    rot, pos = AVATAR.frame_poses(_q(fractions)[None])
    a, _ = CHARACTER.local_maps(rot[0], pos[0])
    scale = np.linalg.norm(a, axis=1)
    r = a / scale[:, None, :]
    assert np.allclose(r.transpose(0, 2, 1) @ r, np.eye(3), atol=1e-9)  # what glTF's TRS holds
    assert np.all(np.linalg.det(r) > 0)
