"""The arm's and the wrist's per-step commands against the equations in matrix form.

`arm_command.py` and `wrist_command.py` write the loops' equations out in plain floats
(docs/motion-model.md): N on the predicted error, C as a diagonal weight, the damped
solve C J^T (J C J^T + mu^2 I)^-1. Here each is computed again with numpy, as the
equations read, on random postures, errors and limits; the two must agree to rounding.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from reactive_gest.control.arm_command import ArmInputs, arm_command
from reactive_gest.control.bell import Bell, BellParams, Movement
from reactive_gest.control.limits import weight
from reactive_gest.control.params import ArmParams, WristParams
from reactive_gest.control.rotation import rotation_error, target_rotation
from reactive_gest.control.wrist_command import (
    absolute_command,
    frame_error,
    hand_frame,
    relative_command,
)

Array = np.ndarray
BELL = Bell(BellParams())
LOWER4, UPPER4 = [-1.0, -0.3, -1.2, 0.0], [2.5, 1.6, 1.2, 2.4]
LOWER3, UPPER3 = [-1.5, -1.2, -0.4], [1.5, 1.0, 0.5]
#: Relative agreement of two solves of a damped system. Near a singular posture its
#: condition number reaches 1 / damping^2 (1e4 for the arm's 0.01 m), and the damping's
#: rise reads sqrt(det) where det is near 0: two roundings of det 1e-17 apart give square
#: roots 3e-9 apart, 5e-7 of the manipulability threshold (0.006).
AGREE = 1e-5


def _vectors(n: int, size: float) -> st.SearchStrategy[list[float]]:
    return st.lists(st.floats(-size, size, allow_subnormal=False), min_size=n, max_size=n)


def _agree(got: list[float], want: Array) -> None:
    """The same command to `AGREE` of its size (a small component is not held to its own
    relative precision: the solve's rounding is relative to the whole vector)."""
    gap = float(np.linalg.norm(np.array(got) - want))
    assert gap <= AGREE * float(np.linalg.norm(want)) + 1e-12, (got, want)


def _damped_solve(a: Array, rhs: Array, damping: float, singular: float, threshold: float) -> Array:
    """(A + mu^2 I)^-1 rhs, mu raised towards `singular` as sqrt(det A) falls below
    `threshold` (the manipulability-aware damping of `limits.solve_damped3`)."""
    mu2 = damping**2
    if singular > 0.0:
        with np.errstate(all="ignore"):  # LAPACK's LU of a matrix of tiny entries
            det = float(np.linalg.det(a))
        lack = 1.0 - math.sqrt(max(det, 0.0)) / threshold
        if lack > 0.0:
            mu2 += singular**2 * lack**2
    out: Array = np.linalg.solve(a + mu2 * np.eye(3), rhs)
    return out


def _arm_reference(
    s: ArmInputs, movement: Movement | None, p: ArmParams, lower: list[float], upper: list[float]
) -> tuple[Array, float]:
    j = np.array([row[:4] for row in s.j])
    x, goal, v, q = np.array(s.x), np.array(s.goal), np.array(s.v), np.array(s.q)
    lead = p.loop.lead
    e = x - goal
    ep = e + lead * (j @ v)  # the error on the state predicted a lead ahead
    dp = 0.0
    if movement is not None:  # N: the bell's speed along the predicted error
        dp = float(np.linalg.norm(x - np.array(s.proxy) + lead * (j @ v)))
        speed = min(BELL.speed(movement, dp), p.max_hand_speed)
        xd = -speed * ep / np.linalg.norm(ep)
    else:  # tracking the coarticulated blend
        xd = -p.loop.track_gain * ep
    if s.carry is not None:
        xd = xd + np.array(s.carry)
    if (movement is None or s.carry is not None) and np.linalg.norm(xd) > p.max_hand_speed:
        xd *= p.max_hand_speed / np.linalg.norm(xd)
    push = -(j.T @ e)
    c = np.array([weight(push[k], q[k], lower[k], upper[k], p.limit_margin) for k in range(4)])
    u = np.zeros(4) if s.holding else p.posture_gain * c * (np.array(s.posture) - q)
    jc = j * c  # J C
    w = _damped_solve(jc @ j.T, xd - j @ u, p.damping, p.singular_damping, p.manipulability)
    return u + jc.T @ w, dp


@settings(max_examples=200, deadline=None)
@given(
    st.lists(_vectors(4, 0.6), min_size=3, max_size=3),
    _vectors(3, 0.4),
    _vectors(3, 0.4),
    _vectors(4, 3.0),
    st.lists(st.floats(-0.2, 2.4), min_size=4, max_size=4),
    st.sampled_from(["bell", "track", "carry"]),
    st.booleans(),
)
def test_the_arm_command_is_the_damped_weighted_solve_of_its_equations(
    j: list[list[float]],
    x: list[float],
    error: list[float],
    v: list[float],
    q: list[float],
    mode: str,
    holding: bool,
) -> None:
    p = ArmParams()
    goal = [xi - ei for xi, ei in zip(x, error, strict=True)]
    if mode != "track" and math.dist(x, goal) < 1e-3:
        return
    movement = BELL.plan(math.dist(x, goal) + 0.05, 0.02) if mode != "track" else None
    proxy = [g + 0.01 for g in goal]
    carry = [0.3, -0.2, 0.1] if mode == "carry" else None
    # the Jacobian's further columns (the wrist's) are not read
    rows = [[*row, 9.0, 9.0, 9.0] for row in j]
    s = ArmInputs(x, goal, proxy, rows, q, v, [0.45, 0.45, 0.0, 1.4], carry, holding)
    got, dp = arm_command(s, movement, BELL, p, LOWER4, UPPER4)
    want, want_dp = _arm_reference(s, movement, p, LOWER4, UPPER4)
    _agree(got, want)
    assert math.isclose(dp, want_dp, rel_tol=1e-12, abs_tol=1e-12)


@settings(max_examples=200, deadline=None)
@given(
    st.lists(_vectors(7, 1.0), min_size=3, max_size=3),
    _vectors(3, 1.0),
    _vectors(3, 4.0),
    _vectors(4, 2.0),
    st.lists(st.floats(-1.4, 1.4), min_size=3, max_size=3),
    st.booleans(),
)
def test_the_absolute_wrist_command_is_feedback_on_the_frame_error_plus_feedforward(
    jw: list[list[float]],
    e: list[float],
    v: list[float],
    arm_rate: list[float],
    q: list[float],
    bell: bool,
) -> None:
    p = WristParams()
    movement = BELL.plan(1.5, 0.05) if bell else None
    got = absolute_command(e, jw, q, v, arm_rate, movement, BELL, p, LOWER3, UPPER3)
    j = np.array(jw)
    j_arm, j_wrist = j[:, :4], j[:, 4:]
    turn = j_arm @ np.array(arm_rate)  # the hand's turn the arm gives it
    ep = np.array(e) - p.loop.lead * (j_wrist @ np.array(v) + turn)
    d = float(np.linalg.norm(ep))
    k = p.loop.track_gain if movement is None else _bell_gain(movement, d)
    w = k * ep - turn
    push = j_wrist.T @ np.array(e)
    c = np.array([weight(push[i], q[i], LOWER3[i], UPPER3[i], p.limit_margin) for i in range(3)])
    jc = j_wrist * c
    want = jc.T @ _damped_solve(jc @ j_wrist.T, w, p.damping, 0.0, 1.0)
    _agree(got, want)


@settings(max_examples=100, deadline=None)
@given(_vectors(10, 1.5), _vectors(3, 1.5), _vectors(3, 4.0), st.booleans())
def test_the_relative_wrist_command_drives_the_angles_in_joint_space(
    goal: list[float], q: list[float], v: list[float], bell: bool
) -> None:
    p = WristParams()
    movement = BELL.plan(1.0, 0.05) if bell else None
    got = relative_command(goal, q, v, movement, BELL, p)
    ep = np.array(goal[6:9]) - np.array(q) - p.loop.lead * np.array(v)
    d = float(np.max(np.abs(ep)))  # the distance in joint space: the largest angle error
    k = p.loop.track_gain if movement is None else _bell_gain(movement, d)
    assert np.allclose(got, k * ep, rtol=1e-12, atol=1e-12)


def _bell_gain(movement: Movement, d: float) -> float:
    """N as a gain: the bell's speed at distance d, divided by d."""
    return BELL.speed(movement, d) / d if d > 1e-12 else 0.0


def _unit(v: list[float]) -> Array:
    a = np.array(v)
    out: Array = a / np.linalg.norm(a)
    return out


@settings(max_examples=200, deadline=None)
@given(_vectors(3, 1.0), _vectors(3, 1.0), st.lists(st.floats(-1, 1), min_size=9, max_size=9))
def test_the_frame_error_is_the_rotation_taking_the_hand_to_the_goal_frame(
    palm: list[float], meta: list[float], noise: list[float]
) -> None:
    if np.linalg.norm(palm) < 0.1 or np.linalg.norm(np.cross(palm, meta)) < 0.1:
        return
    rng = np.random.default_rng(abs(hash(tuple(noise))) % 2**32)
    rotation = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    rotation *= np.sign(np.linalg.det(rotation))
    axes = np.linalg.qr(np.array(noise).reshape(3, 3) + 3 * np.eye(3))[0]
    axes *= np.sign(np.linalg.det(axes))
    p = _unit(palm)
    m = _unit(list(np.array(meta) - (np.array(meta) @ p) * p))
    target = target_rotation(p, m, axes)
    want = rotation_error(rotation, target)
    got = frame_error([*palm, *meta, 0.0, 0.0, 0.0, 1.0], hand_frame(rotation.tolist(), axes))
    if np.linalg.norm(want) > math.pi - 1e-3:  # half a turn: the float form declines
        return
    assert got is not None
    assert np.allclose(got, want, rtol=1e-7, atol=1e-9)
