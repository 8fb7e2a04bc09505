"""The avatar: body model (URDF package data), kinematics, hands, orientation, sign space."""

from __future__ import annotations

from .arm import ArmChain, HandPose, metacarpus_direction, palm_normal
from .arm_chain import Side
from .errors import AvatarError
from .hand import REST_HAND
from .model import Avatar, load_avatar

__all__ = [
    "REST_HAND",
    "ArmChain",
    "Avatar",
    "AvatarError",
    "HandPose",
    "Side",
    "load_avatar",
    "metacarpus_direction",
    "palm_normal",
]
