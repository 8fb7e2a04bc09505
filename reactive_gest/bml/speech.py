"""How long a speech lasts and when its sync markers come.

Where ``espeak-ng`` is installed, the speech is synthesised: each piece of text between
two markers is spoken on its own and the pieces are joined, so a marker's time is
exactly where its piece begins in the audio that `render` puts in the video. Elsewhere a
speaking-rate model gives the times (docs/bml.md, "Speech"): 0.245 s per syllable (a
syllable is a run of vowels in a word, at least one per word: about 175 words a minute,
espeak-ng's default rate), a 0.3 s pause after ``.``, ``!`` or ``?`` and 0.15 s after
``,``, ``;`` or ``:``. Which of the two was used travels in the `predictionFeedback`.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import dataclass, field
from functools import cache
from typing import Literal

import numpy as np

from .model import SpeechText

Timing = Literal["espeak-ng", "rate-model"]
SECONDS_PER_SYLLABLE = 0.245
SENTENCE_PAUSE = 0.3
CLAUSE_PAUSE = 0.15
#: The synthesiser's answer for one piece may take this long (s) before the rate model
#: is used instead.
SYNTH_TIMEOUT = 20.0
#: Silence kept at the join of two pieces (s): the synthesiser pads each utterance.
JOIN_SILENCE = 0.05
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


@cache
def synthesiser() -> str | None:
    """The espeak-ng executable, if installed."""
    return shutil.which("espeak-ng")


def speak(text: SpeechText, use_synthesiser: bool = True) -> SpokenSpeech:
    """The timing (and audio) of a speech: synthesised if possible, else the rate model."""
    exe = synthesiser() if use_synthesiser else None
    if exe is not None:
        spoken = _synthesised(exe, text)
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


def _synthesised(exe: str, text: SpeechText) -> SpokenSpeech | None:
    chunks: list[np.ndarray] = []
    markers: dict[str, float] = {}
    rate = 0
    for i, piece in enumerate(text.pieces):
        if i > 0:
            markers[text.markers[i - 1]] = sum(len(c) for c in chunks) / rate if rate else 0.0
        if not _WORD.search(piece):
            continue
        got = _say(exe, " ".join(piece.split()))
        if got is None:
            return None
        samples, rate = got
        chunks.append(_trimmed(samples, rate, i > 0, i < len(text.pieces) - 1))
    if not rate:
        return SpokenSpeech(0.0, dict.fromkeys(text.markers, 0.0), "espeak-ng", None, 0)
    audio = np.concatenate(chunks) if chunks else np.zeros(0, np.int16)
    markers = {k: round(v, 6) for k, v in markers.items()}
    return SpokenSpeech(round(len(audio) / rate, 6), markers, "espeak-ng", audio, rate)


def _say(exe: str, words: str) -> tuple[np.ndarray, int] | None:
    """One piece spoken: its samples and sample rate; None if the synthesiser failed."""
    try:
        done = subprocess.run(
            [exe, "--stdout", "--stdin"],
            input=words.encode(),
            capture_output=True,
            timeout=SYNTH_TIMEOUT,
            check=False,
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    wav = done.stdout
    if done.returncode != 0 or wav[:4] != b"RIFF" or wav[8:12] != b"WAVE":
        return None
    fmt = wav.find(b"fmt ")
    data = wav.find(b"data")
    if fmt < 0 or data < 0:
        return None
    channels = int.from_bytes(wav[fmt + 10 : fmt + 12], "little")
    rate = int.from_bytes(wav[fmt + 12 : fmt + 16], "little")
    bits = int.from_bytes(wav[fmt + 22 : fmt + 24], "little")
    if channels != 1 or bits != 16 or rate <= 0:
        return None
    body = wav[data + 8 :]
    samples = np.frombuffer(body[: len(body) // 2 * 2], dtype="<i2").astype(np.int16)
    return samples, rate


def _trimmed(samples: np.ndarray, rate: int, start: bool, end: bool) -> np.ndarray:
    """The piece without the silence the synthesiser pads it with, at a join: a marker
    then falls where the next piece's sound begins."""
    loud = np.flatnonzero(np.abs(samples.astype(np.int32)) > 300)
    if loud.size == 0:
        return samples
    keep = round(JOIN_SILENCE * rate)
    first = max(0, int(loud[0]) - keep) if start else 0
    last = min(len(samples), int(loud[-1]) + keep) if end else len(samples)
    return samples[first:last]
