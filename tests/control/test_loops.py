"""Properties of the pieces every loop is made of: the filter L, the gain N, the blend."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reactive_gest.control.bell import Bell, BellParams, min_jerk_position, phi_of_remaining
from reactive_gest.control.errors import ControlError
from reactive_gest.control.filter import Filter, JointLimits

_state = st.floats(-3.0, 3.0)


@settings(max_examples=50, deadline=None)
@given(_state, _state, _state, _state, st.floats(0.001, 0.05), st.floats(5.0, 120.0))
def test_filter_steps_are_exact_two_half_steps_equal_one_step(
    q: float, v: float, a: float, u: float, dt: float, omega: float
) -> None:
    f, x = Filter(omega), np.array([[q], [v], [a]])
    one = f.step_array(x, np.array([u]), dt)
    two = f.step_array(f.step_array(x, np.array([u]), dt / 2), np.array([u]), dt / 2)
    assert np.allclose(one, two, rtol=1e-9, atol=1e-9)


def test_filter_settles_on_the_commanded_velocity() -> None:
    f, x = Filter(70.0), np.zeros((3, 3))
    for _ in range(100):
        x = f.step_array(x, np.array([1.0, -0.5, 0.0]), 0.01)
    assert np.allclose(x[1], [1.0, -0.5, 0.0]) and np.allclose(x[2], 0.0, atol=1e-9)


def test_filter_clamp_stops_a_joint_on_its_limit() -> None:
    f, x = Filter(70.0), np.array([[0.95], [0.0], [0.0]])
    limits = JointLimits(np.array([-1.0]), np.array([1.0]))
    state = ([0.95], [0.0], [0.0])
    for _ in range(50):
        x = f.step_array(x, np.array([2.0]), 0.01)
        limits.clamp(x)
        state = f.step_floats(state, [2.0], 0.01, [-1.0], [1.0])
        assert x[0, 0] <= 1.0 and state[0][0] <= 1.0
    assert x[1, 0] == 0.0 and state[1][0] == 0.0


def test_the_gain_shape_is_the_minimum_jerk_speed_read_against_the_remaining_way() -> None:
    for tau in (0.1, 0.3, 0.5, 0.7, 0.9):
        u = 1.0 - min_jerk_position(tau)
        assert phi_of_remaining(u) == pytest.approx(30 * tau**2 * (1 - tau) ** 2, abs=2e-3)


@settings(max_examples=50, deadline=None)
@given(st.floats(0.05, 0.6), st.floats(0.002, 0.05), st.floats(1.01, 4.0))
def test_harder_targets_get_more_time_and_the_gain_rises_as_the_error_shrinks(
    distance: float, accuracy: float, harder: float
) -> None:
    bell = Bell(BellParams())
    assert bell.time_scale(distance * harder, accuracy) >= bell.time_scale(distance, accuracy)
    assert bell.time_scale(distance, accuracy / harder) >= bell.time_scale(distance, accuracy)
    m = bell.plan(distance, accuracy)
    ds = np.linspace(m.distance, accuracy * 1.001, 50)
    gains = [bell.speed(m, d) / d for d in ds]
    assert all(g > 0 for g in gains)
    # the paper's "sigmoid": the gain grows as the error is reduced, over the bulk of the way
    late = accuracy + 0.3 * (m.distance - accuracy)
    assert bell.speed(m, late) / late > bell.speed(m, m.distance) / m.distance


def test_bad_parameters_are_named() -> None:
    with pytest.raises(ControlError, match="capacity"):
        BellParams(capacity=0.0)
    with pytest.raises(ControlError, match="bandwidth"):
        Filter(-1.0)
