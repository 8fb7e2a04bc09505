"""The compiler's estimates against what the runtime then does, on every example.

Estimates come from the SMS's own timing fit; here each description of each example is
performed through the full runtime (virtual clock, 100 Hz) and its measured duration
must be within 20% of the estimate (or 50 ms, two ticks of hand-over, for the shortest).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from perform_helpers import performed, prepared

from reactive_gest.score.model import Score

ROOT = Path(__file__).parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.qsl"))


def _once(score: Score) -> set[str]:
    """Parts that run once: no repeat on them or on any part holding them."""
    parent = {c: p.key for p in score.parts for c in p.children}
    parts = score.by_key()
    out = set()
    for key in parts:
        k: str | None = key
        while k is not None and parts[k].repeat == 1:
            k = parent.get(k)
        if k is None:
            out.add(key)
    return out


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_estimated_durations_are_within_a_fifth_of_the_performed_ones(path: Path) -> None:
    text = path.read_text()
    score = prepared(text).score
    assert score is not None
    motion = performed(text)
    started: dict[str, float] = {}
    ended: dict[str, float] = {}
    for e in motion.events:
        if e.key and e.kind == "started":
            started.setdefault(e.key, e.t)
        elif e.key and e.kind == "ended":
            ended[e.key] = e.t
    checked = 0
    for key in _once(score):
        actual = ended[key] - started[key]
        estimate = score.part(key).estimate.duration
        assert abs(estimate - actual) <= max(0.2 * actual, 0.05), (key, estimate, actual)
        checked += 1
    assert checked >= 3
    total = ended[score.root] - started[score.root]
    assert abs(score.duration - total) <= 0.2 * total
