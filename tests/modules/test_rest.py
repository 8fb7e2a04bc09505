"""Rest is a posture: after a performance every joint is back where the avatar started,
and `rest` is published once it is still there.

Gestures written for the test: each arm alone, both together, with hand shapes and
orientations of both frames, so that every chain (arm, wrist, fingers) has moved away.
"""

from __future__ import annotations

import numpy as np
import pytest
from gesture_helpers import CASES
from perform_helpers import performed


@pytest.mark.parametrize("text", CASES.values(), ids=CASES.keys())
def test_the_avatar_ends_in_its_start_posture_and_still(text: str) -> None:
    motion = performed(text)
    q, t = np.asarray(motion.q), np.asarray(motion.t)
    moved = np.abs(q - q[0]).max(axis=0)
    assert moved.max() > 0.5  # the gesture did move the body away from rest
    rest = [e.t for e in motion.events if e.kind == "rest"]
    assert len(rest) == 1
    # every joint within 0.01 rad of the start, within 1.5 s of the performance's end
    end = max(e.t for e in motion.events if e.kind == "ended")
    back = np.abs(q - q[0]).max(axis=1) <= 0.01
    settled_from = t[np.nonzero(~back)[0][-1] + 1]
    assert settled_from - end <= 1.5
    assert back[-1]
    # and `rest` is published soon after: the way back takes about a second (its own
    # movement time) and settling well under one more (a held arm crept 3-4 s to stillness)
    assert rest[0] - end <= 2.0
    # still once `rest` is published
    speed = np.abs(np.gradient(q, t, axis=0)).max(axis=1)
    assert speed[t >= rest[0]].max() < 2e-3
    # nothing on the way back out of reach
    assert not [e for e in motion.events if e.kind == "unreachable" and e.key == "rest"]
