"""Random avatar poses within the joint limits, for the avatar tests."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from reactive_gest.avatar import Avatar


def random_q(avatar: Avatar, rng: np.random.Generator, n: int) -> NDArray[np.float64]:
    """n full-body poses uniform within the limits, mimic joints coupled."""
    q = rng.uniform(avatar.q_min, avatar.q_max, size=(n, len(avatar.joint_names)))
    return np.asarray(avatar.apply_mimic(q))
