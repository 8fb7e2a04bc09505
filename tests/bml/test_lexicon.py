"""The lexicon BML gestures name: the given one over the co-speech one."""

from __future__ import annotations

from reactive_gest.bml.lexicon import with_cospeech
from reactive_gest.qsl.loading import load_texts
from reactive_gest.qsl.sources import SourceText

MINE = """begin gesture BEAT
  parbegin elementary-gesture
    begin seq-gestem
      pointing(point(left-forward-up))
    end seq-gestem
  parend elementary-gesture
end gesture
"""


def test_a_given_description_takes_the_place_of_the_co_speech_one() -> None:
    merged = with_cospeech(load_texts([SourceText("mine.qsl", MINE)]))
    beat = merged.lexicon.get("BEAT")
    assert beat is not None and beat.span.source == "mine.qsl"
    assert merged.lexicon.get("WAVE") is not None  # the rest of the co-speech lexicon
    assert merged.ok


def test_every_co_speech_lexeme_marks_its_stroke() -> None:
    merged = with_cospeech(load_texts([]))
    names = {
        "BEAT",
        "POINT",
        "WAVE",
        "OFFER",
        "OPEN",
        "STOP",
        "SHRUG",
        "COUNT",
        "ME",
        "YOU",
        "NEGATION",
        "CALM",
        "CYCLE",
        "CHOP",
        "SWEEP",
    }
    assert names <= set(merged.lexicon.entries)
    for name in names:
        text = repr(merged.lexicon.get(name))
        assert "id='stroke'" in text, name
