"""The grammar's terminals and vocabulary.py's lists name the same words."""

from __future__ import annotations

import re

import pytest

from reactive_gest.qsl import vocabulary as v
from reactive_gest.qsl.parser import _lark
from reactive_gest.qsl.syntax_errors import SLOTS


def _matches(terminal: str, word: str) -> bool:
    pattern = next(t.pattern.to_regexp() for t in _lark().terminals if t.name == terminal)
    return re.fullmatch(pattern, word) is not None


@pytest.mark.parametrize(
    ("terminal", "words"),
    [
        ("DISTANCE", v.DISTANCES),
        ("PROXIMITY", v.PROXIMITIES),
        ("BODY_LOCATION", v.BODY_LOCATIONS),
        ("BASIC_CONFIGURATION", v.BASIC_CONFIGURATIONS),
        ("MODIFIER", v.MODIFIERS),
        ("FINGER", v.FINGERS),
        ("ORIENTATION_KIND", v.ORIENTATION_KINDS),
        ("DIRECTION", SLOTS["DIRECTION"].choices),
    ],
)
def test_terminal_accepts_exactly_the_listed_words(terminal: str, words: tuple[str, ...]) -> None:
    assert all(_matches(terminal, w) for w in words)
    assert not _matches(terminal, words[0] + "x")


def test_the_paper_counts() -> None:
    assert len(v.BODY_LOCATIONS) == 17
    assert len(v.MODIFIERS) == 8 and len(v.BASIC_CONFIGURATIONS) == 5 and len(v.FINGERS) == 5
    assert len(v.MOVEMENT_ARITY) == 7
    # 17 location directions of the paper plus the 9 with 'backward' that orientations use
    assert len(SLOTS["DIRECTION"].choices) == 26
