"""Each link's rotation in its parent's frame, as the tree gives it, is what its world
rotations say."""

from __future__ import annotations

import numpy as np
import pytest

from reactive_gest.avatar import load_avatar


def test_local_rotations_compose_into_the_world_rotations() -> None:
    avatar = load_avatar(1.6)
    rng = np.random.default_rng(3)
    q = avatar.apply_mimic(
        avatar.q_min + rng.random((6, len(avatar.q_min))) * (avatar.q_max - avatar.q_min)
    )
    rot, _ = avatar.frame_poses(q)
    local = avatar.tree.local_rotations(q)
    parents = np.array(avatar.frame_parents)
    child = np.arange(1, len(parents))
    assert np.allclose(rot[:, parents[child]] @ local[:, child], rot[:, child], atol=1e-12)
    assert np.array_equal(local[:, 0], np.broadcast_to(np.eye(3), (6, 3, 3)))


def test_relative_points_are_the_world_points_seen_from_the_ancestor() -> None:
    avatar = load_avatar()
    rng = np.random.default_rng(4)
    q = avatar.apply_mimic(
        avatar.q_min + rng.random((4, len(avatar.q_min))) * (avatar.q_max - avatar.q_min)
    )
    rot, pos = avatar.frame_poses(q)
    for base, names in (("right_wrist", ["right_wrist", "right_index_tip", "right_little_knuckle"]),
                        ("torso", ["left_elbow", "top_head"])):  # fmt: skip
        b = avatar.frame_index(base)
        links = [avatar.frame_index(n) for n in names]
        seen = np.einsum("nji,nkj->nki", rot[:, b], pos[:, links] - pos[:, b][:, None])
        assert np.allclose(avatar.tree.relative_points(q, b, links), seen, atol=1e-12)
    with pytest.raises(ValueError, match="not an ancestor"):
        avatar.tree.relative_points(
            q, avatar.frame_index("left_wrist"), [avatar.frame_index("right_wrist")]
        )
