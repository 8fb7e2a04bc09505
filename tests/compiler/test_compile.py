"""The compiler: what QSL's hierarchy, arms, rules and primitives become in the Score."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from reactive_gest.compiler.pipeline import Prepared, prepare
from reactive_gest.score.model import (
    AfterEnd,
    AfterStart,
    AtProgress,
    AtTime,
    ConfigurationTarget,
    OrientationTarget,
    Part,
    Score,
    SpatialTarget,
    WithParent,
)


def compiled(tmp_path: Path, text: str, play: str | None = None, **kw: object) -> Prepared:
    path = tmp_path / "t.qsl"
    path.write_text(text)
    prepared = prepare([str(path)], play=play, **kw)  # type: ignore[arg-type]
    errors = [prepared.render(d) for d in prepared.errors]
    assert not errors, errors
    return prepared


def score_of(tmp_path: Path, text: str, **kw: object) -> Score:
    prepared = compiled(tmp_path, text, **kw)
    assert prepared.score is not None
    return prepared.score


def named(score: Score, name: str) -> Part:
    (part,) = [p for p in score.parts if p.name == name]
    return part


TWO_HANDED = """
begin gesture G
  parbegin elementary-gesture A right-arm
    begin seq-gestem
      pointing(point(right-forward, medial))
    end seq-gestem
  parend elementary-gesture
  parbegin elementary-gesture B left-arm
    begin seq-gestem
      pointing(point(left-forward, medial))
    end seq-gestem
  parend elementary-gesture
  parbegin elementary-gesture C right-arm
    begin seq-gestem
      pointing(point(forward-up))
    end seq-gestem
  parend elementary-gesture
end gesture
"""


def test_elementary_gestures_of_one_arm_follow_each_other_and_arms_run_in_parallel(
    tmp_path: Path,
) -> None:
    score = score_of(tmp_path, TWO_HANDED)
    a, b, c = named(score, "A"), named(score, "B"), named(score, "C")
    assert a.start == WithParent() and b.start == WithParent()
    assert c.start == AfterEnd(a.key)
    assert (a.arm, b.arm, c.arm) == ("right", "left", "right")
    assert math.isclose(c.estimate.start, a.estimate.end)
    assert math.isclose(b.estimate.start, 0.0)


PHRASE = """
begin gesture Hi
  parbegin elementary-gesture
    begin seq-gestem
      pointing(point(forward))
    end seq-gestem
  parend elementary-gesture
end gesture

begin phrase P
  Hi left-arm
  Hi
end phrase
"""


def test_a_phrase_runs_its_gestures_in_sequence_with_the_arm_of_the_reference(
    tmp_path: Path,
) -> None:
    score = score_of(tmp_path, PHRASE)
    root = score.part(score.root)
    first, second = (score.part(k) for k in root.children)
    assert first.key != second.key and first.name == second.name == "Hi"
    assert second.start == AfterEnd(first.key)
    leaves = [p for p in score.parts if p.track is not None]
    assert [leaf.track.chain for leaf in leaves if leaf.track] == ["left-arm", "right-arm"]


def test_the_dominant_hand_option_picks_the_arm_when_none_is_named(tmp_path: Path) -> None:
    score = score_of(tmp_path, PHRASE.replace("Hi left-arm", "Hi"), dominant="left")
    chains = {p.track.chain for p in score.parts if p.track}
    assert chains == {"left-arm"}


SYNC = """
begin gesture G
  synchro2 at (300) ms from B A
  synchro1 at (50) % from shape A
  synchro-abs after (1) sec G
  parbegin elementary-gesture A right-arm
    begin seq-gestem
      pointing(point(right-forward, distal))
    end seq-gestem
  parend elementary-gesture
  parbegin elementary-gesture B left-arm
    begin seq-gestem
      pointing(point(left-forward))
    end seq-gestem
    begin seq-gestem shape
      configuration(spread)
    end seq-gestem
  parend elementary-gesture
end gesture
"""


def test_synchro_rules_become_triggers_and_shift_the_estimates(tmp_path: Path) -> None:
    score = score_of(tmp_path, SYNC)
    g, a, b, shape = (named(score, n) for n in ("G", "A", "B", "shape"))
    assert g.start == AtTime(1.0)
    assert b.start == AfterStart(a.key, 0.3)
    assert shape.start == AtProgress(a.key, 0.5)
    assert math.isclose(a.estimate.start, 1.0)
    assert math.isclose(b.estimate.start, 1.3)
    assert shape.estimate.start == pytest.approx(1.0 + 0.5 * a.estimate.duration, abs=1e-3)


def test_a_repeated_lexicon_seq_gestem_joins_the_elementary_gesture(tmp_path: Path) -> None:
    text = (Path(__file__).parents[2] / "examples" / "crowd.qsl").read_text()
    score = score_of(tmp_path, text)
    crowd = named(score, "config-crowd")
    assert crowd.repeat == 3 and crowd.track is not None
    assert crowd.track.chain == "right-hand" and len(crowd.track.targets) == 4
    assert crowd.estimate.duration > 0.0
    eg = named(score, "crowd")
    assert crowd.key in eg.children


def test_item_kinds_drive_their_chains_with_numbers_within_bounds(tmp_path: Path) -> None:
    score = score_of(
        tmp_path,
        """
parbegin elementary-gesture E left-arm
  begin seq-gestem
    pointing(point(near, chin))
  end seq-gestem
  begin seq-gestem
    configuration(fist, f-spread(index))
  end seq-gestem
  begin seq-gestem
    orientation(left, up, absolute)
  end seq-gestem
parend elementary-gesture
""",
    )
    tracks = {p.track.chain: p.track for p in score.parts if p.track}
    assert set(tracks) == {"left-arm", "left-hand", "left-wrist"}
    (spot,) = tracks["left-arm"].targets
    assert isinstance(spot, SpatialTarget) and 1.2 < spot.position[2] < 1.8
    (shape,) = tracks["left-hand"].targets
    assert isinstance(shape, ConfigurationTarget) and len(shape.angles) == 20
    (turn,) = tracks["left-wrist"].targets
    assert isinstance(turn, OrientationTarget) and turn.frame == "absolute"
    assert turn.palm == pytest.approx((-1.0, 0.0, 0.0))
    assert turn.metacarpus == pytest.approx((0.0, 0.0, 1.0))


@pytest.mark.parametrize(
    ("movement", "count", "flows"),
    [
        ("pointing(point(forward))", 1, False),
        ("straight-line(point(right), point(forward))", 2, False),
        ("curve(point(right), point(right-forward-up), point(forward))", 3, True),
        ("ellipse(point(right), point(right-up), point(up), point(forward))", 13, True),
        ("wave(point(right), point(right-forward), point(forward), 3)", 7, True),
        ("zigzag(point(right), point(right-forward), point(forward), 2)", 5, False),
    ],
)
def test_each_primitive_gives_its_targets(
    tmp_path: Path, movement: str, count: int, flows: bool
) -> None:
    text = f"begin seq-gestem\n  {movement}\nend seq-gestem\n"
    score = score_of(tmp_path, text)
    (leaf,) = [p for p in score.parts if p.track]
    assert leaf.track is not None
    assert len(leaf.track.targets) == count and leaf.track.coarticulated == flows
    last = leaf.track.targets[-1]
    assert last.window == 0.0  # every primitive ends settled


def test_an_out_of_reach_location_is_a_warning_at_its_qsl_position(tmp_path: Path) -> None:
    text = "begin seq-gestem\n  pointing(point(left, extended))\nend seq-gestem\n"
    prepared = compiled(tmp_path, text)
    (warning,) = [d for d in prepared.diagnostics if not d.is_error]
    rendered = prepared.render(warning)
    assert rendered.startswith(f"{tmp_path / 't.qsl'}:2:12: warning: point(left, extended)")
    assert "out of reach of right-arm" in rendered
    assert prepared.score is not None


def test_play_picks_a_description_and_an_unknown_one_is_an_error(tmp_path: Path) -> None:
    score = score_of(tmp_path, PHRASE, play="Hi")
    assert score.root == "Hi"
    path = tmp_path / "t.qsl"
    prepared = prepare([str(path)], play="Hello")
    assert prepared.score is None
    assert "no description named 'Hello'" in prepared.render(prepared.errors[0])


def test_a_part_tied_to_a_later_sibling_leaves_the_sequence_instead_of_deadlocking(
    tmp_path: Path,
) -> None:
    text = PHRASE.replace(
        "begin phrase P\n  Hi left-arm\n  Hi\n",
        'begin phrase P\n  synchro1 at (50) % from "A" "B"\n  A\n  B\n',
    ).replace("begin gesture Hi", "begin gesture A") + PHRASE.split("begin phrase")[0].replace(
        "begin gesture Hi", "begin gesture B"
    )
    score = score_of(tmp_path, text)
    a, b = named(score, "A"), named(score, "B")
    assert a.start == AtProgress(b.key, 0.5)
    assert b.start == WithParent()  # it took A's place at the head of the phrase
    assert a.estimate.start == pytest.approx(0.5 * b.estimate.duration, abs=1e-3)
