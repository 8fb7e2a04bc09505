"""`verify`: each requirement of the QSL measured on the motion, and failing when the
motion does not do what the QSL says."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
from perform_helpers import performed, prepared

from reactive_gest.cli import main
from reactive_gest.motion import Motion
from reactive_gest.qsl.loading import load_files
from reactive_gest.verify.checks import Check
from reactive_gest.verify.motion_checks import body_check, synchro_checks
from reactive_gest.verify.performance import Performance, items_by_place
from reactive_gest.verify.run import verify_files
from reactive_gest.verify.targets import TargetChecks

TOUCH = """begin gesture Touch
  parbegin elementary-gesture left-arm
    begin seq-gestem
      pointing(point(forward, medial))
    end seq-gestem
  parend elementary-gesture
  parbegin elementary-gesture right-arm
    begin seq-gestem
      configuration(fist)
    end seq-gestem
    begin seq-gestem
      pointing(point(contact, chin))
      pointing(point(near, chest))
      pointing(point(right-forward, distal))
      pointing(point(contact, hand))
    end seq-gestem
  parend elementary-gesture
end gesture
"""

SYNCHRO = """begin gesture Timed
  synchro1 at (50) % from Second First
  parbegin elementary-gesture First right-arm
    begin seq-gestem
      pointing(point(right-forward, distal))
    end seq-gestem
  parend elementary-gesture
  parbegin elementary-gesture Second left-arm
    begin seq-gestem
      pointing(point(left-forward, medial))
    end seq-gestem
  parend elementary-gesture
end gesture
"""


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("verify")
    (out / "touch.qsl").write_text(TOUCH)
    (out / "synchro.qsl").write_text(SYNCHRO)
    (out / "reach.qsl").write_text(
        "begin seq-gestem Reach\n  pointing(point(left-backward, extended))\nend seq-gestem\n"
    )
    (out / "forehead.qsl").write_text(
        "begin seq-gestem Forehead\n  pointing(point(contact, forehead))\nend seq-gestem\n"
    )
    return out


def _by(checks: tuple[Check, ...], what: str) -> list[Check]:
    return [c for c in checks if c.what == what]


def test_a_sign_performed_as_written_passes_every_requirement(folder: Path) -> None:
    (result,) = verify_files([str(folder / "touch.qsl")]).results
    assert result.ok, [c for c in result.checks if not c.ok]
    contacts = _by(result.checks, "contact")
    assert [c.label for c in contacts] == ["point(contact, chin)", "point(contact, hand)"]
    assert all(0.0 <= c.measured <= 1.0 for c in contacts)
    (near,) = _by(result.checks, "near")
    assert 0.5 <= near.measured <= 7.0
    assert len(_by(result.checks, "place")) == 2
    (shape,) = _by(result.checks, "shape")
    assert shape.label == "configuration(fist)"
    assert _by(result.checks, "body")[0].ok
    assert len(_by(result.checks, "profile")) >= 4
    assert contacts[0].where.endswith("touch.qsl:12:7")


def test_the_hand_at_the_forehead_touches_it_with_no_finger_inside(folder: Path) -> None:
    (result,) = verify_files([str(folder / "forehead.qsl")]).results
    (body,) = _by(result.checks, "body")
    assert body.ok, body.detail
    (contact,) = _by(result.checks, "contact")
    assert contact.measured < 2.0


def test_a_contact_fails_when_the_hand_stops_short(folder: Path) -> None:
    """The same checks on the motion with the right hand moved 8 cm up: they fail."""
    p, motion = prepared(TOUCH), performed(TOUCH)
    assert p.score is not None
    source = next(part.origin.path for part in p.score.parts if part.origin is not None)
    items = items_by_place(tuple(load_files([source], []).documents.values()))

    def checks(m: Motion) -> list[Check]:
        performance = Performance(m, p.score, items)  # type: ignore[arg-type]
        return list(TargetChecks(performance, p.avatar, set()).all())

    assert all(c.ok for c in checks(motion))
    right = [i for i, n in enumerate(motion.point_names) if n.startswith("right_")]
    points = motion.points.copy()
    points[:, right, 2] += 0.08
    moved = dataclasses.replace(motion, points=points)
    failed = {c.label for c in checks(moved) if not c.ok}
    assert {"point(contact, chin)", "point(contact, hand)"} <= failed


def test_a_synchro_rule_is_measured_on_what_was_performed(folder: Path) -> None:
    (result,) = verify_files([str(folder / "synchro.qsl")]).results
    (rule,) = _by(result.checks, "synchro")
    assert rule.label.startswith("Second at 50 % of ")
    assert np.isfinite(rule.measured)


def test_a_synchro_rule_fails_when_the_part_starts_late() -> None:
    score, motion = prepared(SYNCHRO).score, performed(SYNCHRO)
    assert score is not None
    second = next(p.key for p in score.parts if p.name == "Second")
    late = tuple(
        dataclasses.replace(e, t=e.t + 0.1) if e.kind == "started" and e.key == second else e
        for e in motion.events
    )
    on_time = list(synchro_checks(Performance(motion, score, {})))
    shifted = list(synchro_checks(Performance(dataclasses.replace(motion, events=late), score, {})))
    assert on_time[0].ok
    assert shifted[0].measured == pytest.approx(100.0, abs=on_time[0].measured + 1e-6)
    assert not shifted[0].ok


def test_the_body_check_sees_a_hand_pushed_into_the_chest() -> None:
    p, motion = prepared(TOUCH), performed(TOUCH)
    assert p.score is not None
    points = motion.points.copy()
    k = motion.point_names.index("right_index_tip")
    chest = motion.point_names.index("chest")
    points[50, k] = points[50, chest] - np.array([0.0, 0.03, 0.0])  # 3 cm behind the skin
    performance = Performance(dataclasses.replace(motion, points=points), p.score, {})
    check = body_check(performance, p.avatar)
    assert not check.ok and check.measured == pytest.approx(3.0, abs=0.2)
    assert "right_index_tip into the torso" in check.detail


def test_the_command_prints_a_table_and_exits_1_on_a_failure(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["verify", str(folder / "touch.qsl")]) == 0
    out = capsys.readouterr().out
    assert "Touch: ok" in out and "point(contact, chin)" in out
    assert "1 of 1 description performed as written" in out
    assert main(["verify", str(folder / "reach.qsl"), "--json"]) == 1
    (entry,) = json.loads(capsys.readouterr().out)
    assert entry["description"] == "Reach" and not entry["ok"]
    (place,) = [c for c in entry["checks"] if c["what"] == "place"]
    assert not place["ok"] and "out of reach" in place["detail"]


def test_the_command_refuses_bad_files_with_their_position(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.qsl"
    bad.write_text("begin seq-gestem X\n  pointing(point(nowhere, medial))\nend seq-gestem\n")
    assert main(["verify", str(bad)]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:2:" in err
    assert main(["verify", str(bad.with_name("missing.qsl"))]) == 1


def test_only_the_descriptions_nothing_else_names_are_verified(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    text = """begin seq-gestem Part
  pointing(point(forward, medial))
end seq-gestem

begin gesture Whole
  parbegin elementary-gesture right-arm
    Part
  parend elementary-gesture
end gesture
"""
    path = tmp_path / "two.qsl"
    path.write_text(text)
    assert [r.description for r in verify_files([str(path)]).results] == ["Whole"]
    assert [r.description for r in verify_files([str(path)], play="Part").results] == ["Part"]
    monkeypatch.chdir(tmp_path)  # a file of the lexicon folder too, named relative to it
    assert [r.description for r in verify_files(["two.qsl"], ["."]).results] == ["Whole"]
