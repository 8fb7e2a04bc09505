"""How long a speech lasts and when its sync markers come.

Where espeak-ng is installed, the speech is synthesised by its library (libespeak-ng,
through ctypes) as one utterance, its markers as SSML ``<mark>``s: each marker's time is
where the synthesiser says the mark fell in the audio, the audio that `render` puts in
the video. Elsewhere a speaking-rate model gives the times (docs/bml.md, "Speech"):
0.245 s per syllable (a syllable is a run of vowels in a word, at least one per word:
about 175 words a minute, espeak-ng's default rate), a 0.3 s pause after ``.``, ``!`` or
``?`` and 0.15 s after ``,``, ``;`` or ``:``. Which of the two was used travels in the
`predictionFeedback`.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import re
import threading
from dataclasses import dataclass, field
from functools import cache
from typing import Any, Literal
from xml.sax.saxutils import escape, quoteattr

import numpy as np

from .model import SpeechText

Timing = Literal["espeak-ng", "rate-model"]
SECONDS_PER_SYLLABLE = 0.245
SENTENCE_PAUSE = 0.3
CLAUSE_PAUSE = 0.15
_VOWELS = re.compile(r"[aeiouy]+", re.IGNORECASE)
_WORD = re.compile(r"[^\W\d_]+|\d+")


@dataclass(frozen=True)
class SpokenSpeech:
    """A speech's timing: its length, each marker's time from its start, how they were
    found, and the audio (16-bit mono samples at ``sample_rate``) when synthesised."""

    duration: float
    markers: dict[str, float]
    timing: Timing
    audio: np.ndarray | None = field(default=None, compare=False, repr=False)
    sample_rate: int = 0


def speak(text: SpeechText, use_synthesiser: bool = True) -> SpokenSpeech:
    """The timing (and audio) of a speech: synthesised if possible, else the rate model."""
    synth = synthesiser() if use_synthesiser else None
    if synth is not None:
        spoken = synth.say(text)
        if spoken is not None:
            return spoken
    return rate_model(text)


def rate_model(text: SpeechText) -> SpokenSpeech:
    """The speaking-rate model's timing of a speech."""
    t = 0.0
    markers: dict[str, float] = {}
    for i, piece in enumerate(text.pieces):
        if i > 0:
            markers[text.markers[i - 1]] = round(t, 6)
        t += piece_seconds(piece)
    return SpokenSpeech(round(t, 6), markers, "rate-model")


def piece_seconds(piece: str) -> float:
    """How long the rate model takes to say a piece of text."""
    syllables = sum(max(1, len(_VOWELS.findall(w))) for w in _WORD.findall(piece))
    pauses = sum(SENTENCE_PAUSE for c in piece if c in ".!?")
    pauses += sum(CLAUSE_PAUSE for c in piece if c in ",;:")
    return syllables * SECONDS_PER_SYLLABLE + pauses


class _Event(ctypes.Structure):
    """espeak_EVENT (speak_lib.h): what the synthesiser reports with each audio chunk."""

    _fields_ = [
        ("type", ctypes.c_int),
        ("unique_identifier", ctypes.c_uint),
        ("text_position", ctypes.c_int),
        ("length", ctypes.c_int),
        ("audio_position", ctypes.c_int),  # ms from the start of the utterance
        ("sample", ctypes.c_int),
        ("user_data", ctypes.c_void_p),
        ("id", ctypes.c_void_p),  # for a mark: its name (a char *)
    ]


_CALLBACK = ctypes.CFUNCTYPE(
    ctypes.c_int, ctypes.POINTER(ctypes.c_short), ctypes.c_int, ctypes.POINTER(_Event)
)
_SYNCHRONOUS = 0x02  # AUDIO_OUTPUT_SYNCHRONOUS: espeak_Synth returns with all the audio
_LIST_END, _MARK = 0, 3  # espeakEVENT_LIST_TERMINATED, espeakEVENT_MARK
_UTF8_SSML = 0x01 | 0x10  # espeakCHARS_UTF8 | espeakSSML


class Synthesiser:
    """libespeak-ng in this process: one utterance at a time (the library keeps global
    state), its audio and where its marks fell."""

    def __init__(self, lib: Any) -> None:
        self._lib = lib
        self._lock = threading.Lock()
        self.rate = int(lib.espeak_Initialize(_SYNCHRONOUS, 0, None, 0))
        lib.espeak_SetVoiceByName(b"en")
        lib.espeak_Synth.argtypes = [
            ctypes.c_char_p,
            ctypes.c_size_t,
            ctypes.c_uint,
            ctypes.c_int,
            ctypes.c_uint,
            ctypes.c_uint,
            ctypes.c_void_p,
            ctypes.c_void_p,
        ]
        self._chunks: list[np.ndarray] = []
        self._marks: dict[str, float] = {}
        self._callback = _CALLBACK(self._heard)  # kept: the library holds the pointer
        lib.espeak_SetSynthCallback(self._callback)

    def _heard(self, wav: Any, n: int, events: Any) -> int:
        if n > 0 and wav:
            self._chunks.append(np.ctypeslib.as_array(wav, shape=(n,)).astype(np.int16))
        i = 0
        while events[i].type != _LIST_END:
            if events[i].type == _MARK and events[i].id:
                name = ctypes.cast(events[i].id, ctypes.c_char_p).value or b""
                self._marks[name.decode("utf-8", "replace")] = events[i].audio_position / 1000
            i += 1
        return 0

    def say(self, text: SpeechText) -> SpokenSpeech | None:
        """The speech spoken; None if the synthesiser failed."""
        ssml = "".join(
            escape(piece) + (f"<mark name={quoteattr(f'm{i}')}/>" if i < len(text.markers) else "")
            for i, piece in enumerate(text.pieces)
        )
        data = f"<speak>{ssml}</speak>".encode()
        with self._lock:
            self._chunks, self._marks = [], {}
            failed = self._lib.espeak_Synth(data, len(data) + 1, 0, 1, 0, _UTF8_SSML, None, None)
            self._lib.espeak_Synchronize()
            chunks, marks = self._chunks, self._marks
        if failed:
            return None
        audio = np.concatenate(chunks) if chunks else np.zeros(0, np.int16)
        duration = len(audio) / self.rate
        # marks are named m0, m1, ... (a marker's own name may be anything)
        found = {
            name: min(marks.get(f"m{i}", duration), duration) for i, name in enumerate(text.markers)
        }
        return SpokenSpeech(round(duration, 6), found, "espeak-ng", audio, self.rate)


@cache
def synthesiser() -> Synthesiser | None:
    """espeak-ng's library, if installed."""
    name = ctypes.util.find_library("espeak-ng") or "libespeak-ng.so.1"
    try:
        lib = ctypes.CDLL(name)
    except OSError:
        return None
    synth = Synthesiser(lib)
    return synth if synth.rate > 0 else None
