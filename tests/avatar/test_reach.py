"""Reachability: any palm position the arm can take is found again (FK -> IK -> FK)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reactive_gest.avatar import load_avatar
from reactive_gest.avatar.reach import REACH_TOLERANCE, reach


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(["right", "left"]), st.integers(0, 2**32 - 1))
def test_every_position_the_arm_can_take_is_reached_again(side: str, seed: int) -> None:
    arm = load_avatar().arm(side)  # type: ignore[arg-type]
    q = np.random.default_rng(seed).uniform(arm.lower, arm.upper)
    target = arm.fk(q).position
    found = reach(arm, target)
    assert found.reachable and found.distance < REACH_TOLERANCE
    assert np.all(found.q >= arm.lower) and np.all(found.q <= arm.upper)
    assert np.allclose(arm.fk(found.q).position, found.nearest)


@pytest.mark.parametrize("side", ["right", "left"])
def test_beyond_the_reach_sphere_is_unreachable_and_nearest_is_on_the_way(side: str) -> None:
    arm = load_avatar().arm(side)  # type: ignore[arg-type]
    outward = np.array([1.0 if side == "right" else -1.0, 0.0, 0.0])
    found = reach(arm, arm.shoulder + 1.5 * arm.reach * outward)
    assert not found.reachable
    # stretched out sideways, as far as it goes (abduction to 90 is within limits)
    assert found.distance < 0.5 * arm.reach + 1e-3
    assert np.linalg.norm(found.nearest - (arm.shoulder + arm.reach * outward)) < 5e-3
