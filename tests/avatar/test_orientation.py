"""Orientation targets and the forearm/wrist angles that realise them."""

from __future__ import annotations

import numpy as np
import pytest

from reactive_gest.avatar import (
    Avatar,
    AvatarError,
    metacarpus_direction,
    orientation_target,
    palm_normal,
    wrist_angles_for,
)
from reactive_gest.qsl.ast import Direction, Orientation

SIDES = ("right", "left")


def test_orientation_target_is_orthonormal_and_keeps_the_palm() -> None:
    palm, meta = orientation_target(
        Orientation(Direction(vertical="down"), Direction("right", "forward", "down"))
    )
    assert np.allclose(palm, [0, 0, -1])
    assert np.isclose(np.linalg.norm(meta), 1.0) and np.isclose(palm @ meta, 0.0)
    assert np.allclose(meta, np.array([1, 1, 0]) / np.sqrt(2))


def test_parallel_palm_and_metacarpus_is_an_error_naming_the_orientation() -> None:
    with pytest.raises(AvatarError, match="parallel"):
        orientation_target(Orientation(Direction(vertical="up"), Direction(vertical="down")))


@pytest.mark.parametrize("side", SIDES)
def test_any_frame_the_wrist_can_reach_is_found_again(avatar: Avatar, side: str) -> None:
    arm = avatar.arm(side)  # type: ignore[arg-type]
    rng = np.random.default_rng(11)
    for q in rng.uniform(arm.lower, arm.upper, size=(15, 7)):
        r = arm.fk(q).rotation
        start = q.copy()
        start[4:] = arm.rest[4:]
        sol = wrist_angles_for(arm, start, palm_normal(r), metacarpus_direction(r))
        assert sol.reachable and sol.error_rad < 1e-4
        assert np.array_equal(sol.q[:4], q[:4])
        got = arm.fk(sol.q).rotation
        assert np.allclose(got, r, atol=1e-4)


@pytest.mark.parametrize("side", SIDES)
def test_palm_down_fingers_forward_with_the_forearm_forward(avatar: Avatar, side: str) -> None:
    arm = avatar.arm(side)  # type: ignore[arg-type]
    q = np.zeros(7)
    q[3] = np.pi / 2  # elbow bent: the forearm points forward
    target = Orientation(Direction(vertical="down"), Direction(sagittal="forward"))
    sol = wrist_angles_for(arm, q, *orientation_target(target))
    assert sol.reachable
    r = arm.fk(sol.q).rotation
    assert np.allclose(palm_normal(r), [0, 0, -1], atol=1e-4)
    assert np.allclose(metacarpus_direction(r), [0, 1, 0], atol=1e-4)


@pytest.mark.parametrize("side", SIDES)
def test_an_impossible_frame_gives_the_nearest_within_limits(avatar: Avatar, side: str) -> None:
    arm = avatar.arm(side)  # type: ignore[arg-type]
    q = np.zeros(7)
    q[3] = np.pi / 2
    # fingers pointing back at the elbow: no wrist can do that
    sol = wrist_angles_for(arm, q, np.array([0, 0, -1.0]), np.array([0, -1.0, 0]))
    assert not sol.reachable and sol.error_rad > 0.5
    assert np.all(sol.q >= arm.lower) and np.all(sol.q <= arm.upper)
    assert np.array_equal(sol.q[:4], q[:4])
    # no sampled wrist posture does better than the answer
    rng = np.random.default_rng(2)
    target = np.column_stack([[0, -1.0, 0], np.cross([0, 0, -1.0], [0, -1.0, 0]), [0, 0, -1.0]])
    for sample in rng.uniform(arm.lower[4:], arm.upper[4:], size=(300, 3)):
        trial = q.copy()
        trial[4:] = sample
        rel = target @ arm.fk(trial).rotation.T
        angle = np.arccos(np.clip((np.trace(rel) - 1) / 2, -1, 1))
        assert sol.error_rad <= angle + 1e-6
