"""`score fmt` keeps comments beside the lines they annotate."""

from __future__ import annotations

from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st
from score.score_strategies import scores

from reactive_gest.score import format_score, read_score
from reactive_gest.score import model as m

EXAMPLE = Path(__file__).parents[2] / "examples" / "wave_hello.score"


def reformat(text: str) -> str:
    parsed = read_score(text, "c.score")
    assert parsed.ok and parsed.score is not None, parsed.diagnostics
    return format_score(parsed.score, parsed.comments)


def test_the_example_is_canonical_comments_included() -> None:
    text = EXAMPLE.read_text()
    assert reformat(text) == text


def test_trailing_comments_stay_on_their_line_and_hashes_in_strings_are_not_comments() -> None:
    text = (
        '# head\nscore root "a#b"  # the root\n\n'
        'part "a#b" seq-gestem right-arm  # header\n'
        "  track right-arm\n"
        "    # before the target\n"
        '    spatial (0, 0.3, 1.2) m accuracy 0.02 m window 0 s from "x#y.qsl":1:1  # end\n'
        "# the last word\n"
    )
    assert reformat(text) == text.replace("# the last word", "\n# the last word")


def test_comments_move_with_their_clause_when_clauses_are_reordered() -> None:
    text = (
        'score root "A"\n\npart "A" seq-gestem right-arm\n'
        "  track right-arm\n    spatial (0, 0.3, 1.2) m accuracy 0.02 m window 0 s\n"
        "  # twice\n  repeat 2\n"
    )
    assert reformat(text) == (
        'score root "A"\n\npart "A" seq-gestem right-arm\n  # twice\n  repeat 2\n'
        "  track right-arm\n    spatial (0, 0.3, 1.2) m accuracy 0.02 m window 0 s\n"
    )


@settings(max_examples=60, deadline=None)
@given(scores(max_parts=6), st.data())
def test_comments_before_any_line_of_a_canonical_file_survive_fmt(
    score: m.Score, data: st.DataObject
) -> None:
    lines = format_score(score).splitlines()
    out = []
    for n, line in enumerate(lines):
        continued = line.startswith("  children") and lines[n - 1].startswith("  children")
        if line and not continued and data.draw(st.booleans()):
            indent = line[: len(line) - len(line.lstrip())]
            out.append(f"{indent}# note {n}")
        out.append(line)
    text = "\n".join(out) + "\n"
    assert reformat(text) == text
