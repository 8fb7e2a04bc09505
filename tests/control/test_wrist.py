"""The wrist SMS: orientation targets held relative to the forearm or absolute in the body."""

from __future__ import annotations

import numpy as np
import pytest
from control_helpers import right_arm, target_at

from reactive_gest.avatar import metacarpus_direction, palm_normal
from reactive_gest.control.errors import ControlError
from reactive_gest.control.limb import Limb
from reactive_gest.control.targets import OrientationTarget
from reactive_gest.laws.runs import HOME


class _Clocked(Limb):
    """A limb on its own clock."""

    t = 0.0

    def run(self, seconds: float) -> list[np.ndarray]:
        """Step both loops together; the hand frame after every step."""
        frames = []
        for _ in range(round(seconds / 0.01)):
            self.step(self.t, 0.01)
            self.t += 0.01
            frames.append(np.asarray(self.chain.fk(np.array(self.q)).rotation))
        return frames


def _limb() -> _Clocked:
    return _Clocked(right_arm(), palm_normal, metacarpus_direction, q0=np.array(HOME))


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.arccos(np.clip(a @ b, -1.0, 1.0)))


def test_absolute_orientation_is_reached_and_kept_while_the_arm_moves() -> None:
    limb = _limb()
    palm, meta = (0.0, 0.0, -1.0), (0.0, 1.0, 0.0)  # palm down, fingers forward
    limb.set_wrist_targets([OrientationTarget(palm, meta, "absolute", 0.08)], False, limb.t)
    frames = limb.run(1.2)
    assert limb.wrist.idle
    assert _angle(palm_normal(frames[-1]), np.array(palm)) < 0.08
    limb.set_arm_targets([target_at((-0.2, 0.0, 0.15), 0.02)], False, limb.t)
    frames = limb.run(1.5)
    drift = max(_angle(palm_normal(r), np.array(palm)) for r in frames)
    assert drift < 0.15  # the wrist compensates the arm's motion all the way
    assert limb.arm.idle


def test_relative_orientation_turns_with_the_forearm() -> None:
    limb = _limb()
    target = OrientationTarget((0.0, 0.0, -1.0), (0.0, 1.0, 0.0), "relative", 0.08)
    limb.set_wrist_targets([target], False, limb.t)
    limb.run(1.2)
    held = limb.wrist.q
    before = np.asarray(right_arm().fk(np.array(limb.q)).rotation)
    limb.set_arm_targets([target_at((-0.2, 0.0, 0.15), 0.02)], False, limb.t)
    frames = limb.run(1.5)
    # the wrist angles stay within the accuracy of where they were: pose kept in the forearm
    assert np.allclose(limb.wrist.q, held, atol=target.accuracy)
    assert _angle(palm_normal(frames[-1]), palm_normal(before)) > 0.1  # so the hand turned


def test_wrist_angles_stay_within_limits_for_an_impossible_orientation() -> None:
    chain = right_arm()
    limb = _limb()
    # palm facing the signer's own chest, fingers pointing back: beyond the wrist's range
    impossible = OrientationTarget((0.0, -1.0, 0.0), (0.0, 0.0, -1.0), "absolute")
    limb.set_wrist_targets([impossible], False, 0.0)
    events = []
    for k in range(400):
        events += limb.step(0.01 * k, 0.01)[1]
        q = np.array(limb.wrist.q)
        assert np.all(q >= chain.lower[4:] - 1e-12) and np.all(q <= chain.upper[4:] + 1e-12)
    assert np.all(np.isfinite(limb.wrist.q))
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
    seasoned = _limb()
    for t in (other, target, other):
        seasoned.set_wrist_targets([t], False, seasoned.t)
        seasoned.run(0.8)
    fresh = _limb()
    for limb in (seasoned, fresh):
        limb.set_wrist_targets([target], False, limb.t)
    assert np.array_equal(seasoned.wrist._seq._goals[:, 6:9], fresh.wrist._seq._goals[:, 6:9])
