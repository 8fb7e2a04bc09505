"""Every loop of the body on one clock (what the benchmark and the laws drive)."""

from __future__ import annotations

import numpy as np
import pytest

from reactive_gest.avatar import load_avatar, metacarpus_direction, palm_normal
from reactive_gest.control.avatar_sms import AvatarSms
from reactive_gest.control.errors import ControlError
from reactive_gest.control.targets import ConfigurationTarget, OrientationTarget, PositionTarget


def test_all_six_chains_take_targets_and_report_with_their_names() -> None:
    avatar = load_avatar()
    body = AvatarSms(avatar, palm_normal, metacarpus_direction)
    assert body.q.shape == (len(avatar.joint_names),)
    body.set_targets("right-arm", [PositionTarget((0.25, 0.35, 1.25), 0.02)], False)
    body.set_targets("left-arm", [PositionTarget((-0.25, 0.35, 1.25), 0.02)], False)
    body.set_targets("right-wrist", [OrientationTarget((0, 0, -1), (0, 1, 0), "absolute")], False)
    rest = tuple(body.hands["left"].q + 0.3)
    body.set_targets("left-hand", [ConfigurationTarget(rest, 0.05)], False)
    seen = set()
    for _ in range(200):
        seen |= {(chain, e.kind) for chain, e in body.step(0.01)}
    assert {("right-arm", "reached"), ("left-arm", "reached"), ("left-hand", "reached")} <= seen
    assert ("right-wrist", "reached") in seen
    q = body.q
    assert np.all(q >= avatar.q_min - 1e-12) and np.all(q <= avatar.q_max + 1e-12)
    assert body.idle


def test_targets_go_to_a_named_chain_of_the_right_kind() -> None:
    body = AvatarSms(load_avatar(), palm_normal, metacarpus_direction)
    with pytest.raises(ControlError, match="unknown chain"):
        body.set_targets("right-leg", [], False)
    with pytest.raises(ControlError, match="PositionTarget"):
        body.set_targets("left-arm", [ConfigurationTarget((0.0,) * 20)], False)
