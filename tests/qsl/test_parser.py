"""The parser reads the whole of the paper's section 4.2 and the design decisions."""

from __future__ import annotations

import pytest

from reactive_gest.qsl import QslError, ast, parse
from reactive_gest.qsl.parser import parse_source


def only(text: str) -> ast.Description:
    (desc,) = parse(text).descriptions
    return desc


def first_item(text: str) -> ast.Item:
    desc = only(text)
    assert isinstance(desc, ast.SeqGestem)
    return desc.items[0]


def test_space_point_defaults_are_left_to_the_compiler() -> None:
    item = first_item("begin seq-gestem\n pointing(point(right-forward-up))\nend seq-gestem")
    assert isinstance(item, ast.Movement)
    (loc,) = item.locations
    assert isinstance(loc, ast.SpacePoint)
    assert loc.direction == ast.Direction("right", "forward", "up")
    assert loc.distance is None


@pytest.mark.parametrize("distance", ["proximal", "medial", "distal", "extended"])
def test_every_distance_is_read(distance: str) -> None:
    item = first_item(f"begin seq-gestem\n pointing(point(up, {distance}))\nend seq-gestem")
    assert isinstance(item, ast.Movement)
    assert item.locations[0] == ast.SpacePoint(ast.Direction(vertical="up"), distance)  # type: ignore[arg-type]


def test_body_point_with_side() -> None:
    item = first_item("begin seq-gestem\n pointing(point(contact, ear, right))\nend seq-gestem")
    assert isinstance(item, ast.Movement)
    assert item.locations[0] == ast.BodyPoint("contact", "ear", ast.Direction("right"))


def test_bare_point_means_pointing() -> None:
    bare = first_item("begin seq-gestem\n point(near, chin)\nend seq-gestem")
    full = first_item("begin seq-gestem\n pointing(point(near, chin))\nend seq-gestem")
    assert bare == full


@pytest.mark.parametrize(
    ("call", "n_locations", "count"),
    [
        ("pointing(point(up))", 1, None),
        ("straight-line(point(right-up), point(right-forward-up))", 2, None),
        ("curve(point(right), point(up), point(left))", 3, None),
        ("ellipse(point(right), point(up), point(left), point(down))", 4, None),
        ("wave(point(right), point(up), point(left), 3)", 3, 3),
        ("zigzag(point(right), point(up), point(left), 2)", 3, 2),
        ("spiral(point(up), point(forward), point(forward), 4)", 3, 4),
    ],
)
def test_movement_primitives_and_their_arities(
    call: str, n_locations: int, count: int | None
) -> None:
    item = first_item(f"begin seq-gestem\n {call}\nend seq-gestem")
    assert isinstance(item, ast.Movement)
    assert len(item.locations) == n_locations
    assert item.count == count


def test_modifiers_with_and_without_prefix_and_separators() -> None:
    a = first_item("begin seq-gestem\n configuration(stretched, angle(index))\nend seq-gestem")
    b = first_item("begin seq-gestem\n configuration(stretched, f-angle(index))\nend seq-gestem")
    assert a == b == ast.Configuration("stretched", (ast.Modifier("f-angle", ("index",)),))
    c = first_item(
        "begin seq-gestem\n configuration(fist, f-crossing(index middle) f-foldup(thumb))\n"
        "end seq-gestem"
    )
    assert isinstance(c, ast.Configuration)
    assert [m.kind for m in c.modifiers] == ["f-crossing", "f-foldup"]
    assert c.modifiers[0].fingers == ("index", "middle")


def test_orientation_kind_is_optional() -> None:
    item = first_item("begin seq-gestem\n orientation(down, left, absolute)\nend seq-gestem")
    assert item == ast.Orientation(
        ast.Direction(vertical="down"), ast.Direction("left"), "absolute"
    )
    item = first_item("begin seq-gestem\n orientation(up, forward)\nend seq-gestem")
    assert isinstance(item, ast.Orientation) and item.kind is None


def test_multi_word_and_quoted_ids_are_the_same_id() -> None:
    bare = only("begin gesture Thank you\nend gesture")
    quoted = only('begin gesture "Thank you"\nend gesture')
    assert bare.id == quoted.id == "Thank you"


def test_keywords_of_other_places_may_stand_in_ids() -> None:
    assert only("begin gesture Thumbs up point\nend gesture").id == "Thumbs up point"


def test_crowd_puts_the_seq_gestem_id_on_the_next_line() -> None:
    desc = only(
        "begin seq-gestem\n  config-crowd\n    configuration(stretched, angle(index))\n"
        "    configuration(stretched, angle(middle)) end seq-gestem\n"
    )
    assert isinstance(desc, ast.SeqGestem)
    assert desc.id == "config-crowd"
    assert len(desc.items) == 2


def test_header_directives_on_the_header_line_or_the_lines_after() -> None:
    same_line = only(
        "parbegin elementary-gesture Sweep right-arm repeat(3) shape\n"
        "  begin seq-gestem straight-line(point(right), point(left)) end seq-gestem\n"
        "parend elementary-gesture"
    )
    next_lines = only(
        "parbegin elementary-gesture Sweep\nright-arm\n  repeat(3)    shape\n"
        "  begin seq-gestem straight-line(point(right), point(left)) end seq-gestem\n"
        "parend elementary-gesture"
    )
    assert same_line == next_lines
    assert isinstance(same_line, ast.ElementaryGesture)
    assert same_line.arm == "right-arm"
    assert same_line.rules == (ast.Repeat(3, ("shape",)),)


def test_end_elementary_gesture_is_accepted_as_a_closer() -> None:
    desc = only("parbegin elementary-gesture\nend elementary-gesture")
    assert isinstance(desc, ast.ElementaryGesture)


def test_phrase_lines_name_gestures_with_an_arm() -> None:
    desc = only("begin phrase Thanks\n  Thank you right-arm\n  Me\nend phrase")
    assert isinstance(desc, ast.Phrase)
    assert desc.children == (ast.Reference("Thank you", "right-arm"), ast.Reference("Me"))


def test_synchro_rules_are_read_with_units() -> None:
    desc = only(
        'begin gesture G\n  synchro1 at (50) % from A "B c"\n  synchro2 at (1.5) sec from A B\n'
        "  synchro-abs after (200) ms A\nend gesture"
    )
    assert desc.rules == (
        ast.Synchro1(50.0, "A", "B c"),
        ast.Synchro2(ast.Duration(1.5, "sec"), "A", "B"),
        ast.SynchroAbs(ast.Duration(200.0, "ms"), "A"),
    )
    assert desc.rules[2].delay.seconds == pytest.approx(0.2)  # type: ignore[union-attr]


def test_comments_are_blank_space_and_are_kept() -> None:
    doc = parse("# top\nbegin gesture G # trailing\nend gesture\n")
    assert doc.descriptions[0].id == "G"
    assert [(c.line, c.trailing) for c in doc.comments] == [(1, False), (2, True)]


def test_spans_locate_nodes() -> None:
    doc = parse("begin seq-gestem\n  pointing(point(up))\nend seq-gestem\n", "f.qsl")
    item = doc.descriptions[0].items[0]  # type: ignore[union-attr]
    assert str(item.span) == "f.qsl:2:3"
    assert item.span.end == ast.Position(2, 22)


def test_direction_order_is_normalised_with_a_warning() -> None:
    result = parse_source("begin seq-gestem\n pointing(point(up-right))\nend seq-gestem")
    assert result.ok and result.document is not None
    item = result.document.descriptions[0].items[0]  # type: ignore[union-attr]
    assert item.locations[0].direction.name == "right-up"  # type: ignore[union-attr]
    (warn,) = result.diagnostics
    assert warn.severity == "warning" and "right-up" in (warn.hint or "")


def test_strict_parse_raises_the_projects_error() -> None:
    with pytest.raises(QslError) as info:
        parse("begin gesture\n", "broken.qsl")
    assert info.value.diagnostics[0].span.source == "broken.qsl"
