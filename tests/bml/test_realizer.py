"""The realizer performing blocks written for these tests: feedback, timing, composition,
the arms each behaviour moves."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from bml_helpers import BML, perform, realize, realizer
from hypothesis import given, settings
from hypothesis import strategies as st

from reactive_gest.bml.model import GESTURE_SYNCS, SyncRef
from reactive_gest.bml.reader import parse_bml, parse_sync_ref
from reactive_gest.score.validate import validate_score

NS = "{http://www.bml-initiative.org/bml/bml-1.0}"


def messages(lines: list[str]) -> list[tuple[str, dict[str, str], str]]:
    """Each feedback line read back by ElementTree: (tag, attributes, text)."""
    out = []
    for line in lines:
        element = ET.fromstring(line)
        out.append((element.tag.removeprefix(NS), dict(element.attrib), element.text or ""))
    return out


def progress(lines: list[str]) -> dict[str, float]:
    return {
        a["id"]: float(a["time"]) for tag, a, _ in messages(lines) if tag == "syncPointProgress"
    }


EVERY_KIND = f"""<bml {BML} id="b1" characterId="Ada">
  <speech id="s1"><text>Look <sync id="here"/>over there, <sync id="there"/>and wave.</text></speech>
  <gesture id="g1" lexeme="BEAT" stroke="s1:here"/>
  <pointing id="p1" target="right-forward-distal" stroke="s1:there" mode="RIGHT_HAND"/>
  <gesture id="g2" lexeme="WAVE" mode="LEFT_HAND" start="0.3"/>
  <wait id="w1" start="s1:here" end="s1:there"/>
  <head id="n1" lexeme="NOD" start="g1:stroke"/>
</bml>"""


def test_feedback_comes_in_order_once_each_with_every_sync_point() -> None:
    done = perform((0.0, EVERY_KIND))
    got = messages(done.feedback)
    tags = [t for t, _, _ in got]
    assert tags.count("predictionFeedback") == 1
    start = [i for i, (t, a, _) in enumerate(got) if t == "blockProgress" and a["id"] == "b1:start"]
    end = [i for i, (t, a, _) in enumerate(got) if t == "blockProgress" and a["id"] == "b1:end"]
    assert len(start) == 1 and len(end) == 1
    syncs = [(i, a["id"]) for i, (t, a, _) in enumerate(got) if t == "syncPointProgress"]
    assert all(start[0] < i < end[0] for i, _ in syncs)
    ids = [s for _, s in syncs]
    assert len(ids) == len(set(ids))  # no duplicates
    for behaviour in ("g1", "p1", "g2"):
        said = [s.split(":")[2] for s in ids if s.startswith(f"b1:{behaviour}:")]
        assert said == list(GESTURE_SYNCS), (behaviour, said)
    assert [s.split(":")[2] for s in ids if s.startswith("b1:s1:")] == [
        "start",
        "here",
        "there",
        "end",
    ]
    assert [s.split(":")[2] for s in ids if s.startswith("b1:w1:")] == ["start", "end"]
    assert not [s for s in ids if s.startswith("b1:n1:")]  # a nod is not performed
    warned = [(a["type"], a["id"]) for t, a, _ in got if t == "warningFeedback"]
    assert ("BEHAVIOR_TYPE_NOT_SUPPORTED", "b1:n1") in warned
    times = [float(a.get("globalTime", "nan")) for t, a, _ in got if t != "predictionFeedback"]
    shown = [x for x in times if x == x]
    assert shown == sorted(shown)
    assert all(a["characterId"] == "Ada" for _, a, _ in got)


def test_a_stroke_lands_on_its_speech_marker() -> None:
    for lexeme in ("BEAT", "POINT", "OFFER", "ME"):
        xml = f"""<bml {BML} id="b"><speech id="s"><text>We went <sync id="m"/>there.</text></speech>
          <gesture id="g" lexeme="{lexeme}" stroke="s:m"/></bml>"""
        said = progress(perform((0.0, xml)).feedback)
        assert abs(said["b:g:stroke"] - said["b:s:m"]) <= 0.02, (lexeme, said)


def test_each_gesture_sync_point_happens_near_its_scheduled_time() -> None:
    done = perform((0.0, EVERY_KIND))
    predicted = done.realized[0].times
    said = progress(done.feedback)
    for bid in ("g1", "p1", "g2"):
        for point in GESTURE_SYNCS:
            late = said[f"b1:{bid}:{point}"] - predicted[bid][point]
            assert abs(late) <= 0.02 + 1e-9, (bid, point, late)


def test_a_pre_stroke_hold_keeps_the_hand_still_until_the_stroke() -> None:
    xml = f"""<bml {BML} id="b"><gesture id="g" lexeme="POINT" start="0" stroke="3"/></bml>"""
    done = perform((0.0, xml))
    times = done.realized[0].times["g"]
    assert times["strokeStart"] - times["ready"] > 1.0
    said = progress(done.feedback)
    assert abs(said["b:g:stroke"] - 3.0) <= 0.02
    m = done.motion
    rate = round(1 / (m.t[1] - m.t[0]))
    hold = slice(round((said["b:g:ready"] + 0.2) * rate), round((said["b:g:strokeStart"]) * rate))
    palm = m.point("right_palm")[hold]
    assert np.linalg.norm(palm - palm.mean(axis=0), axis=1).max() < 0.01  # m: held


def test_append_waits_replace_cuts_merge_waits_and_says_so() -> None:
    first = f'<bml {BML} id="a"><gesture id="g" lexeme="WAVE"/></bml>'
    second = '<bml {} id="b" composition="{}"><gesture id="g" lexeme="BEAT"/></bml>'
    for composition in ("APPEND", "REPLACE", "MERGE"):
        done = perform((0.0, first), (0.5, second.format(BML, composition)))
        got = {a["id"]: float(a["globalTime"]) for t, a, _ in messages(done.feedback)
               if t == "blockProgress"}  # fmt: skip
        if composition == "REPLACE":
            assert abs(got["a:end"] - 0.5) < 0.02 and abs(got["b:start"] - 0.5) < 0.02
        else:
            assert got["b:start"] >= got["a:end"] - 0.011, composition
        warned = [a["id"] for t, a, _ in messages(done.feedback) if t == "warningFeedback"]
        assert ("b" in warned) == (composition == "MERGE")


def test_an_empty_block_and_a_block_of_unsupported_behaviours_start_and_end() -> None:
    for xml, warnings in (
        (f'<bml {BML} id="e"/>', 0),
        (f'<bml {BML} id="e"><gaze id="x" target="t"/><face id="y"/></bml>', 2),
    ):
        got = messages(perform((0.0, xml)).feedback)
        ids = [a["id"] for t, a, _ in got if t == "blockProgress"]
        assert ids == ["e:start", "e:end"]
        assert sum(t == "warningFeedback" for t, _, _ in got) == warnings


def test_modes_move_the_arms_they_name() -> None:
    def moved(mode: str) -> set[str]:
        xml = f'<bml {BML} id="b"><gesture id="g" lexeme="BEAT" mode="{mode}"/></bml>'
        m = perform((0.0, xml)).motion
        out = set()
        for side in ("left", "right"):
            palm = m.point(f"{side}_palm")
            if np.linalg.norm(palm - palm[0], axis=1).max() > 0.05:
                out.add(side)
        return out

    assert moved("RIGHT_HAND") == {"right"}
    assert moved("LEFT_HAND") == {"left"}
    assert moved("BOTH_HANDS") == {"left", "right"}


def test_the_left_hand_performs_the_mirror_image() -> None:
    places = {}
    for mode in ("RIGHT_HAND", "LEFT_HAND"):
        xml = f'<bml {BML} id="b"><gesture id="g" lexeme="POINT" mode="{mode}"/></bml>'
        m = perform((0.0, xml)).motion
        side = "right" if mode == "RIGHT_HAND" else "left"
        palm = m.point(f"{side}_palm")
        places[side] = palm[np.argmax(np.linalg.norm(palm - palm[0], axis=1))]
    mirrored = places["left"] * np.array([-1.0, 1.0, 1.0])  # x is the signer's left-right
    assert np.linalg.norm(mirrored - places["right"]) < 0.02


def test_pointing_targets() -> None:
    ok = realize(f'<bml {BML} id="b"><pointing id="p" target="chin"/></bml>')
    assert "p" in ok.times and not ok.warnings
    bad = realize(f'<bml {BML} id="b"><pointing id="p" target="bluebox"/></bml>')
    assert "p" not in bad.times
    assert [w.type for w in bad.warnings] == ["NO_SUCH_TARGET"]
    unknown = realize(f'<bml {BML} id="b"><gesture id="g" lexeme="JUGGLE"/></bml>')
    assert [w.type for w in unknown.warnings] == ["CANNOT_REALIZE"]


def test_bad_blocks_are_one_parsing_failure() -> None:
    for xml in ("<bml id='b'><gesture id='g'></bml>", f"<bml {BML}/>", "<notbml id='x'/>", ""):
        read = parse_bml(xml, "<t>")
        assert read.block is None
        assert [w.type for w in read.warnings] == ["PARSING_FAILURE"]
    entity = '<?xml version="1.0"?><!DOCTYPE b [<!ENTITY x "y">]><bml id="b">&x;</bml>'
    assert parse_bml(entity, "<t>").warnings[0].type == "PARSING_FAILURE"


def test_namespaces_and_spellings_of_sync_points() -> None:
    for ns in ('xmlns="http://www.mindmakers.org/projects/BML"', "", BML):
        done = realize(f'<bml {ns} id="b"><gesture id="g" lexeme="BEAT" stroke_start="1"/></bml>')
        assert abs(done.times["g"]["strokeStart"] - 1.0) < 1e-6


_NAME = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,12}", fullmatch=True)


@given(_NAME, _NAME, st.floats(-100, 100).map(lambda x: round(x, 3)))
def test_sync_references_read_back(behaviour: str, sync: str, offset: float) -> None:
    ref = SyncRef(behaviour, sync, offset)
    assert parse_sync_ref(str(ref)) == ref
    assert parse_sync_ref(f"{offset}") == SyncRef(None, "", offset)


def test_pointing_aims_at_a_target_placed_in_the_scene() -> None:
    r = realizer()
    shoulder = np.array(r.shoulders["right"])
    for place in ((0.6, 0.6, 1.0), (-0.4, 0.7, 1.6)):
        r.scene = {"cup": place}
        try:
            xml = f'<bml {BML} id="b"><pointing id="p" target="cup" mode="RIGHT_HAND"/></bml>'
            done = perform((0.0, xml))
        finally:
            r.scene = {}
        assert not done.realized[0].warnings
        m = done.motion
        said = progress(done.feedback)
        at = int(np.searchsorted(m.t, said["b:p:stroke"]))
        palm = m.point("right_palm")[at] - shoulder
        aim = np.array(place) - shoulder
        angle = np.degrees(np.arccos(palm @ aim / np.linalg.norm(palm) / np.linalg.norm(aim)))
        assert angle < 12, (place, angle)


def test_what_a_block_can_make_big_is_bounded() -> None:
    words = "word " * 5000
    long = realize(f'<bml {BML} id="b"><speech id="s"><text>{words}</text></speech></bml>')
    assert [w.type for w in long.warnings] == ["PARSING_FAILURE"]
    assert long.times["s"]["end"] == 0.0
    many = "".join(f'<gesture id="g{i}" lexeme="BEAT"/>' for i in range(101))
    crowd = realize(f'<bml {BML} id="b">{many}</bml>')
    assert len(crowd.times) == 100
    assert [w.type for w in crowd.warnings if w.type == "CANNOT_REALIZE"] == ["CANNOT_REALIZE"]


def test_a_behaviour_timed_by_itself_nested_required_and_a_loop_of_references() -> None:
    own = realize(f'<bml {BML} id="b"><gesture id="g" lexeme="BEAT" end="g:start+3"/></bml>')
    assert own.times["g"]["end"] - own.times["g"]["start"] == pytest.approx(3.0)
    nested = realize(
        f'<bml {BML} id="b"><required><required><gesture id="g" lexeme="BEAT"/></required>'
        "</required></bml>"
    )
    assert "g" in nested.times and not nested.warnings
    loop = realize(
        f'<bml {BML} id="b"><gesture id="a" lexeme="BEAT" start="c:end"/>'
        '<gesture id="c" lexeme="POINT" mode="LEFT_HAND" start="a:end"/></bml>'
    )
    assert [w.type for w in loop.warnings] == ["IMPOSSIBLE_TO_SCHEDULE"]


def test_a_gesture_after_a_two_handed_one_is_timed_from_where_its_arm_was_left() -> None:
    xml = f"""<bml {BML} id="b"><pointing id="both" mode="BOTH_HANDS" target="forward"/>
      <pointing id="left" mode="LEFT_HAND" target="left-forward-up" start="both:end"/></bml>"""
    done = perform((0.0, xml))
    said = progress(done.feedback)
    for point in GESTURE_SYNCS:
        late = said[f"b:left:{point}"] - done.realized[0].times["left"][point]
        assert abs(late) <= 0.02 + 1e-9, (point, late)


_LEXEMES = st.sampled_from(["BEAT", "POINT", "WAVE", "OPEN", "ME", "NOPE"])
_POINTS = st.sampled_from([*GESTURE_SYNCS, "stroke_end", "m0", "nothere"])
_OFFSETS = st.sampled_from(["", "+0.3", "-0.5", "+2"])


@st.composite
def random_blocks(draw: st.DrawFn) -> str:
    """Blocks of a few behaviours whose times refer to each other at random."""
    parts = []
    for k in range(draw(st.integers(1, 5))):
        kind = draw(st.sampled_from(["gesture", "pointing", "speech", "wait", "head"]))
        attrs = {"id": f"x{k}"}
        if kind == "gesture":
            attrs["lexeme"] = draw(_LEXEMES)
            attrs["mode"] = draw(st.sampled_from(["LEFT_HAND", "RIGHT_HAND", "BOTH_HANDS"]))
        if kind == "pointing":
            attrs["target"] = draw(st.sampled_from(["chin", "forward-distal", "nowhere"]))
        for _ in range(draw(st.integers(0, 2))):
            point = draw(st.sampled_from(["start", "end", "stroke", "ready", "relax"]))
            if k and draw(st.booleans()):
                other = f"x{draw(st.integers(0, k - 1))}"
                attrs[point] = f"{other}:{draw(_POINTS)}{draw(_OFFSETS)}"
            else:
                attrs[point] = str(draw(st.floats(0, 4).map(lambda x: round(x, 2))))
        text = " ".join(f'{k}="{v}"' for k, v in attrs.items())
        if kind == "speech":
            parts.append(f'<speech {text}><text>one <sync id="m0"/>two three.</text></speech>')
        else:
            parts.append(f"<{kind} {text}/>")
    return f'<bml {BML} id="r">{"".join(parts)}</bml>'


@settings(max_examples=60, deadline=None)
@given(random_blocks())
def test_any_block_is_realized_into_a_valid_score_in_its_own_order(xml: str) -> None:
    done = realize(xml)
    assert not [d for d in validate_score(done.score) if d.is_error]
    for times in done.times.values():
        values = list(times.values())
        assert values == sorted(values)  # each behaviour's sync points in their order
        assert min(values) >= -1e-9


def test_a_block_dropped_before_it_started_ends_with_its_block_progress() -> None:
    wave = f'<bml {BML} id="a"><gesture id="g" lexeme="WAVE"/></bml>'
    queued = f'<bml {BML} id="b" composition="APPEND"><gesture id="g" lexeme="BEAT"/></bml>'
    cut = f'<bml {BML} id="c" composition="REPLACE"><gesture id="g" lexeme="ME"/></bml>'
    done = perform((0.0, wave), (0.2, queued), (0.6, cut))
    ids = [a["id"] for t, a, _ in messages(done.feedback) if t == "blockProgress"]
    assert "b:end" in ids and "b:start" not in ids
    assert ids.index("a:start") < ids.index("a:end") <= ids.index("c:start") < ids.index("c:end")
