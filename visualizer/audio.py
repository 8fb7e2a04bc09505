"""A sound track put into a rendered video: the speech of BML blocks, mixed at the
times it was spoken, muxed into the MP4 by the ffmpeg that renders it."""

from __future__ import annotations

import subprocess
import tempfile
import wave
from pathlib import Path

import numpy as np
from numpy.typing import NDArray


def add_audio(video: Path, samples: NDArray[np.int16], rate: int) -> None:
    """Put ``samples`` (16-bit mono at ``rate``, from the video's first frame) into the
    MP4 ``video`` as its AAC sound track; `RuntimeError` if ffmpeg fails."""
    import imageio_ffmpeg

    with tempfile.TemporaryDirectory() as tmp:
        sound = Path(tmp) / "speech.wav"
        with wave.open(str(sound), "wb") as w:
            w.setnchannels(1)
            w.setsampwidth(2)
            w.setframerate(rate)
            w.writeframes(np.ascontiguousarray(samples, dtype="<i2").tobytes())
        muxed = Path(tmp) / video.name
        done = subprocess.run(
            [
                imageio_ffmpeg.get_ffmpeg_exe(), "-y", "-loglevel", "error",
                "-i", str(video), "-i", str(sound),
                "-map", "0:v", "-map", "1:a", "-c:v", "copy", "-c:a", "aac", str(muxed),
            ],
            capture_output=True, text=True, check=False,
        )  # fmt: skip
        if done.returncode != 0:
            raise RuntimeError(f"could not add the sound to {video}: {done.stderr.strip()}")
        muxed.replace(video)
