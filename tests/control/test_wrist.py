"""The wrist SMS: orientation targets held relative to the forearm or absolute in the body."""

from __future__ import annotations

import numpy as np
import pytest
from control_helpers import right_arm, target_at

from reactive_gest.avatar import metacarpus_direction, palm_normal
from reactive_gest.control.arm import ArmSms
from reactive_gest.control.errors import ControlError
from reactive_gest.control.law_runs import HOME
from reactive_gest.control.targets import OrientationTarget
from reactive_gest.control.wrist import WristSms


def _pair() -> tuple[ArmSms, WristSms]:
    chain = right_arm()
    q = np.array(HOME)
    return ArmSms(chain, q0=q), WristSms(chain, palm_normal, metacarpus_direction, q0=q)


def _run(arm: ArmSms, wrist: WristSms, seconds: float) -> list[np.ndarray]:
    """Step both loops together; the hand frame after every step."""
    chain = right_arm()
    frames = []
    for _ in range(round(seconds / 0.01)):
        arm.set_wrist(wrist.q)
        q = arm.q
        arm.step(0.01)
        wrist.step(0.01, q)
        arm.set_wrist(wrist.q)
        frames.append(np.asarray(chain.fk(arm.q).rotation))
    return frames


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.arccos(np.clip(a @ b, -1.0, 1.0)))


def test_absolute_orientation_is_reached_and_kept_while_the_arm_moves() -> None:
    arm, wrist = _pair()
    palm, meta = (0.0, 0.0, -1.0), (0.0, 1.0, 0.0)  # palm down, fingers forward
    wrist.set_targets([OrientationTarget(palm, meta, "absolute", 0.08)], False, arm.q)
    frames = _run(arm, wrist, 1.2)
    assert wrist.idle
    assert _angle(palm_normal(frames[-1]), np.array(palm)) < 0.08
    arm.set_targets([target_at((-0.2, 0.0, 0.15), 0.02)], False)
    frames = _run(arm, wrist, 1.5)
    drift = max(_angle(palm_normal(r), np.array(palm)) for r in frames)
    assert drift < 0.15  # the wrist compensates the arm's motion all the way
    assert arm.idle


def test_relative_orientation_turns_with_the_forearm() -> None:
    arm, wrist = _pair()
    target = OrientationTarget((0.0, 0.0, -1.0), (0.0, 1.0, 0.0), "relative", 0.08)
    wrist.set_targets([target], False, arm.q)
    _run(arm, wrist, 1.2)
    held = wrist.q
    before = np.asarray(right_arm().fk(arm.q).rotation)
    arm.set_targets([target_at((-0.2, 0.0, 0.15), 0.02)], False)
    frames = _run(arm, wrist, 1.5)
    # the wrist angles stay within the accuracy of where they were: pose kept in the forearm
    assert np.allclose(wrist.q, held, atol=target.accuracy)
    assert _angle(palm_normal(frames[-1]), palm_normal(before)) > 0.1  # so the hand turned


def test_wrist_angles_stay_within_limits_for_an_impossible_orientation() -> None:
    chain = right_arm()
    arm, wrist = _pair()
    # palm facing the signer's own chest, fingers pointing back: beyond the wrist's range
    wrist.set_targets([OrientationTarget((0.0, -1.0, 0.0), (0.0, 0.0, -1.0), "absolute")], False)
    events = []
    for _ in range(400):
        events += wrist.step(0.01, arm.q)
        q = wrist.q
        assert np.all(q >= chain.lower[4:] - 1e-12) and np.all(q <= chain.upper[4:] + 1e-12)
    assert np.all(np.isfinite(wrist.q))
    assert [e.kind for e in events] in (["reached"], ["unreachable"])


def test_orientation_targets_are_checked() -> None:
    with pytest.raises(ControlError, match="parallel"):
        OrientationTarget((0.0, 0.0, 1.0), (0.0, 0.0, 2.0))
    with pytest.raises(ControlError, match="non-zero"):
        OrientationTarget((0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    with pytest.raises(ControlError, match="relative or absolute"):
        OrientationTarget((0.0, 0.0, 1.0), (0.0, 1.0, 0.0), "sideways")  # type: ignore[arg-type]
    t = OrientationTarget((0.0, 0.0, 2.0), (0.0, 1.0, 1.0))
    assert np.isclose(np.linalg.norm(t.palm), 1.0) and abs(np.dot(t.palm, t.metacarpus)) < 1e-12


def test_a_goal_met_again_later_is_solved_to_the_same_angles_as_the_first_time() -> None:
    # a goal's wrist angles are solved once and kept: a wrist that has met the goal before
    # (then moved elsewhere, the arm in another posture) must aim where a fresh one aims
    target = OrientationTarget((0.0, 0.0, -1.0), (0.0, 1.0, 0.0), "absolute", 0.08)
    other = OrientationTarget((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), "absolute", 0.08)
    arm, seasoned = _pair()
    for t in (other, target, other):
        seasoned.set_targets([t], False, arm.q)
        _run(arm, seasoned, 0.8)
    _, fresh = _pair()
    for wrist in (seasoned, fresh):
        wrist.set_targets([target], False, arm.q)
    assert np.array_equal(seasoned._seq._goals[:, 6:9], fresh._seq._goals[:, 6:9])
