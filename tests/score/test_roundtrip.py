"""The text and JSON forms carry a Score without loss: floats bit for bit, origins too."""

from __future__ import annotations

import json

from hypothesis import given, settings
from score.score_strategies import scores

from reactive_gest.score import (
    format_score,
    parse_score,
    score_from_json,
    score_to_json,
    validate_score,
)
from reactive_gest.score import model as m


def exact(score: m.Score) -> str:
    """Everything a Score holds, origins and the sign of zeros included."""
    return repr(score)


@settings(max_examples=60, deadline=None)
@given(scores())
def test_generated_scores_are_valid(score: m.Score) -> None:
    assert validate_score(score) == []


@settings(max_examples=100, deadline=None)
@given(scores())
def test_text_form_round_trips_bit_for_bit(score: m.Score) -> None:
    text = format_score(score)
    back = parse_score(text, "gen.score")
    assert back == score
    assert exact(back) == exact(score)
    assert format_score(back) == text


@settings(max_examples=80, deadline=None)
@given(scores())
def test_json_form_round_trips_bit_for_bit(score: m.Score) -> None:
    wire = json.dumps(score_to_json(score))
    back = score_from_json(json.loads(wire))
    assert back == score
    assert exact(back) == exact(score)


def test_origins_take_no_part_in_equality_but_survive() -> None:
    text = (
        'score root "A"\n'
        'part "A" seq-gestem left-arm\n'
        "  from a.qsl:1:2\n"
        "  track left-arm\n"
        '    spatial (0, 0.3, 1.2) m accuracy 1 cm from "my file.qsl":3:4\n'
    )
    score = parse_score(text)
    target = score.parts[0].track.targets[0]  # type: ignore[union-attr]
    assert score.parts[0].origin == m.Origin("a.qsl", 1, 2)
    assert target.origin == m.Origin("my file.qsl", 3, 4)
    assert score_from_json(score_to_json(score)).parts[0].origin == m.Origin("a.qsl", 1, 2)


def test_negative_zero_subnormals_and_huge_numbers_keep_their_bits() -> None:
    tiny, huge = 5e-324, 1.7976931348623157e308
    target = m.SpatialTarget((-0.0, tiny, -huge), tiny, -0.0)
    hand = m.ConfigurationTarget((-0.0, 0.1, 1e-7, 123456789.123) + (0.0,) * 16, 1e-300)
    parts = (
        m.Part(
            "E",
            "elementary-gesture",
            "left",
            m.AtTime(-0.0),
            ("A", "H"),
            estimate=m.Estimate(-0.0, tiny),
        ),
        m.Part(
            "A", "seq-gestem", "left", m.AtProgress("H", tiny), track=m.Track("left-arm", (target,))
        ),
        m.Part("H", "seq-gestem", "left", m.AtTime(0.07), track=m.Track("left-hand", (hand,))),
    )
    score = m.Score("E", parts)
    assert validate_score(score) == []
    text = format_score(score)
    assert "at -0 s" in text and 'at-progress "H" 5e-322 %' in text and "at 0.07 s" in text
    assert exact(parse_score(text)) == exact(score)
    assert exact(score_from_json(json.loads(json.dumps(score_to_json(score))))) == exact(score)
