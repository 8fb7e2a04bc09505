"""The movement primitives' paths: the geometry each QSL primitive promises."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from reactive_gest.compiler import primitives

coordinate = st.floats(-0.6, 0.6, allow_nan=False, width=64)
point = arrays(np.float64, 3, elements=coordinate)


def test_pointing_is_one_settled_target() -> None:
    path = primitives.pointing(np.array([0.1, 0.3, 1.2]))
    assert path.points.shape == (1, 3) and not path.coarticulated


def test_straight_line_goes_from_start_to_end() -> None:
    a, b = np.array([0.2, 0.3, 1.2]), np.array([0.2, 0.4, 1.4])
    path = primitives.straight_line(a, b)
    assert np.array_equal(path.points, [a, b]) and not path.coarticulated


def test_curve_flows_through_its_middle_point() -> None:
    a, m, b = np.zeros(3), np.ones(3), np.full(3, 2.0)
    path = primitives.curve(a, m, b)
    assert path.coarticulated and np.array_equal(path.points[1], m)


@settings(max_examples=60, deadline=None)
@given(
    centre=point,
    half_u=st.floats(0.02, 0.3),
    half_v=st.floats(0.02, 0.3),
    shear=st.floats(-0.5, 0.5),
)
def test_ellipse_in_a_parallelogram_touches_each_side_at_its_midpoint(
    centre: np.ndarray, half_u: float, half_v: float, shear: float
) -> None:
    u = np.array([half_u, 0.0, 0.0])
    v = np.array([shear * half_v, 0.0, half_v])
    corners = [centre - u - v, centre + u - v, centre + u + v, centre - u + v]
    path = primitives.ellipse(corners)
    assert path.coarticulated
    assert np.allclose(path.points[0], path.points[-1])  # closed
    # every via point lies inside the parallelogram (coordinates in the (u, v) basis)
    basis = np.stack([u, v], axis=1)
    coords, *_ = np.linalg.lstsq(basis, (path.points - centre).T, rcond=None)
    assert np.all(np.abs(coords) <= 1.0 + 1e-9)
    # the dense ellipse passes through the four side midpoints
    mids = [(corners[i] + corners[(i + 1) % 4]) / 2 for i in range(4)]
    theta = np.linspace(0, 2 * math.pi, 4000)
    dense = centre + np.outer(np.cos(theta), (mids[0] - mids[2]) / 2)
    dense += np.outer(np.sin(theta), (mids[1] - mids[3]) / 2)
    for m in mids:
        assert np.min(np.linalg.norm(dense - m, axis=1)) < 1e-3


def test_ellipse_starts_at_the_point_nearest_its_first_corner() -> None:
    corners = [np.array(c, dtype=float) for c in ((0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1))]
    path = primitives.ellipse(corners)
    ring_distances = [np.linalg.norm(p - corners[0]) for p in path.points]
    assert ring_distances[0] <= min(ring_distances) + 1e-2


@given(periods=st.integers(1, 12))
def test_wave_and_zigzag_sweep_the_three_points_per_period(periods: int) -> None:
    a, m, b = np.zeros(3), np.array([0.1, 0.0, 0.1]), np.array([0.2, 0.0, 0.0])
    smooth = primitives.wave(a, m, b, periods)
    sharp = primitives.zigzag(a, m, b, periods)
    assert smooth.coarticulated and not sharp.coarticulated
    assert np.array_equal(smooth.points, sharp.points)
    assert len(smooth.points) == 2 * periods + 1
    assert all(np.array_equal(p, m) for p in smooth.points[1::2])
    ends = b if periods % 2 else a
    assert np.array_equal(smooth.points[-1], ends)


@settings(max_examples=80, deadline=None)
@given(start=point, centre=point, end=point, turns=st.integers(1, 5))
def test_spiral_winds_from_start_to_end_with_a_steady_radius(
    start: np.ndarray, centre: np.ndarray, end: np.ndarray, turns: int
) -> None:
    path = primitives.spiral(start, centre, end, turns, "right")
    assert np.array_equal(path.points[0], start) and np.array_equal(path.points[-1], end)
    assert np.all(np.isfinite(path.points))
    radius = np.linalg.norm(path.points - centre, axis=1)
    r0, r1 = radius[0], radius[-1]
    assert np.all(radius >= min(r0, r1) - 1e-9) and np.all(radius <= max(r0, r1) + 1e-9)
    assert len(path.points) >= primitives.POINTS_PER_TURN * turns


def test_spiral_in_line_points_wind_in_the_frontal_plane() -> None:
    centre = np.array([0.0, 0.4, 1.2])
    start = centre + np.array([0.0, 0.0, 0.2])
    path = primitives.spiral(start, centre, centre, 2, "right")
    assert np.allclose(path.points[:, 1], 0.4)  # y is constant: the plane faces the signer
    assert np.allclose(path.points[-1], centre)


MIRROR = np.array([-1.0, 1.0, 1.0])


@settings(max_examples=60, deadline=None)
@given(start=point, centre=point, end=point, turns=st.integers(1, 3), in_line=st.booleans())
def test_the_left_arms_spiral_is_the_mirror_image_of_the_right_arms(
    start: np.ndarray, centre: np.ndarray, end: np.ndarray, turns: int, in_line: bool
) -> None:
    if in_line:  # the plane then comes from the convention, not from the points
        end = centre
    right = primitives.spiral(start, centre, end, turns, "right")
    left = primitives.spiral(start * MIRROR, centre * MIRROR, end * MIRROR, turns, "left")
    assert np.allclose(left.points, right.points * MIRROR, atol=1e-9)


def test_an_in_line_spiral_turns_clockwise_for_the_right_arm_as_the_signer_sees_it() -> None:
    centre = np.array([0.2, 0.4, 1.2])
    start = centre + np.array([0.0, 0.0, 0.2])
    for side, sense in (("right", 1.0), ("left", -1.0)):
        path = primitives.spiral(start, centre, centre, 1, side)  # type: ignore[arg-type]
        # from above the centre, the first step goes to the signer's right (x > 0) for
        # the right arm: clockwise as seen from behind the hand, looking forward
        assert sense * (path.points[1][0] - centre[0]) > 0.0
