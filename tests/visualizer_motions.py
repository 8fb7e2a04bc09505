"""Motion files made from the real avatar: chosen joint trajectories through its FK."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from reactive_gest.avatar import Avatar, hand_angles, load_avatar
from reactive_gest.avatar.arm import metacarpus_direction, palm_normal
from reactive_gest.motion import Motion, MotionEvent
from reactive_gest.qsl.ast import Configuration, Modifier

Arr = NDArray[np.float64]

SHAPES = {
    "fist": Configuration("fist"),
    "pointing": Configuration("fist", (Modifier("f-spread", ("index",)),)),
    "spread": Configuration("spread"),
    "thumb-index contact": Configuration("spread", (Modifier("f-contact", ("thumb", "index")),)),
}


def raised_q(avatar: Avatar, side: str = "right", amount: float = 1.0) -> Arr:
    """The rest pose with one arm raised in front, the hand before the chest."""
    q = avatar.rest_q.copy()
    arm = list(avatar.arm_indices(side))  # type: ignore[arg-type]
    q[arm[0]] += 1.1 * amount  # shoulder flexion
    q[arm[1]] += 0.2 * amount  # abduction
    q[arm[3]] += 1.3 * amount  # elbow
    return np.clip(q, avatar.q_min, avatar.q_max)


def with_shape(avatar: Avatar, q: Arr, shape: str, side: str = "right") -> Arr:
    out = q.copy()
    out[list(avatar.hand_indices(side))] = hand_angles(SHAPES[shape], side)  # type: ignore[arg-type]
    return out


def motion_from_q(avatar: Avatar, q: Arr, rate: float = 50.0,
                  events: tuple[MotionEvent, ...] = ()) -> Motion:  # fmt: skip
    """A contract-complete Motion for joint angles q (N, J) of ``avatar``."""
    n = len(q)
    names = avatar.frame_names
    points = avatar.frame_positions(q)
    normals, metas = [], []
    for side in ("left", "right"):
        pose = avatar.arm(side).fk_batch(q[:, list(avatar.arm_indices(side))])  # type: ignore[arg-type]
        normals.append(palm_normal(pose.rotation))
        metas.append(metacarpus_direction(pose.rotation))
    return Motion(
        t=np.arange(n) / rate,
        joint_names=avatar.joint_names,
        q=np.asarray(q, dtype=np.float64),
        q_min=avatar.q_min.copy(),
        q_max=avatar.q_max.copy(),
        point_names=names,
        points=points,
        palm_normal=np.stack(normals, axis=1),
        metacarpus=np.stack(metas, axis=1),
        location_names=avatar.location_names,
        locations=np.array(avatar.locations),
        events=events,
        score="",
        rate=rate,
        height=avatar.height,
        dominant=avatar.dominant,
    )


def phrase_motion(frames: int = 40, rate: float = 20.0) -> Motion:
    """Rest -> right arm raised with a pointing hand -> a fist, with started/ended events."""
    avatar = load_avatar()
    s = np.linspace(0.0, 1.0, frames)
    bell = np.sin(np.pi * s)  # up then down
    q = np.array([raised_q(avatar, "right", float(b)) for b in bell])
    half = frames // 2
    q[:half] = [with_shape(avatar, x, "pointing") for x in q[:half]]
    q[half:] = [with_shape(avatar, x, "fist") for x in q[half:]]
    t_half = half / rate
    events = (
        MotionEvent(0.0, "started", "Thank you", "right"),
        MotionEvent(0.0, "started", "point", "right"),
        MotionEvent(t_half - 1 / rate, "ended", "point", "right"),
        MotionEvent(t_half, "started", "fist", "right"),
        MotionEvent(t_half + 0.1, "reached", "fist", "right", chain="right-arm", index=0),
        MotionEvent((frames - 1) / rate, "ended", "fist", "right"),
        MotionEvent((frames - 1) / rate, "ended", "Thank you", "right"),
    )
    return motion_from_q(avatar, q, rate, events)
