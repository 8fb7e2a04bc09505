"""Left equals right mirrored: a gesture performed with the other arm (every `left` and
`right` of its QSL swapped) gives the mirror image of the motion.

The avatar is symmetric, so the palms must match with x negated (1 cm) and the hands'
directions mirrored (5 degrees), at every frame, over every example and gestures written
for the test.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from gesture_helpers import CASES
from perform_helpers import performed

EXAMPLES = sorted(Path(__file__).resolve().parents[2].joinpath("examples").glob("*.qsl"))
MIRROR = np.array([-1.0, 1.0, 1.0])
TEXTS = {p.name: p.read_text() for p in EXAMPLES} | CASES


def _swapped(text: str) -> str:
    return re.sub(r"\b(left|right)\b", lambda m: {"left": "right", "right": "left"}[m[1]], text)


def _angles(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    cos = np.clip(np.sum(a * b, axis=-1), -1.0, 1.0)
    out: np.ndarray = np.degrees(np.arccos(cos))
    return out


@pytest.mark.parametrize("text", TEXTS.values(), ids=TEXTS.keys())
def test_the_other_arm_performs_the_mirror_image(text: str) -> None:
    one, other = performed(text), performed(_swapped(text))
    assert len(one.t) == len(other.t)
    names = list(one.point_names)
    for side, opposite in (("right", "left"), ("left", "right")):
        palm = one.points[:, names.index(f"{side}_palm")]
        mirrored = other.points[:, names.index(f"{opposite}_palm")] * MIRROR
        assert np.linalg.norm(palm - mirrored, axis=1).max() <= 0.01
    # per frame the hands are (left, right): the other run's, swapped and mirrored
    for key in ("palm_normal", "metacarpus"):
        a, b = getattr(one, key), getattr(other, key)[:, ::-1] * MIRROR
        assert _angles(a, b).max() <= 5.0
