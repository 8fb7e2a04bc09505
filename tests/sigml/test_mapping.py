"""SiGML signs written for these tests, to QSL: each construct as docs/sigml.md says."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from reactive_gest.compiler.pipeline import prepare
from reactive_gest.qsl import ast
from reactive_gest.qsl.formatter import format_item
from reactive_gest.sigml.handshapes import letters_vector, palm_vector
from reactive_gest.sigml.importing import gloss_id, sigml_document


def _sign(manual: str, attrs: str = "", nonmanual: str = "", gloss: str = "T") -> str:
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n<sigml>\n'
        f'<hamgestural_sign gloss="{gloss}">\n<sign_nonmanual>{nonmanual}</sign_nonmanual>\n'
        f"<sign_manual {attrs}>\n{manual}\n</sign_manual>\n</hamgestural_sign>\n</sigml>\n"
    )


def _arms(text: str) -> dict[str, list[list[str]]]:
    """Each arm's seq-gestems as lists of canonical items."""
    doc = sigml_document(text, "t.sigml")
    assert doc.document is not None, doc.diagnostics
    (gesture,) = doc.document.descriptions
    assert isinstance(gesture, ast.Gesture)
    out: dict[str, list[list[str]]] = {}
    for eg in gesture.children:
        assert isinstance(eg, ast.ElementaryGesture) and eg.arm is not None
        out[eg.arm] = [
            [format_item(i) for i in sg.items]
            for sg in eg.children
            if isinstance(sg, ast.SeqGestem)
        ]
    return out


def _warnings(text: str) -> list[str]:
    return [
        f"{d.span.start.line}: {d.message}" for d in sigml_document(text, "t.sigml").diagnostics
    ]


@pytest.mark.parametrize(
    ("attrs", "qsl"),
    [
        ('handshape="flat"', "configuration(stretched)"),
        ('handshape="fist"', "configuration(fist)"),
        ('handshape="fist" thumbpos="out"', "configuration(fist, f-spread(thumb))"),
        ('handshape="finger2"', "configuration(fist, f-spread(index), f-clenched(index))"),
        ('handshape="finger23spread"', "configuration(fist, f-spread(index, middle))"),
        (
            'handshape="finger2" specialfingers="5"',
            "configuration(fist, f-spread(little), f-clenched(little))",
        ),
        ('handshape="finger2345" thumbpos="across"', "configuration(spread, f-foldup(thumb))"),
        ('handshape="pinch12"', "configuration(stretched, f-contact(thumb, index))"),
        (
            'handshape="flat" mainbend="bent"',
            "configuration(stretched, f-angle(index, middle, ring, little))",
        ),
        ('handshape="flat" bend2="hooked"', "configuration(stretched, f-hook(index))"),
    ],
)
def test_hand_shapes(attrs: str, qsl: str) -> None:
    arms = _arms(_sign(f'<handconfig {attrs}/><location_bodyarm location="chest"/>'))
    assert arms["right-arm"][0] == [qsl]


def test_the_palm_dial_turns_with_the_fingers() -> None:
    out, up = letters_vector("o", False), letters_vector("u", False)
    assert out is not None and up is not None
    assert palm_vector(out, letters_vector("d", False)) == pytest.approx([0, 0, -1])  # type: ignore[arg-type]
    # fingers up: the dial's "up" is towards the signer, its "down" away
    assert palm_vector(up, letters_vector("u", False)) == pytest.approx([0, -1, 0])  # type: ignore[arg-type]
    assert palm_vector(up, letters_vector("d", False)) == pytest.approx([0, 1, 0])  # type: ignore[arg-type]
    arms = _arms(
        _sign(
            '<handconfig handshape="flat" extfidir="u" palmor="l"/><location_bodyarm location="chest"/>'
        )
    )
    assert arms["right-arm"][1] == ["orientation(left, up, absolute)"]


def test_locations_contacts_and_sides() -> None:
    arms = _arms(
        _sign(
            '<handconfig handshape="flat"/>'
            '<location_bodyarm contact="touch" location="chin"/>'
            '<tgt_motion><location_bodyarm contact="close" location="cheek" side="left_at"/></tgt_motion>'
            '<tgt_motion><location_bodyarm location="shoulders"/></tgt_motion>'
        )
    )
    assert arms["right-arm"][1] == [
        "pointing(point(contact, chin))",
        "pointing(point(near, cheek, left))",
        "pointing(point(up, medial))",
    ]


def test_a_directed_motion_is_a_step_from_where_the_hand_is() -> None:
    text = _sign(
        '<handconfig handshape="flat"/><location_bodyarm contact="close" location="chest"/>'
        '<directedmotion direction="do" size="small"/><directedmotion direction="r" curve="u"/>'
    )
    moves = _arms(text)["right-arm"][1]
    assert moves[1] == "pointing(point(here, forward-down, small))"
    assert (
        moves[2] == "curve(point(here), point(here, right-up, small), point(here, right, medium))"
    )


def test_a_circle_is_an_ellipse_that_starts_at_the_hand() -> None:
    moves = _arms(
        _sign(
            '<handconfig handshape="flat"/><location_bodyarm location="chest"/><circularmotion axis="o" size="small"/>'
        )
    )["right-arm"][1]
    assert moves[1].startswith("ellipse(point(here), ")
    # about the out axis, starting from below: the hand goes round in the frontal plane
    assert "point(here, up, medium)" in moves[1]


def test_repeated_from_the_start_goes_back_each_time() -> None:
    moves = _arms(
        _sign(
            '<handconfig handshape="flat"/><location_bodyarm contact="touch" location="chest"/>'
            '<rpt_motion repetition="fromstart_several"><directedmotion direction="o"/></rpt_motion>'
        )
    )["right-arm"][1]
    back, step = "pointing(point(contact, chest))", "pointing(point(here, forward, medium))"
    assert moves == [back, step, back, step, back, step]


def test_lr_symm_mirrors_the_other_hand_and_split_gives_each_its_own() -> None:
    arms = _arms(
        _sign(
            '<handconfig handshape="flat" extfidir="ol" palmor="l"/>'
            '<location_bodyarm contact="close" location="cheek" side="right_at"/>'
            '<directedmotion direction="r"/>'
            '<split_handconfig><handconfig handshape="fist"/><handconfig handshape="finger2"/></split_handconfig>',
            'both_hands="true" lr_symm="true"',
        )
    )
    right, left = arms["right-arm"], arms["left-arm"]
    assert right[2] == [
        "pointing(point(near, cheek, right))",
        "pointing(point(here, right, medium))",
    ]
    assert left[2] == ["pointing(point(near, cheek, left))", "pointing(point(here, left, medium))"]
    assert right[1] == ["orientation(left-backward, left-forward, absolute)"]
    assert left[1] == ["orientation(right-backward, right-forward, absolute)"]
    assert right[0][-1] == "configuration(fist)"
    assert left[0][-1] == "configuration(fist, f-spread(index), f-clenched(index))"


def test_a_hand_constellation_puts_the_other_hand_at_the_place_and_this_one_at_it() -> None:
    arms = _arms(
        _sign(
            '<handconfig handshape="flat"/>'
            '<handconstellation contact="touch"><location_hand location="palm"/><location_hand location="handback"/>'
            '<location_bodyarm location="chest"/></handconstellation>',
            'both_hands="true" lr_symm="true"',
        )
    )
    assert arms["left-arm"][1] == ["pointing(point(forward, proximal))"]
    assert arms["right-arm"][1] == ["pointing(point(contact, hand))"]


def test_a_one_handed_sign_on_the_other_hand_holds_that_hand_in_front(tmp_path: Path) -> None:
    text = _sign(
        '<handconfig handshape="finger2"/>'
        '<location_hand contact="touch" location="palm"/>'
        '<directedmotion direction="o" size="small"/>'
    )
    arms = _arms(text)
    assert arms["right-arm"][-1][0] == "pointing(point(contact, hand))"
    assert arms["left-arm"] == [
        ["configuration(stretched)"],
        ["pointing(point(forward-down, proximal))"],
    ]
    assert any("does not place" in w for w in _warnings(text))
    # the contact is then made where that hand is (at rest it was out of reach)
    path = tmp_path / "t.sigml"
    path.write_text(text)
    prepared = prepare([str(path)])
    assert prepared.score is not None
    assert not [d for d in prepared.diagnostics if "out of reach" in d.message]


def test_what_qsl_cannot_say_is_warned_at_its_element() -> None:
    text = _sign(
        '<handconfig handshape="flat" second_handshape="fist"/>\n'
        '<location_bodyarm location="chest"/>\n<wristmotion motion="swinging"/>\n'
        '<directedmotion direction="u" fast="true"/>',
        nonmanual='<mouthing_tier><mouth_picture picture="aap"/></mouthing_tier>'
        '<head_tier><head_movement movement="NO"/></head_tier>',
    )
    warnings = _warnings(text)
    assert any(w.startswith("4: ") and "head_tier" in w for w in warnings)
    assert any(w.startswith("6: ") and "second_handshape" in w for w in warnings)
    assert any(w.startswith("8: ") and "wristmotion" in w for w in warnings)
    assert any(w.startswith("9: ") and "fast=true" in w for w in warnings)
    assert not any("mouth" in w for w in warnings)  # the mouthing goes to the caption


def test_an_exact_sign_has_no_warning_and_compiles(tmp_path: Path) -> None:
    text = _sign(
        '<handconfig handshape="finger2" extfidir="u" palmor="l"/>'
        '<location_bodyarm contact="touch" location="chin"/><directedmotion direction="o" size="small"/>'
    )
    doc = sigml_document(text, "t.sigml")
    assert not doc.diagnostics and doc.signs[0].imported.status == "exact"
    path = tmp_path / "t.sigml"
    path.write_text(text)
    prepared = prepare([str(path)])
    assert not prepared.errors and prepared.score is not None
    targets = [
        t
        for p in prepared.score.parts
        if p.track is not None and p.track.chain == "right-arm"
        for t in p.track.targets
    ]
    chin, step = np.array(targets[0].position), np.array(targets[1].position)  # type: ignore[union-attr]
    assert step[1] - chin[1] > 0.04  # the step goes out, away from the chin


@pytest.mark.parametrize(
    ("gloss", "expected"),
    [
        ("AANKLEDEN", "AANKLEDEN"),
        ("HOND(DIER)", "HOND_DIER"),
        ("a b/c", "a_b_c"),
        ("", "sign"),
        ("..", "sign"),
    ],
)
def test_glosses_become_ids_and_file_names(gloss: str, expected: str) -> None:
    assert gloss_id(gloss) == expected
