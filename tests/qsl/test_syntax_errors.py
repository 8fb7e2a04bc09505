"""Syntax errors are positioned, say what was expected, and suggest the near miss."""

from __future__ import annotations

import pytest
from qsl_helpers import messages, seq


@pytest.mark.parametrize(
    ("item", "expected"),
    [
        (
            "pointing(point(contact, chess))",
            "2:27: 'chess' is not a body location [did you mean 'chest'?]",
        ),
        (
            "pointing(point(rigth))",
            "2:18: 'rigth' is not 'near' or 'contact' or a direction [did you mean 'right'?]",
        ),
        (
            "pointing(point(up, medium))",
            "2:22: 'medium' is not a distance [did you mean 'medial'?]",
        ),
        ("configuration(fits)", "2:17: 'fits' is not a basic configuration [did you mean 'fist'?]"),
        (
            "configuration(fist, f-sprad(index))",
            "2:23: 'f-sprad' is not a finger modifier [did you mean 'f-spread'?]",
        ),
        (
            "configuration(fist, f-spread(indx))",
            "2:32: 'indx' is not a finger [did you mean 'index'?]",
        ),
        (
            "orientation(up, forward, absolut)",
            "2:28: 'absolut' is not 'relative' or 'absolute' [did you mean 'absolute'?]",
        ),
        ("poiting(point(up))", "2:3: unknown primitive 'poiting' [did you mean 'pointing'?]"),
    ],
)
def test_a_misspelt_word_is_named_with_a_suggestion(item: str, expected: str) -> None:
    assert messages(seq(item))[0] == expected


def test_several_slips_in_one_file_are_all_reported() -> None:
    found = messages(seq("pointing(point(contact, chess))", "pointing(point(rigth-up, medium))"))
    assert len(found) == 3
    assert "chest" in found[0] and "right-up" in found[1] and "medial" in found[2]


def test_parent_is_an_error_that_suggests_parend() -> None:
    (msg,) = messages("parbegin elementary-gesture\nparent elementary-gesture\n")
    assert msg.startswith("2:1: ") and "did you mean 'parend'?" in msg


def test_misspelt_block_keyword() -> None:
    text = "begin gesture G\n  parbegn elementary-gesture\n" + seq("pointing(point(up))")
    assert messages(text)[0] == "2:3: unknown keyword 'parbegn' [did you mean 'parbegin'?]"


def test_wrong_arity_recalls_the_signature() -> None:
    (msg,) = messages(seq("straight-line(point(up), point(down), point(left))"))
    assert msg.startswith("2:39: unexpected ','; expected ')'")
    assert "straight-line takes straight-line(start, end)" in msg


def test_truncated_file_names_the_open_block() -> None:
    (msg,) = messages("begin gesture G\n  parbegin elementary-gesture\n")
    assert "the elementary-gesture begun at 2:3 is not closed" in msg
    assert "add 'parend elementary-gesture'" in msg


def test_bad_direction_combinations() -> None:
    found = messages(seq("pointing(point(left-right))"))
    assert found == [
        "2:18: direction 'left-right' names 'left' and 'right': a direction takes at most "
        "one of left/right, forward/backward, up/down"
    ]


def test_stray_characters_and_binary() -> None:
    assert messages("begin gesture G\n  )\nend gesture")[0].startswith("2:3: unexpected")
    assert messages("\x00\x01 begin")[0].startswith("1:1: unexpected '\\x00\\x01'")


def test_an_id_then_items_on_the_same_line_is_an_error() -> None:
    assert messages("begin seq-gestem moves pointing(point(up)) end seq-gestem")
