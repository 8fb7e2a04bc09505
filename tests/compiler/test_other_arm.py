"""A place on the other arm is where that arm is when the movement ends, not at rest."""

from __future__ import annotations

import numpy as np
import pytest
from perform_helpers import performed, prepared

#: The palm centre aims half a palm thickness off the other arm's frame, and counts as
#: there inside the 2 cm accuracy sphere.
NEAR_ENOUGH = 0.014 + 0.02 + 0.005


def _gesture(toucher: str, other_moves: list[str], touch: str) -> str:
    other = "left-arm" if toucher == "right-arm" else "right-arm"
    moves = "\n".join(f"      {m}" for m in other_moves)
    return f"""begin gesture Touch
  parbegin elementary-gesture {other}
    begin seq-gestem
{moves}
    end seq-gestem
  parend elementary-gesture
  parbegin elementary-gesture {toucher}
    begin seq-gestem
      pointing(point(right-forward, proximal))
      {touch}
    end seq-gestem
  parend elementary-gesture
end gesture
"""


def _closest_at_reached(text: str, toucher_side: str, frame: str) -> float:
    """Distance from the toucher's palm to the other arm's frame when the contact is
    reported reached (the track's last target)."""
    motion = performed(text)
    reached = [
        e
        for e in motion.events
        if e.kind == "reached" and e.chain == f"{toucher_side}-arm" and e.key != "rest"
    ]
    assert reached, "the contact was never reached"
    i = int(np.searchsorted(motion.t, reached[-1].t))
    palm = motion.point(f"{toucher_side}_palm")[i]
    return float(np.linalg.norm(palm - motion.point(frame)[i]))


@pytest.mark.parametrize(
    ("toucher", "other_moves", "touch", "frame"),
    [
        ("right-arm", ["pointing(point(forward, medial))"], "pointing(point(contact, hand))", "hand_left"),
        (
            "right-arm",
            ["pointing(point(left-forward, medial))", "pointing(point(forward-up, medial))"],
            "pointing(point(contact, wrist))",
            "wrist_left",
        ),
        ("left-arm", ["pointing(point(forward-down, medial))"], "pointing(point(contact, hand))", "hand_right"),
        ("right-arm", ["pointing(point(forward, medial))"], "pointing(point(near, forearm))", "forearm_left"),
    ],
)  # fmt: skip
def test_the_toucher_meets_the_other_arm_where_it_is(
    toucher: str, other_moves: list[str], touch: str, frame: str
) -> None:
    text = _gesture(toucher, other_moves, touch)
    side = toucher.partition("-")[0]
    gap = 0.014 if "near" in touch else 0.0  # near leaves one more palm thickness
    assert _closest_at_reached(text, side, frame) <= NEAR_ENOUGH + gap


def test_a_contact_on_the_other_hand_is_not_reported_out_of_reach() -> None:
    text = _gesture(
        "right-arm", ["pointing(point(forward, medial))"], "pointing(point(contact, hand))"
    )
    assert not [d for d in prepared(text).diagnostics if "out of reach" in d.message]
