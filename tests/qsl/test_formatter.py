"""The canonical formatter: stable, lossless for the tree, keeps every comment."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from qsl_strategies import documents

from reactive_gest.qsl import ast, parse
from reactive_gest.qsl.formatter import format_document

EXAMPLES = sorted((Path(__file__).parents[2] / "examples").glob("*.qsl"))


@given(documents)
@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_random_trees_survive_format_then_parse(doc: ast.Document) -> None:
    text = format_document(doc)
    assert parse(text) == doc


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_examples_are_canonical(path: Path) -> None:
    text = path.read_text()
    assert format_document(parse(text)) == text


PAPER_STYLE = """\
# the paper's layout
begin seq-gestem
  config-crowd
    configuration(stretched, angle(index))   # no f- prefix
    configuration(stretched, angle(middle)) end seq-gestem
parbegin elementary-gesture
right-arm
  repeat(3)    config-crowd
    begin seq-gestem straight-line(point(right, medial), point(left,
      medial)) end seq-gestem
    begin seq-gestem orientation(down, left, absolute) end seq-gestem
    begin seq-gestem point(forward-right-up) end seq-gestem
end elementary-gesture
"""


def test_formatting_is_stable_and_keeps_the_tree_and_comments() -> None:
    once = format_document(parse(PAPER_STYLE))
    twice = format_document(parse(once))
    assert once == twice
    assert parse(once) == parse(PAPER_STYLE)
    assert "# the paper's layout" in once and "# no f- prefix" in once
    assert "parend elementary-gesture" in once
    assert "pointing(point(right-forward-up))" in once
    assert "configuration(stretched, f-angle(index))  # no f- prefix" in once


def test_ids_that_would_read_otherwise_are_quoted() -> None:
    doc = ast.Document(
        (ast.Gesture("Wave repeat", ()), ast.SeqGestem("point up", (ast.Configuration("fist"),)))
    )
    text = format_document(doc)
    assert 'begin gesture "Wave repeat"' in text and 'begin seq-gestem "point up"' in text
    assert parse(text) == doc
