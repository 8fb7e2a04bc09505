"""`came_to_rest` is the threshold the SMS tasks stop stepping on: it must hold exactly
when every joint is within the documented bounds, NaN and infinities included."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st

from reactive_gest.control.settle import (
    STILL_ACCELERATION,
    STILL_SPEED,
    STILL_STEP,
    came_to_rest,
)

_EDGES = [0.0, -0.0, STILL_STEP, -STILL_STEP, STILL_SPEED, -STILL_SPEED, 1.5e-9]
_EDGES += [STILL_ACCELERATION, -STILL_ACCELERATION, 1e-3, math.nan, math.inf, -math.inf]
_VALUES = st.one_of(st.sampled_from(_EDGES), st.floats(-1e-6, 1e-6), st.floats())


@given(
    st.integers(1, 20).flatmap(
        lambda n: st.lists(st.lists(_VALUES, min_size=n, max_size=n), min_size=4, max_size=4)
    )
)
def test_came_to_rest_holds_exactly_when_every_joint_is_within_its_bounds(
    rows: list[list[float]],
) -> None:
    q0, q1, v1, a1 = rows
    within = (
        all(-STILL_SPEED <= v <= STILL_SPEED for v in v1)
        and all(-STILL_ACCELERATION <= a <= STILL_ACCELERATION for a in a1)
        and all(-STILL_STEP <= x - y <= STILL_STEP for x, y in zip(q1, q0, strict=True))
    )
    assert came_to_rest([q0, v1, a1], [q1, v1, a1]) == within
