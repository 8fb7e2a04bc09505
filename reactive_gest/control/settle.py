"""When a loop has come to rest: the test that lets an SMS stop stepping an idle chain.

A loop's state decays towards its held goal and in floats never quite gets there, so
"at rest" is a threshold on the filter state (angles, speeds, accelerations per joint):
the last step moved no joint by more than `STILL_STEP`, and no joint's speed or
acceleration is above `STILL_SPEED` or `STILL_ACCELERATION`. A chain left there, its
steps skipped, differs from one stepped on by at most what it still had to travel, about
its speed times the filter's time constant (well under 1e-10 rad), and it starts its
next movement from there.
"""

from __future__ import annotations

import operator
from collections.abc import Sequence

#: rad per step
STILL_STEP = 1e-12
#: rad/s
STILL_SPEED = 1e-9
#: rad/s^2
STILL_ACCELERATION = 1e-7

Rows = Sequence[Sequence[float]]


def came_to_rest(before: Rows, after: Rows) -> bool:
    """Whether the step from filter state ``before`` to ``after`` (rows q, v, a) ended at
    rest."""
    q0, q1, v1, a1 = before[0], after[0], after[1], after[2]
    # |x| <= bound, as C calls (a generator per test cost more than the test); a NaN
    # fails it, as it fails -bound <= x <= bound
    return (
        all(map(STILL_SPEED.__ge__, map(abs, v1)))
        and all(map(STILL_ACCELERATION.__ge__, map(abs, a1)))
        and all(map(STILL_STEP.__ge__, map(abs, map(operator.sub, q1, q0))))
    )
