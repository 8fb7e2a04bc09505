"""Hand configurations (paper 4.2.3) as the 20 finger-joint angles of one hand."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

Arr = NDArray[np.float64]

_D = math.radians


def _finger(abduction: float, flexion1: float, flexion2: float) -> tuple[float, ...]:
    return (_D(abduction), _D(flexion1), _D(flexion2), _D(flexion2) * 2.0 / 3.0)


#: Relaxed hand: fingers lightly curled, thumb resting beside the index.
REST_HAND: Arr = np.array(
    _finger(-15.0, 10.0, 10.0)
    + _finger(0.0, 15.0, 20.0)
    + _finger(0.0, 18.0, 22.0)
    + _finger(0.0, 20.0, 24.0)
    + _finger(0.0, 22.0, 26.0)
)
REST_HAND.setflags(write=False)
