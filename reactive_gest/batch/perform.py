"""One job, where it runs (a process of the local pool, a Ray worker): its description
compiled, performed on the virtual clock, written (and rendered, and verified) into the
batch's folder. What every job of a worker shares (the lexicon, the avatars and the
compiler's models) is built once per worker and kept.
"""

from __future__ import annotations

import asyncio
import os
import time
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import numpy as np

from ..avatar import Avatar, load_avatar
from ..bml.realize import Realizer
from ..compiler.pipeline import prepare_loaded
from ..motion import Motion, write_arrays
from ..qsl.loading import Loaded, load_files
from .jobs import Job


@dataclass(frozen=True)
class Keypoints:
    """Every body point of a motion in a camera's image: ``points`` (frames, N, 2) in
    pixels (x right, y down) at ``t``, named ``names``; the camera's intrinsic matrix
    ``k`` (3x3) and world-to-camera ``extrinsic`` (4x4), for an image ``size``."""

    t: np.ndarray
    names: tuple[str, ...]
    points: np.ndarray
    k: np.ndarray
    extrinsic: np.ndarray
    size: tuple[int, int]


@dataclass(frozen=True)
class Row:
    """A job's line of the manifest (and, for the Python API, its arrays)."""

    job: int
    description: str
    variation: tuple[tuple[str, str], ...]
    motion: str
    video: str
    duration_s: float
    frames: int
    warnings: int
    verify: str
    wall_s: float
    status: str
    error: str
    hash: str
    motion_data: Motion | None = field(default=None, compare=False, repr=False)
    keypoints_data: Keypoints | None = field(default=None, compare=False, repr=False)


@cache
def _lexicon(sources: tuple[str, ...], lexicons: tuple[str, ...]) -> Loaded:
    return load_files(list(sources), list(lexicons))


@cache
def _avatar(height: float, dominant: str) -> Avatar:
    return load_avatar(height, dominant)  # type: ignore[arg-type]


def perform_job(job: Job) -> Row:
    """Run one job; a failure is its row (status ``failed``, the error), never raised."""
    start = time.perf_counter()
    try:
        return _perform(job, start)
    except Exception as exc:  # one job's failure must not stop the batch
        return _row(job, start, status="failed", error=f"{type(exc).__name__}: {exc}")


def failed_row(job: Job, error: str) -> Row:
    """The row of a job that could not run."""
    return _row(job, time.perf_counter(), status="failed", error=error)


def _perform(job: Job, start: float) -> Row:
    from ..modules.assembly import simulate
    from ..motion import write_motion

    o = job.options
    loaded = _lexicon(o.sources, o.lexicons)
    if not loaded.ok:
        return _row(job, start, status="failed", error=loaded.errors[0].message)
    avatar = _avatar(float(job.value("height", "1.75")), job.value("dominant", "right"))
    tempo = float(job.value("tempo", "1"))
    if job.bml:
        return _perform_bml(job, start, loaded, avatar, tempo)
    prepared = prepare_loaded(loaded, [], job.description, avatar, tempo)
    if prepared.score is None or prepared.errors:
        error = prepared.errors[0].message if prepared.errors else "it does not compile"
        return _row(job, start, status="failed", error=error)
    warnings = sum(not d.is_error for d in prepared.diagnostics)
    motion = asyncio.run(simulate(prepared.score, avatar, o.rate, tempo=tempo))
    out = Path(o.out)
    target = out / job.motion
    target.parent.mkdir(parents=True, exist_ok=True)
    _atomic(target, lambda p: write_motion(p, motion))
    if o.render is not None:
        from ..visualizer.frames import FrameOptions
        from ..visualizer.render import render_motion

        width, height = o.size
        frames = FrameOptions(width, height, job.value("camera", "front"))
        suffix = "." + o.render
        _atomic(out / job.video, lambda p: render_motion(motion, p, frames, o.fps), suffix)
    verdict = _verify(prepared, motion, avatar, loaded) if o.verify else ""
    seen = None
    if o.keypoints:
        seen = keypoints(motion, job.value("camera", "front"), o.size)
        _atomic(out / job.keypoints, lambda p: _write_keypoints(p, seen))
    return _row(
        job,
        start,
        motion_data=motion if o.arrays else None,
        keypoints_data=seen if o.arrays else None,
        duration_s=round(float(motion.t[-1] - motion.t[0]), 3) if len(motion.t) else 0.0,
        frames=len(motion.t),
        warnings=warnings,
        verify=verdict,
        status="ok",
    )


_REALIZERS: dict[tuple[int, int, float, float], Realizer] = {}


def _realizer(avatar: Avatar, tempo: float, rate: float, loaded: Loaded) -> Realizer:
    """A worker's realizer of one avatar at one tempo (its measurements kept)."""
    key = (id(avatar), id(loaded), tempo, rate)
    known = _REALIZERS.get(key)
    if known is None:
        from ..bml.lexicon import with_cospeech
        from ..compiler.pipeline import planning_models
        from ..modules.bml_offline import performer

        models = planning_models(avatar, tempo)
        made = performer(avatar, rate, tempo)
        known = Realizer(avatar, with_cospeech(loaded), models, True, made)
        _REALIZERS[key] = known
    return known


def _perform_bml(job: Job, start: float, loaded: Loaded, avatar: Avatar, tempo: float) -> Row:
    """A BML file's block performed as `simulate` does, its feedback beside the motion."""
    from ..bml.reader import read_bml
    from ..modules.bml_offline import perform_blocks
    from ..motion import write_motion

    o = job.options
    read = read_bml(job.bml)
    if read.block is None:
        return _row(job, start, status="failed", error=read.warnings[0].description)
    realizer = _realizer(avatar, tempo, o.rate, loaded)
    done = asyncio.run(perform_blocks([(0.0, read.block)], realizer, avatar, o.rate, tempo))
    motion = done.motion
    out = Path(o.out)
    (out / job.motion).parent.mkdir(parents=True, exist_ok=True)
    _atomic(out / job.motion, lambda p: write_motion(p, motion))
    text = "".join(line + "\n" for line in done.feedback)
    _atomic(out / job.feedback, lambda p: p.write_text(text, encoding="utf-8"))
    if o.render is not None:
        from ..visualizer.frames import FrameOptions
        from ..visualizer.render import render_motion

        frames = FrameOptions(o.size[0], o.size[1], job.value("camera", "front"))
        sound = done.speech()

        def video(path: Path) -> None:
            result = render_motion(motion, path, frames, o.fps)
            if sound is not None and result.kind == "mp4":
                from ..visualizer.audio import add_audio

                add_audio(path, *sound)

        _atomic(out / job.video, video, "." + o.render)
    warnings = sum(len(r.warnings) for r in done.realized)
    return _row(
        job,
        start,
        motion_data=motion if o.arrays else None,
        duration_s=round(float(motion.t[-1] - motion.t[0]), 3) if len(motion.t) else 0.0,
        frames=len(motion.t),
        warnings=warnings,
        status="ok",
    )


def keypoints(motion: Motion, camera: str, size: tuple[int, int]) -> Keypoints:
    """A motion's body points in the image of the camera its video is rendered through
    (the preset fitted to the motion: `visualizer.frames.motion_camera`)."""
    from ..visualizer.frames import FrameOptions, motion_camera

    width, height = size
    cam = motion_camera(motion, FrameOptions(width, height, camera))
    frames, n = motion.points.shape[:2]
    flat = cam.project(motion.points.reshape(-1, 3), width, height).reshape(frames, n, 2)
    f = cam.focal(height)
    k = np.array([[f, 0.0, width / 2], [0.0, f, height / 2], [0.0, 0.0, 1.0]])
    return Keypoints(motion.t, motion.point_names, flat, k, cam.extrinsic(), size)


def _write_keypoints(path: Path, seen: Keypoints) -> None:
    arrays = {
        "t": seen.t,
        "names": np.array(seen.names),
        "points": seen.points,
        "k": seen.k,
        "extrinsic": seen.extrinsic,
        "size": np.array(seen.size),
    }
    write_arrays(path, arrays)


def _verify(prepared: object, motion: object, avatar: Avatar, loaded: Loaded) -> str:
    from ..verify.performance import Performance, items_by_place
    from ..verify.run import checks_of

    score = prepared.score  # type: ignore[attr-defined]
    far = {
        f"{d.span.source}:{d.span.start.line}:{d.span.start.column}"
        for d in prepared.diagnostics  # type: ignore[attr-defined]
        if "out of reach" in d.message
    }
    items = items_by_place(tuple(loaded.documents.values()))
    checks = checks_of(Performance(motion, score, items), avatar, far)  # type: ignore[arg-type]
    failed = sum(not c.ok for c in checks)
    return f"{len(checks) - failed}/{len(checks)} passed"


def _atomic(path: Path, write: object, suffix: str = "") -> None:
    """Write through a temporary name beside ``path``: an interrupted job leaves no half
    file where a finished one would be."""
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{suffix or path.suffix}")
    try:
        write(tmp)  # type: ignore[operator]
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)


def _row(job: Job, start: float, **fields: object) -> Row:
    values: dict[str, object] = {
        "duration_s": 0.0,
        "frames": 0,
        "warnings": 0,
        "verify": "",
        "error": "",
    }
    values.update(fields)
    ok = values["status"] == "ok"
    return Row(
        job=job.index,
        description=job.description,
        variation=job.variation,
        motion=job.motion if ok else "",
        video=job.video if ok else "",
        wall_s=round(time.perf_counter() - start, 3),
        hash=job.hash,
        **values,  # type: ignore[arg-type]
    )
