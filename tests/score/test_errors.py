"""Bad .score files give positioned errors: golden messages, one file per kind of mistake.

Each tests/score/bad/NAME.score has its expected output in NAME.txt: every diagnostic,
rendered as `reactive-gest score check` prints it. Set SCORE_GOLDEN_UPDATE=1 to rewrite
the .txt files after a deliberate change of wording, then review the diff.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from reactive_gest.qsl.diagnostics import render
from reactive_gest.score import ScoreError, parse_score, read_score

BAD = Path(__file__).parent / "bad"
CASES = sorted(p.stem for p in BAD.glob("*.score"))


def rendered(name: str) -> str:
    text = (BAD / f"{name}.score").read_text()
    result = read_score(text, f"{name}.score")
    assert not result.ok
    return "\n".join(render(d, text) for d in result.diagnostics) + "\n"


@pytest.mark.parametrize("name", CASES)
def test_bad_file_gives_its_golden_messages(name: str) -> None:
    got = rendered(name)
    golden = BAD / f"{name}.txt"
    if os.environ.get("SCORE_GOLDEN_UPDATE"):
        golden.write_text(got)
    assert got == golden.read_text()


def test_there_are_a_dozen_kinds_of_bad_file() -> None:
    assert len(CASES) >= 12


@pytest.mark.parametrize("name", CASES)
def test_strict_parse_raises_score_error_with_the_same_first_message(name: str) -> None:
    text = (BAD / f"{name}.score").read_text()
    with pytest.raises(ScoreError) as caught:
        parse_score(text, f"{name}.score")
    assert str(caught.value) == rendered(name).splitlines()[0]
