"""Render a Motion to a file a person opens: MP4, GIF, a PNG contact sheet, PNG frames, or
a glTF scene (.glb or .gltf: the character and its animation at the motion's own rate;
size, camera and overlays are the viewer's then).

`render_motion` is the public entry point (the `render` command calls it, and so can a
caller that has a Motion in memory, such as one just simulated from QSL).
"""

from __future__ import annotations

import sys
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from ..motion import Motion
from .captions import active_ids, key_times
from .contact_sheet import contact_sheet
from .frames import FrameOptions, frame_times, motion_frames

Kind = Literal["mp4", "gif", "sheet", "frames", "gltf"]
MAX_FRAMES = 100_000  # a bound on what one command line can ask for
SHEET_STILLS = 12


@dataclass(frozen=True)
class RenderResult:
    """What was written: the path, its kind, how many frames (stills for a sheet)."""

    path: Path
    kind: Kind
    frames: int


def output_kind(out: Path) -> Kind:
    """The kind of output a path asks for: by suffix, a folder otherwise."""
    suffix = out.suffix.lower()
    if suffix in (".mp4", ".gif"):
        return "mp4" if suffix == ".mp4" else "gif"
    if suffix == ".png":
        return "sheet"
    if suffix in (".glb", ".gltf"):
        return "gltf"
    if suffix:
        raise ValueError(
            f"{out}: unknown output type {suffix!r} (use .mp4, .gif, .png, .glb, .gltf or a folder)"
        )
    return "frames"


def render_motion(
    motion: Motion,
    out: Path | str,
    options: FrameOptions | None = None,
    fps: float = 25.0,
    progress: bool = False,
    stills: int = SHEET_STILLS,
) -> RenderResult:
    """Render ``motion`` to ``out`` (.mp4, .gif, .png contact sheet, .glb or .gltf, or a
    folder of PNGs)."""
    out = Path(out)
    options = options or FrameOptions()
    kind = output_kind(out)
    if kind == "gltf":
        from .gltf import write_gltf

        write_gltf(out, motion)
        return RenderResult(out, kind, motion.frames)
    if kind == "mp4" and (options.width % 2 or options.height % 2):
        raise ValueError(f"an MP4 needs an even size, got {options.width}x{options.height}")
    if kind == "sheet":
        times = np.array(key_times(motion, stills))
        images = list(motion_frames(motion, times, options))
        labels = [_label(motion, float(t)) for t in times]
        _write_png(out, contact_sheet(images, labels))
        return RenderResult(out, kind, len(images))
    times = frame_times(motion, fps)
    if len(times) > MAX_FRAMES:
        raise ValueError(f"{len(times)} frames at {fps} fps is more than {MAX_FRAMES}")
    frames = motion_frames(motion, times, options)
    if progress:
        from tqdm import tqdm

        frames = tqdm(
            frames, total=len(times), unit="frame", file=sys.stderr, leave=False, disable=None
        )
    if kind == "frames":
        out.mkdir(parents=True, exist_ok=True)
        for k, image in enumerate(frames):
            _write_png(out / f"frame_{k:05d}.png", image)
    else:
        _write_video(out, kind, frames, fps)
    return RenderResult(out, kind, len(times))


def _label(motion: Motion, t: float) -> str:
    """``1.25 s  Thank you``: the time and the innermost named part running then."""
    running = active_ids(motion.events, t)
    return f"{t:.2f} s" + (f"  {running[-1]}" if running else "")


def _write_png(path: Path, image: NDArray[np.uint8]) -> None:
    import imageio.v3 as iio

    iio.imwrite(path, image)


def _write_video(path: Path, kind: Kind, frames: object, fps: float) -> None:
    import imageio.v2 as imageio

    if kind == "mp4":
        writer = imageio.get_writer(
            path, format="FFMPEG", mode="I", fps=fps, codec="libx264", quality=7,
            macro_block_size=1, ffmpeg_log_level="error",
        )  # fmt: skip
    else:
        writer = imageio.get_writer(path, format="GIF", mode="I", duration=1000.0 / fps, loop=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        try:
            for image in frames:  # type: ignore[attr-defined]
                writer.append_data(image)
        finally:
            writer.close()
