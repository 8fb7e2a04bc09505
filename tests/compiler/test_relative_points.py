"""`point(here[, direction[, size]])`: places relative to where the hand is."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from reactive_gest.avatar.space import SIZE_FRACTIONS
from reactive_gest.compiler.pipeline import prepare
from reactive_gest.qsl import ast
from reactive_gest.qsl.formatter import format_document
from reactive_gest.qsl.parser import parse, parse_source_fast, parse_source_lark
from reactive_gest.score.model import SpatialTarget

from .test_compile import score_of

TEXT = """begin seq-gestem Steps
  pointing(point(near, chest))
  pointing(point(here, down, small))
  straight-line(point(here), point(here, right-forward, large))
  curve(point(here), point(here, up, small), point(here, left))
end seq-gestem
"""


def _points(tmp_path: Path, text: str) -> np.ndarray:
    score = score_of(tmp_path, text)
    (part,) = [p for p in score.parts if p.track is not None]
    assert part.track is not None
    return np.array([t.position for t in part.track.targets if isinstance(t, SpatialTarget)])


def test_both_readers_give_the_same_tree_and_fmt_keeps_it() -> None:
    fast = parse_source_fast(TEXT, "t.qsl")
    assert fast is not None and not fast.diagnostics
    assert fast.document == parse_source_lark(TEXT, "t.qsl").document
    assert format_document(parse(TEXT)) == TEXT
    first = fast.document.descriptions[0]
    assert isinstance(first, ast.SeqGestem)
    step = first.items[1]
    assert isinstance(step, ast.Movement)
    assert step.locations[0] == ast.RelativePoint(ast.Direction(vertical="down"), "small")


@pytest.mark.parametrize("size", ["small", "medium", "large"])
def test_a_step_goes_its_size_from_where_the_last_movement_ended(tmp_path: Path, size: str) -> None:
    text = (
        "begin seq-gestem S\n  pointing(point(right-forward))\n"
        f"  pointing(point(here, down, {size}))\nend seq-gestem\n"
    )
    points = _points(tmp_path, text)
    step = points[1] - points[0]
    reach = _reach()
    assert np.linalg.norm(step) == pytest.approx(SIZE_FRACTIONS[size] * reach, abs=1e-4)
    assert step / np.linalg.norm(step) == pytest.approx([0.0, 0.0, -1.0], abs=1e-6)


def test_every_place_of_a_movement_is_relative_to_its_start(tmp_path: Path) -> None:
    points = _points(tmp_path, TEXT)
    down, line_start, line_end = points[1], points[2], points[3]
    assert line_start == pytest.approx(down, abs=1e-5)  # point(here)
    step = line_end - line_start
    assert step[0] == pytest.approx(step[1], abs=1e-5) and step[0] > 0.0  # right-forward
    assert step[2] == pytest.approx(0.0, abs=1e-5)
    curve_start, curve_mid, curve_end = points[4], points[5], points[6]
    assert curve_start == pytest.approx(line_end, abs=1e-5)
    assert curve_mid[2] > curve_start[2]  # up, from the curve's start
    assert curve_end[0] < curve_start[0]  # left, from the curve's start too


def test_point_here_in_the_first_movement_is_an_error(tmp_path: Path) -> None:
    path = tmp_path / "t.qsl"
    path.write_text("begin seq-gestem S\n  pointing(point(here, up))\nend seq-gestem\n")
    prepared = prepare([str(path)])
    (err,) = prepared.errors
    assert "point(here) needs a movement before it" in err.message
    assert (err.span.start.line, err.span.start.column) == (2, 12)


def _reach() -> float:
    from reactive_gest.avatar import load_avatar

    return float(load_avatar().arm("right").reach)
