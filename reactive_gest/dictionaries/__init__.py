"""Sign dictionaries that ship with the engine, as QSL lexicon folders (docs/sigml.md).

``--lexicon NAME`` names one of them when no folder called NAME exists.
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).parent
#: Shipped dictionaries: name -> what it holds.
DICTIONARIES = {
    "ngt": "Sign Language of the Netherlands, 1,468 signs from the Performs project",
    "cospeech": "co-speech gestures for BML lexemes (BEAT, POINT, WAVE, ...: 16), strokes marked",
}


def dictionary_folder(name: str) -> Path | None:
    """The folder of the shipped dictionary ``name``, or None."""
    return HERE / name if name in DICTIONARIES else None
