"""The lexicon BML gestures name: the given one, with the co-speech lexicon that ships
(`dictionaries/cospeech`) beneath it: a description of the given lexicon takes the place
of a co-speech one with the same id."""

from __future__ import annotations

from dataclasses import replace

from ..qsl.lexicon import Lexicon
from ..qsl.loading import Loaded, load_files

COSPEECH = "cospeech"


def with_cospeech(given: Loaded) -> Loaded:
    """``given`` (checked) and the co-speech descriptions it does not define."""
    cospeech = load_files([], [COSPEECH])
    taken = set(given.lexicon.entries)
    kept = [
        replace(doc, descriptions=tuple(d for d in doc.descriptions if d.id not in taken))
        for doc in cospeech.lexicon.documents
    ]
    lexicon, _ = Lexicon.build([*given.lexicon.documents, *kept])
    return Loaded(lexicon, {**cospeech.texts, **given.texts}, list(given.diagnostics))
