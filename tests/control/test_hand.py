"""The finger SMS: configuration targets under direct control, with the phalanx coupling."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reactive_gest.avatar import load_avatar
from reactive_gest.control.avatar_sms import hand_chain
from reactive_gest.control.errors import ControlError
from reactive_gest.control.hand import Hands, HandSms
from reactive_gest.control.targets import ConfigurationTarget


def _hand() -> HandSms:
    return HandSms(hand_chain(load_avatar(), "right"))


def _run(sms: HandSms, seconds: float) -> tuple[np.ndarray, list]:  # type: ignore[type-arg]
    qs, events = [sms.q], []
    hands = Hands([sms])
    for k in range(round(seconds / 0.01)):
        events += hands.step(0.01 * k, 0.01)[0]
        qs.append(sms.q)
    return np.array(qs), events


def test_the_hand_couples_theta3_to_two_thirds_of_theta2() -> None:
    chain = hand_chain(load_avatar(), "right")
    assert len(chain.mimic) == 5
    assert all(
        abs(m.multiplier - 2.0 / 3.0) < 1e-9 and m.joint == m.source + 1 for m in chain.mimic
    )


@settings(max_examples=15, deadline=None)
@given(st.lists(st.floats(-2.0, 2.0), min_size=20, max_size=20), st.floats(0.02, 0.2))
def test_any_configuration_is_reached_within_limits_with_the_coupling_held_at_every_step(
    angles: list[float], accuracy: float
) -> None:
    sms = _hand()
    chain = hand_chain(load_avatar(), "right")
    sms.set_targets([ConfigurationTarget(tuple(angles), accuracy)], False, 0.0)
    qs, events = _run(sms, 2.0)
    assert [e.kind for e in events] == ["reached"]
    assert np.all(qs >= chain.lower - 1e-12) and np.all(qs <= chain.upper + 1e-12)
    for m in chain.mimic:
        assert np.allclose(qs[:, m.joint], m.multiplier * qs[:, m.source] + m.offset)


def test_each_finger_moves_with_one_bell_shaped_speed_peak_and_no_overshoot() -> None:
    sms = _hand()
    start = sms.q
    goal = np.clip(start + 0.8, *_limits())
    sms.set_targets([ConfigurationTarget(tuple(goal), 0.05)], False, 0.0)
    qs, _ = _run(sms, 1.5)
    for f in range(5):
        k = 4 * f + 2  # the middle flexion of each finger
        v = np.gradient(qs[:, k], 0.01)
        inner = (v[1:-1] > v[:-2]) & (v[1:-1] >= v[2:]) & (v[1:-1] > 0.1 * v.max())
        assert inner.sum() == 1
        assert qs[:, k].max() <= goal[k] + 1e-6  # approaches the goal from one side


def _limits() -> tuple[np.ndarray, np.ndarray]:
    c = hand_chain(load_avatar(), "right")
    return c.lower, c.upper


def test_a_configuration_needs_20_finite_angles() -> None:
    with pytest.raises(ControlError, match="20 angles"):
        ConfigurationTarget((0.0,) * 19)
    with pytest.raises(ControlError, match="finite"):
        ConfigurationTarget((float("inf"),) + (0.0,) * 19)
