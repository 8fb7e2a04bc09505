"""Forward kinematics against an independent URDF library, Jacobians against finite
differences, and the batched forms against the single ones."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yourdfpy
from avatar_helpers import random_q

from reactive_gest.avatar import Avatar, load_avatar, metacarpus_direction, palm_normal
from reactive_gest.avatar.errors import AvatarError
from reactive_gest.avatar.model import shipped_urdf_text
from reactive_gest.avatar.urdf import scaled_urdf


@pytest.mark.parametrize("height", [1.75, 1.52, 1.93])
def test_every_frame_agrees_with_yourdfpy_to_a_nanometre(tmp_path: Path, height: float) -> None:
    avatar = load_avatar(height=height)
    path = tmp_path / "signer.urdf"
    path.write_text(scaled_urdf(shipped_urdf_text(), avatar.scale))
    robot = yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=False)
    actuated = list(robot.actuated_joint_names)
    rng = np.random.default_rng(int(height * 100))
    for q in random_q(avatar, rng, 4):
        robot.update_cfg({n: q[avatar.joint_index(n)] for n in actuated})
        ours = avatar.frame_positions(q)
        theirs = np.array(
            [robot.get_transform(f, robot.base_link)[:3, 3] for f in avatar.frame_names]
        )
        assert np.max(np.abs(ours - theirs)) < 1e-9


def test_arm_chain_matches_the_full_tree(avatar: Avatar) -> None:
    rng = np.random.default_rng(1)
    for side in ("right", "left"):
        arm = avatar.arm(side)
        idx = list(avatar.arm_indices(side))
        rot, pos = avatar.frame_poses(random_q(avatar, rng, 20))
        qs = random_q(avatar, rng, 20)
        rot, pos = avatar.frame_poses(qs)
        palm = avatar.frame_index(f"{side}_palm")
        for k, q in enumerate(qs):
            pose = arm.fk(q[idx])
            assert np.allclose(pose.position, pos[k, palm], atol=1e-12)
            assert np.allclose(pose.rotation, rot[k, palm], atol=1e-12)
            elbow = pos[k, avatar.frame_index(f"{side}_elbow")]
            wrist = pos[k, avatar.frame_index(f"{side}_wrist")]
            assert np.allclose(arm.elbow_position(q[idx]), elbow, atol=1e-12)
            assert np.allclose(arm.wrist_position(q[idx]), wrist, atol=1e-12)


@pytest.mark.parametrize("n", [1, 255, 257, 600])
def test_frame_points_are_frame_poses_bit_for_bit_across_its_chunks(avatar: Avatar, n: int) -> None:
    # the motion file's points come from `frame_points`: chunked, leaf rotations skipped
    qs = random_q(avatar, np.random.default_rng(n), n)
    names = ("right_palm", "left_index_tip", "chin", "right_shoulder")
    rot, pos = avatar.frame_poses(qs)
    points, rotations = avatar.frame_points(qs, names)
    assert np.array_equal(points, pos)
    assert np.array_equal(rotations, rot[:, [avatar.frame_index(f) for f in names]])


@pytest.mark.parametrize("moving", ["none", "right arm", "right hand", "both arms"])
def test_frame_points_compute_the_links_no_pose_moves_once_to_the_same_numbers(
    avatar: Avatar, moving: str
) -> None:
    # a one-handed sign moves one arm: the other links' poses are the same in every frame
    rng = np.random.default_rng(7)
    qs = np.tile(random_q(avatar, rng, 1), (300, 1))
    columns = {
        "none": [],
        "right arm": list(avatar.arm_indices("right")),
        "right hand": list(avatar.hand_indices("right")),
        "both arms": list(avatar.arm_indices("right")) + list(avatar.arm_indices("left")),
    }[moving]
    qs[:, columns] = random_q(avatar, rng, 300)[:, columns]
    qs = np.asarray(avatar.apply_mimic(qs))
    names = ("right_palm", "left_palm", "right_index_tip", "chin")
    rot, pos = avatar.frame_poses(qs)
    points, rotations = avatar.frame_points(qs, names)
    assert np.array_equal(points, pos)
    assert np.array_equal(rotations, rot[:, [avatar.frame_index(f) for f in names]])


def test_frame_points_take_more_poses_than_one_frame_poses_call(avatar: Avatar) -> None:
    qs = np.tile(np.asarray(avatar.rest_q), (10_001, 1))
    points, rotations = avatar.frame_points(qs, ("left_palm",))
    assert points.shape == (10_001, len(avatar.frame_names), 3)
    assert np.array_equal(points[-1], avatar.frame_positions(avatar.rest_q))
    assert rotations.shape == (10_001, 1, 3, 3)


def _skew_inverse(m: np.ndarray) -> np.ndarray:
    return np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]]) / 2.0


@pytest.mark.parametrize("side", ["right", "left"])
def test_jacobians_match_central_finite_differences(avatar: Avatar, side: str) -> None:
    arm = avatar.arm(side)  # type: ignore[arg-type]
    rng = np.random.default_rng(7)
    eps = 1e-6
    for q in rng.uniform(arm.lower, arm.upper, size=(30, 7)):
        jp, jw = arm.jacobians(q)
        for i in range(7):
            dq = np.zeros(7)
            dq[i] = eps
            plus, minus = arm.fk(q + dq), arm.fk(q - dq)
            fd_p = (plus.position - minus.position) / (2 * eps)
            # angular velocity: skew(w) = dR/dq R^T
            fd_w = _skew_inverse(
                (plus.rotation - minus.rotation) / (2 * eps) @ arm.fk(q).rotation.T
            )
            assert np.allclose(jp[:, i], fd_p, atol=1e-7)
            assert np.allclose(jw[:, i], fd_w, atol=1e-7)


def test_batched_forms_equal_the_single_ones(avatar: Avatar) -> None:
    arm = avatar.arm("left")
    qs = np.random.default_rng(3).uniform(arm.lower, arm.upper, size=(50, 7))
    batch = arm.fk_batch(qs)
    jp_b, jw_b = arm.jacobians_batch(qs)
    for k, q in enumerate(qs):
        pose = arm.fk(q)
        jp, jw = arm.jacobians(q)
        assert np.allclose(batch.position[k], pose.position, atol=1e-13)
        assert np.allclose(batch.rotation[k], pose.rotation, atol=1e-13)
        assert np.allclose(jp_b[k], jp, atol=1e-13)
        assert np.allclose(jw_b[k], jw, atol=1e-13)


@pytest.mark.parametrize("side", ["left", "right"])
def test_the_float_form_gives_the_array_forms_numbers_exactly(avatar: Avatar, side: str) -> None:
    arm = avatar.arm(side)
    for q in np.random.default_rng(4).uniform(arm.lower, arm.upper, size=(20, 7)):
        x, rotation, jp, jw = arm.kinematics_floats(q.tolist())
        pose, jp_a, jw_a = arm.kinematics(q)
        assert list(x) == pose.position.tolist()
        assert [list(row) for row in rotation] == pose.rotation.tolist()
        assert [list(row) for row in jp] == jp_a.tolist()
        assert [list(row) for row in jw] == jw_a.tolist()


def test_the_float_form_refuses_a_wrong_number_of_angles(avatar: Avatar) -> None:
    with pytest.raises(AvatarError, match="expected 7"):
        avatar.arm("right").kinematics_floats([0.0] * 6)


def test_hand_frame_is_a_rotation_and_its_helpers_are_unit_axes(avatar: Avatar) -> None:
    arm = avatar.arm("right")
    for q in np.random.default_rng(5).uniform(arm.lower, arm.upper, size=(20, 7)):
        r = arm.fk(q).rotation
        assert np.allclose(r.T @ r, np.eye(3), atol=1e-12)
        assert np.isclose(np.linalg.det(r), 1.0)
        assert np.isclose(palm_normal(r) @ metacarpus_direction(r), 0.0, atol=1e-12)


@pytest.mark.parametrize("side", ["right", "left"])
def test_zero_pose_hangs_the_arm_with_the_palm_towards_the_thigh(avatar: Avatar, side: str) -> None:
    arm = avatar.arm(side)  # type: ignore[arg-type]
    pose = arm.fk(np.zeros(7))
    assert np.allclose(pose.position - arm.shoulder, [0, 0, -arm.reach])
    assert np.allclose(metacarpus_direction(pose.rotation), [0, 0, -1])
    inward = -1.0 if side == "right" else 1.0
    assert np.allclose(palm_normal(pose.rotation), [inward, 0, 0])


def test_positive_flexion_raises_either_arm_forward(avatar: Avatar) -> None:
    for side in ("right", "left"):
        arm = avatar.arm(side)
        q = np.zeros(7)
        q[0] = np.pi / 2
        assert np.allclose(arm.fk(q).position - arm.shoulder, [0, arm.reach, 0])


def test_reach_and_segment_lengths_scale_with_height() -> None:
    short, tall = load_avatar(height=1.5), load_avatar(height=1.9)
    ratio = 1.9 / 1.5
    assert np.isclose(tall.arm("right").reach / short.arm("right").reach, ratio)
    assert np.isclose(tall.arm("left").forearm_length / short.arm("left").forearm_length, ratio)
    top_short = short.frame_positions(short.rest_q)[short.frame_index("top_head")]
    assert np.isclose(top_short[2], 1.5)


def test_the_shared_avatar_cannot_be_changed_by_one_of_its_users(avatar: Avatar) -> None:
    with pytest.raises(AttributeError, match="read-only"):
        avatar.height = 2.0  # type: ignore[misc]
    with pytest.raises(AttributeError, match="read-only"):
        avatar.arm("right").reach = 1.0  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        avatar.q_max[0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        avatar.arm("left").rest[3] = 0.0
    assert load_avatar() is load_avatar(1.75, "right")


def test_frame_parents_describe_the_tree(avatar: Avatar) -> None:
    assert avatar.frame_parents[0] == -1 and avatar.frame_names[0] == "base"
    assert all(0 <= p < i for i, p in enumerate(avatar.frame_parents) if i > 0)
    palm = avatar.frame_index("right_palm")
    hand = avatar.frame_parents[palm]
    wrist = avatar.frame_parents[hand]
    assert (avatar.frame_names[hand], avatar.frame_names[wrist]) == ("right_hand", "right_wrist")


def test_too_many_poses_in_one_call_is_refused_not_attempted(avatar: Avatar) -> None:
    from reactive_gest.avatar import AvatarError
    from reactive_gest.avatar.model import MAX_POSES

    with pytest.raises(AvatarError, match="at most"):
        avatar.frame_positions(np.zeros((MAX_POSES + 1, len(avatar.joint_names))))
    with pytest.raises(AvatarError, match="expected"):
        avatar.frame_positions(np.zeros(7))
