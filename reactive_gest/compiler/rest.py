"""The tracks that take each chain back to the rest posture: what the RTC sends when a
performance ends, and what a BML gesture's retraction plays."""

from __future__ import annotations

import numpy as np

from ..avatar import Avatar, metacarpus_direction, palm_normal
from ..control.params import WristParams
from ..score.model import (
    Chain,
    ConfigurationTarget,
    OrientationTarget,
    Side,
    SpatialTarget,
    Track,
)
from .avatar_geometry import AvatarGeometry

#: How close the rest tracks bring each chain to the rest posture: the palm (m), the wrist
#: and finger angles (rad). Tight, so that `rest` means the posture itself, each joint
#: within 0.01 rad of where the avatar started.
REST_POSITION_ACCURACY = 0.004
REST_ANGLE_ACCURACY = 0.005


def rest_tracks(avatar: Avatar) -> dict[Chain, Track]:
    """The tracks that take every chain back to the rest posture: the palm to its rest
    place (the arm's joint-space movement lands on the rest posture there), the hand's
    rest orientation in the forearm's frame (so the wrist returns to its rest angles, not
    to some angles giving that orientation in the body), the rest hand shape."""
    rest = AvatarGeometry(avatar)
    reference = WristParams().reference_posture
    out: dict[Chain, Track] = {}
    sides: tuple[tuple[Side, Chain, Chain, Chain], ...] = (
        ("left", "left-arm", "left-wrist", "left-hand"),
        ("right", "right-arm", "right-wrist", "right-hand"),
    )
    for side, arm_chain, wrist_chain, hand_chain in sides:
        spot = SpatialTarget(rest.rest_hand_position(side), REST_POSITION_ACCURACY)
        arm = avatar.arm(side)
        # the rest wrist angles at the forearm's reference pose, where relative
        # orientations are read
        frame = arm.fk(np.array([*reference, *np.asarray(arm.rest)[4:7]])).rotation
        palm, meta = palm_normal(frame), metacarpus_direction(frame)
        turn = OrientationTarget(vec3(palm), vec3(meta), "relative", REST_ANGLE_ACCURACY)
        shape = ConfigurationTarget(rest.rest_hand(), REST_ANGLE_ACCURACY)
        out[arm_chain] = Track(arm_chain, (spot,))
        out[wrist_chain] = Track(wrist_chain, (turn,))
        out[hand_chain] = Track(hand_chain, (shape,))
    return out


def vec3(a: object) -> tuple[float, float, float]:
    """Any 3-vector (array, sequence) as a tuple of floats."""
    x, y, z = np.asarray(a, dtype=np.float64).reshape(3).tolist()
    return (x, y, z)
