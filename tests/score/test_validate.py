"""The validator's checks on Scores built in code, as the compiler builds them: each
problem is reported once, at the QSL origin of the part or target it concerns."""

from __future__ import annotations

from dataclasses import replace

from hypothesis import given, settings
from hypothesis import strategies as st
from score.score_strategies import scores

from reactive_gest.score import model as m
from reactive_gest.score import validate_score
from reactive_gest.score.limits import MAX_PARTS

ZERO20 = (0.0,) * 20


def at(line: int) -> m.Origin:
    return m.Origin("thanks.qsl", line, 3)


def base() -> m.Score:
    """A phrase of one gesture: an elementary gesture with an arm and a hand seq-gestem."""
    arm = m.Track("right-arm", (m.SpatialTarget((0.2, 0.3, 1.2), 0.02, origin=at(11)),))
    hand = m.Track("right-hand", (m.ConfigurationTarget(ZERO20, origin=at(21)),))
    parts = (
        m.Part("P", "phrase", "right", children=("G",), origin=at(1)),
        m.Part("G", "gesture", "right", children=("E",), origin=at(2)),
        m.Part("E", "elementary-gesture", "right", children=("S1", "S2"), origin=at(3)),
        m.Part("S1", "seq-gestem", "right", track=arm, origin=at(10)),
        m.Part("S2", "seq-gestem", "right", m.AfterEnd("S1"), track=hand, origin=at(20)),
    )
    return m.Score("P", parts)


def change(score: m.Score, which: str, **fields: object) -> m.Score:
    parts = tuple(replace(p, **fields) if p.key == which else p for p in score.parts)  # type: ignore[arg-type]
    return replace(score, parts=parts)


def messages(score: m.Score) -> list[str]:
    return [d.headline() for d in validate_score(score)]


def test_a_well_formed_score_has_no_diagnostics() -> None:
    assert validate_score(base()) == []


def test_problems_point_at_the_qsl_origin_of_their_part_or_target() -> None:
    score = change(base(), "S2", repeat=0)
    assert messages(score) == [
        'thanks.qsl:20:3: error: part "S2": repeat must be 1 to 100, found 0'
    ]
    track = m.Track("right-arm", (m.SpatialTarget((0.0, 0.3, 1.0), -1.0, origin=at(12)),))
    score = change(base(), "S1", track=track)
    assert messages(score) == [
        'thanks.qsl:12:3: error: part "S1", target 1: accuracy must be a number above 0, found -1.0'
    ]


def test_root_must_be_a_part() -> None:
    assert messages(replace(base(), root="Q")) == ['<score>:1:1: error: the root "Q" is not a part']


def test_each_part_has_exactly_one_parent_listed_before_it() -> None:
    two = change(base(), "G", children=("E", "S1"))
    assert 'part "S1" is a child of both "G" and "E"' in messages(two)[0]
    orphan = change(base(), "E", children=("S1",))
    assert messages(orphan) == [
        'thanks.qsl:20:3: error: part "S2" has no parent (only the root "P" may)'
    ]
    late = replace(base(), parts=(base().parts[0], *base().parts[2:], base().parts[1]))
    assert any('"E" is listed before its parent "G"' in t for t in messages(late))
    twice = change(base(), "E", children=("S1", "S2", "S1"))
    assert messages(twice) == ['thanks.qsl:3:3: error: part "E" lists "S1" twice']


def test_levels_do_not_rise_from_parent_to_child() -> None:
    assert messages(change(base(), "E", level="phrase")) == [
        'thanks.qsl:2:3: error: a gesture cannot hold the phrase "E"'
    ]


def test_leaves_hold_a_track_and_inner_parts_children() -> None:
    found = messages(change(base(), "S1", track=None))
    assert found == ['thanks.qsl:10:3: error: part "S1": a seq-gestem needs a track']
    found = messages(change(base(), "E", track=base().parts[3].track))
    assert found == ['thanks.qsl:3:3: error: part "E": only a seq-gestem has a track']


def test_trigger_refs_exist_and_are_not_self_or_ancestor() -> None:
    assert messages(change(base(), "S2", start=m.AfterEnd("S9"))) == [
        'thanks.qsl:20:3: error: part "S2" starts from "S9", which is not a part'
    ]
    assert (
        "cannot start from itself"
        in messages(change(base(), "S2", start=m.AtProgress("S2", 0.5)))[0]
    )
    assert (
        'from its ancestor "G"' in messages(change(base(), "S2", start=m.AfterStart("G", 0.1)))[0]
    )


def test_a_part_that_waits_for_its_own_child_never_starts() -> None:
    found = messages(change(base(), "E", start=m.AfterEnd("S1")))
    assert found == [
        'thanks.qsl:3:3: error: part "E" can never start: it waits for the end of "S1", '
        'which waits for the start of "S1", which waits for the start of "E"'
    ]


def test_a_three_part_trigger_cycle_is_found_once() -> None:
    score = change(base(), "S1", start=m.AfterEnd("S2"))
    found = messages(score)
    assert len(found) == 1 and "can never start" in found[0]


def test_tracks_fit_their_chain_and_their_part_arm() -> None:
    found = messages(change(base(), "S1", arm="left"))
    assert found == [
        'thanks.qsl:10:3: error: part "S1" is on the left arm but its track drives right-arm'
    ]
    wrong = m.Track("right-wrist", base().parts[3].track.targets)  # type: ignore[union-attr]
    found = messages(change(base(), "S1", track=wrong))
    assert "a wrist track takes orientation targets" in found[0]


def test_timing_values_are_bounded() -> None:
    assert (
        "delay must be 0 to 3600 s"
        in messages(change(base(), "S2", start=m.AfterStart("S1", 3601.0)))[0]
    )
    assert (
        "start time must be 0 to 3600 s" in messages(change(base(), "S2", start=m.AtTime(-1.0)))[0]
    )
    assert (
        "progress must be 0 to 100 %"
        in messages(change(base(), "S2", start=m.AtProgress("S1", 1.01)))[0]
    )
    assert "repeat must be 1 to 100" in messages(change(base(), "S2", repeat=101))[0]
    assert (
        "estimated duration must be a finite time"
        in messages(change(base(), "S2", estimate=m.Estimate(0.0, float("nan"))))[0]
    )


def test_keys_are_non_empty_printable_text() -> None:
    assert (
        'part key "" is empty'
        in messages(change(change(base(), "P", children=("",)), "G", key=""))[0]
    )
    assert "control character U+000A" in messages(change(base(), "S2", name="a\nb"))[0]


def test_too_many_parts_is_one_error() -> None:
    leaf = m.Part("x", "seq-gestem", "right", track=base().parts[3].track)
    score = m.Score("x", (leaf,) * (MAX_PARTS + 1))
    assert messages(score) == [
        f"<score>:1:1: error: the score has {MAX_PARTS + 1} parts (limit {MAX_PARTS})"
    ]


@settings(max_examples=60, deadline=None)
@given(scores(), st.data())
def test_any_part_of_a_valid_score_made_to_wait_on_itself_is_refused(
    score: m.Score, data: st.DataObject
) -> None:
    part = data.draw(st.sampled_from(score.parts))
    broken = change(score, part.key, start=m.AfterEnd(part.key))
    assert any("cannot start from itself" in d.message for d in validate_score(broken))
