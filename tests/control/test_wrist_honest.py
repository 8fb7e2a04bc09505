"""A relative orientation the wrist's limits stop short of is reported out of reach, by
how much, not reached; the sequence goes on as when reached."""

from __future__ import annotations

import math

from perform_helpers import performed

TURNS = """begin seq-gestem Turns
  orientation({first})
  orientation(down, forward)
end seq-gestem
"""


def _wrist_events(first: str) -> list[tuple[str, int, float]]:
    motion = performed(TURNS.format(first=first))
    return [
        (e.kind, e.index, e.t)
        for e in motion.events
        if e.chain == "right-wrist" and e.key == "Turns" and e.index is not None
    ]


def test_an_orientation_beyond_the_wrist_is_reported_out_of_reach() -> None:
    events = _wrist_events("forward, up")  # palm forward, fingers up: past the wrist's stop
    assert [(k, i) for k, i, _ in events] == [("unreachable", 0), ("reached", 1)]


def test_a_reachable_orientation_is_reached() -> None:
    for reachable in ("left, forward", "up, forward"):  # thumb up; palm up
        events = _wrist_events(reachable)
        assert [(k, i) for k, i, _ in events] == [("reached", 0), ("reached", 1)]
        assert all(math.isfinite(t) for _, _, t in events)
