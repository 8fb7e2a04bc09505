"""The avatar: body model (URDF package data), kinematics, hands, orientation, sign space."""

from __future__ import annotations

from .arm import ArmChain, HandPose, metacarpus_direction, palm_normal
from .arm_chain import Side
from .errors import AvatarError
from .hand import REST_HAND, hand_angles
from .model import Avatar, load_avatar
from .orientation import WristSolution, orientation_target, wrist_angles_for
from .space import ResolvedLocation, SignSpace

__all__ = [
    "REST_HAND",
    "ArmChain",
    "Avatar",
    "AvatarError",
    "HandPose",
    "ResolvedLocation",
    "Side",
    "SignSpace",
    "WristSolution",
    "hand_angles",
    "load_avatar",
    "metacarpus_direction",
    "orientation_target",
    "palm_normal",
    "wrist_angles_for",
]
