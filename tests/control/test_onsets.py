"""Discrete movements from rest: a bell-shaped palm speed, no snap, the same posture for
the same target whatever came before.

The arm starts where the avatar rests (arm hanging, a singular posture for the palm's
task) and is sent to targets over the sign space, with either arm: each movement's palm
speed must follow a minimum-jerk profile of the same length and duration, peak near the
middle, accelerate no harder than twice that profile, stay under 2 m/s, and no joint may
arrive at a limit at speed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from reactive_gest.avatar import load_avatar, metacarpus_direction, palm_normal
from reactive_gest.control.limb import Limb
from reactive_gest.control.targets import PositionTarget

DT = 0.01
#: Targets relative to the right shoulder (m; x to the signer's right, y forward, z up):
#: in front of the chest, the face, high, low, out to the side and across the body.
OFFSETS = [
    (0.0, 0.35, -0.15),
    (-0.05, 0.25, 0.12),
    (0.15, 0.3, 0.2),
    (0.25, 0.25, -0.3),
    (-0.25, 0.3, -0.1),
    (0.05, 0.45, 0.0),
]


def _limb(side: str) -> tuple[Limb, np.ndarray]:
    avatar = load_avatar()
    chain = avatar.arm(side)  # type: ignore[arg-type]
    q0 = np.asarray(avatar.rest_q)[list(avatar.arm_indices(side))]  # type: ignore[arg-type]
    return Limb(chain, palm_normal, metacarpus_direction, q0=q0), np.asarray(chain.shoulder)


def _goal(side: str, offset: tuple[float, float, float], shoulder: np.ndarray) -> PositionTarget:
    x, y, z = offset
    sign = 1.0 if side == "right" else -1.0
    p = shoulder + np.array((sign * x, y, z))
    return PositionTarget((float(p[0]), float(p[1]), float(p[2])), 0.02)


def _move(limb: Limb, target: PositionTarget, t0: float = 0.0) -> tuple[np.ndarray, ...]:
    """Step until the target is reached; times, palm positions and arm angles."""
    limb.set_arm_targets([target], False, t0)
    ts, xs, qs = [t0], [limb.palm], [np.array(limb.q)]
    t = t0
    for _ in range(400):
        arm, _ = limb.step(t, DT)
        t += DT
        ts.append(t)
        xs.append(limb.palm)
        qs.append(np.array(limb.q))
        if any(e.kind == "reached" for e in arm):
            break
        assert not any(e.kind == "unreachable" for e in arm)
    return np.array(ts), np.array(xs), np.array(qs)


@pytest.mark.parametrize("side", ["right", "left"])
@pytest.mark.parametrize("offset", OFFSETS)
def test_a_movement_from_rest_has_a_bell_shaped_speed(
    side: str, offset: tuple[float, float, float]
) -> None:
    limb, shoulder = _limb(side)
    t, x, q = _move(limb, _goal(side, offset, shoulder))
    speed = np.linalg.norm(np.gradient(x, t, axis=0), axis=1)
    duration = t[-1] - t[0]
    length = float(np.sum(np.linalg.norm(np.diff(x, axis=0), axis=1)))
    tau = (t - t[0]) / duration
    jerk_free = 30.0 * tau**2 * (1.0 - tau) ** 2 * length / duration
    assert np.corrcoef(speed, jerk_free)[0, 1] >= 0.95
    assert 0.4 <= tau[int(np.argmax(speed))] <= 0.6
    accel = np.abs(np.gradient(speed, t))
    assert accel.max() <= 2.0 * (10.0 / math.sqrt(3.0)) * length / duration**2
    assert speed.max() <= 2.0
    # no joint arrives at a limit at speed
    chain = limb.chain
    lower, upper = np.asarray(chain.lower)[:4], np.asarray(chain.upper)[:4]
    rate = np.abs(np.gradient(q[:, :4], t, axis=0))
    at_limit = (q[:, :4] <= lower + 1e-3) | (q[:, :4] >= upper - 1e-3)
    assert not np.any(at_limit & (rate > 0.5))


@pytest.mark.parametrize("side", ["right", "left"])
def test_the_same_target_gives_the_same_posture_whatever_came_before(side: str) -> None:
    limb, shoulder = _limb(side)
    goal = _goal(side, OFFSETS[1], shoulder)
    postures = []
    for before in (None, OFFSETS[3], OFFSETS[4], OFFSETS[2]):
        t0 = 0.0
        if before is not None:
            t0 = _move(limb, _goal(side, before, shoulder))[0][-1]
        t = _move(limb, goal, t0)[0][-1]
        for k in range(100):  # settle on the target
            limb.step(t + k * DT, DT)
        postures.append(np.array(limb.q[:4]))
    assert max(float(np.abs(p - postures[0]).max()) for p in postures) <= 0.05


@pytest.mark.parametrize("side", ["right", "left"])
def test_a_movement_cut_short_by_a_target_behind_it_turns_back_and_reaches_it(
    side: str,
) -> None:
    limb, shoulder = _limb(side)
    limb.set_arm_targets([_goal(side, OFFSETS[2], shoulder)], False, 0.0)
    t = 0.0
    for _ in range(40):  # under way, fast, when the new target comes
        limb.step(t, DT)
        t += DT
    assert max(map(abs, limb.arm.v)) > 1.0
    home = limb.chain.fk(limb.chain.rest).position
    ts, xs, _ = _move(limb, PositionTarget(tuple(float(v) for v in home), 0.01), t)
    assert ts[-1] - t <= 1.6
    speed = np.linalg.norm(np.gradient(xs, ts, axis=0), axis=1)
    assert speed.max() <= 2.0
