"""What a batch does: every description of its sources, times every variation of the grid,
one job each; where each job's files go, and the hash that says whether it must run again.
"""

from __future__ import annotations

import hashlib
import itertools
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..control.params import MAX_TEMPO, MIN_TEMPO
from ..qsl.loading import Loaded

#: The keys a grid may vary, and the values each takes (checked before any job runs).
KEYS = ("height", "dominant", "tempo", "camera")
CAMERAS = ("front", "three-quarter", "side", "top")
RENDERS = ("mp4", "gif", "png", "glb")
#: More jobs than this in one batch are refused before anything runs.
MAX_JOBS = 1_000_000


class PlanError(ValueError):
    """The batch's arguments cannot make jobs; the message says why."""


@dataclass(frozen=True)
class Options:
    """What every job of a batch shares: its sources and how each job is performed."""

    sources: tuple[str, ...]
    lexicons: tuple[str, ...]
    out: str
    render: str | None = None
    size: tuple[int, int] = (640, 480)
    fps: float = 25.0
    verify: bool = False
    rate: float = 100.0
    #: every body point in the camera's image too (pose-estimation data)
    keypoints: bool = False
    #: rows carry the motion's arrays (the Python API, for pipelines that want arrays)
    arrays: bool = False


@dataclass(frozen=True)
class Job:
    """One description under one variation; its outputs (relative to the batch's folder)
    and the hash of everything its bytes depend on."""

    index: int
    description: str
    variation: tuple[tuple[str, str], ...]
    options: Options
    motion: str
    video: str
    hash: str
    #: a BML file whose block the job performs (its description is the block's id)
    bml: str = ""

    @property
    def feedback(self) -> str:
        """Where a BML job's feedback goes."""
        return self.motion.removesuffix(".npz") + ".feedback.xml"

    @property
    def keypoints(self) -> str:
        """Where the job's keypoints go (with `Options.keypoints`)."""
        return self.motion.removesuffix(".npz") + ".keypoints.npz"

    def value(self, key: str, default: str) -> str:
        return dict(self.variation).get(key, default)


def parse_grid(items: Sequence[str]) -> dict[str, list[str]]:
    """``height=1.6,1.75 dominant=right,left`` to the values of each key, checked."""
    grid: dict[str, list[str]] = {}
    for item in items:
        key, sep, values = item.partition("=")
        key = key.strip()
        if not sep or not values.strip():
            raise PlanError(f"--vary {item!r}: give KEY=V1,V2,... ({', '.join(KEYS)})")
        if key not in KEYS:
            raise PlanError(f"--vary {key!r}: the keys are {', '.join(KEYS)}")
        if key in grid:
            raise PlanError(f"--vary {key!r} is given twice")
        grid[key] = [_checked(key, v.strip()) for v in values.split(",")]
    return grid


def _checked(key: str, value: str) -> str:
    if key == "height":
        try:
            metres = float(value)
        except ValueError:
            raise PlanError(f"--vary height: {value!r} is not a number of metres") from None
        if not 1.0 <= metres <= 2.5:
            raise PlanError(f"--vary height: {value} is outside 1.0 to 2.5 m")
        return f"{metres:g}"
    if key == "tempo":
        try:
            factor = float(value)
        except ValueError:
            raise PlanError(f"--vary tempo: {value!r} is not a number") from None
        if not MIN_TEMPO <= factor <= MAX_TEMPO:
            raise PlanError(f"--vary tempo: {value} is outside {MIN_TEMPO:g} to {MAX_TEMPO:g}")
        return f"{factor:g}"
    if key == "dominant" and value not in ("right", "left"):
        raise PlanError(f"--vary dominant: {value!r} is not right or left")
    if key == "camera" and value not in CAMERAS:
        raise PlanError(f"--vary camera: {value!r} is not one of {', '.join(CAMERAS)}")
    return value


def descriptions(loaded: Loaded, sources: Sequence[str], play: Sequence[str]) -> list[str]:
    """The ids the jobs perform: those named (each must exist), else every top-level
    description of the sources, in their order."""
    if play:
        missing = [p for p in play if loaded.lexicon.get(p) is None]
        if missing:
            raise PlanError(f"--play {missing[0]!r}: no such description in the sources")
        return list(dict.fromkeys(play))
    wanted = {Path(s).resolve() for s in sources}
    out = []
    for name, doc in loaded.documents.items():
        if _under(name, wanted):
            out += [d.id for d in doc.descriptions if d.id is not None]
    return list(dict.fromkeys(out))


def _under(name: str, sources: set[Path]) -> bool:
    """Whether a loaded text is one of the sources or in one of their folders (the same
    file given as a source and found in a lexicon folder is read once, under either name)."""
    path = Path(name).resolve()
    return path in sources or any(p in sources for p in path.parents)


def plan(
    loaded: Loaded,
    options: Options,
    play: Sequence[str],
    grid: dict[str, list[str]],
    blocks: Sequence[tuple[str, str, str]] = (),
) -> list[Job]:
    """Every job of the batch, numbered in order (descriptions, then the grid): the
    descriptions of the loaded sources, and ``blocks`` (BML files: path, block id,
    text)."""
    ids = [("", d, "") for d in descriptions(loaded, options.sources, play)]
    ids += [(path, block_id, text) for path, block_id, text in blocks]
    keys = list(grid)
    combos = list(itertools.product(*(grid[k] for k in keys))) or [()]
    if len(ids) * len(combos) > MAX_JOBS:
        raise PlanError(f"{len(ids) * len(combos)} jobs: a batch holds {MAX_JOBS} at most")
    if options.render is None and not options.keypoints and "camera" in grid:
        raise PlanError("--vary camera needs --render or --keypoints")
    digest = _sources_digest(loaded)
    jobs: list[Job] = []
    for bml, description, text in ids:
        folder = safe_name(description)
        for combo in combos:
            variation = tuple(zip(keys, combo, strict=True))
            stem = "_".join(f"{k}-{v}" for k, v in variation) or "default"
            motion = f"{folder}/{stem}.npz"
            video = f"{folder}/{stem}.{options.render}" if options.render else ""
            key = repr((digest, text, description, variation, _job_options(options), _version()))
            jobs.append(
                Job(
                    len(jobs),
                    description,
                    variation,
                    options,
                    motion,
                    video,
                    hashlib.sha256(key.encode()).hexdigest()[:32],
                    bml,
                )
            )
    return jobs


def safe_name(description: str) -> str:
    """A folder name for a description id (ids may hold spaces, slashes, anything): the
    id where it is safe, else a cleaned one with a short hash so that two never meet."""
    clean = re.sub(r"[^A-Za-z0-9._-]+", "_", description).strip("._") or "description"
    if clean == description:
        return clean
    return f"{clean[:80]}-{hashlib.sha256(description.encode()).hexdigest()[:8]}"


def _sources_digest(loaded: Loaded) -> str:
    h = hashlib.sha256()
    for name in sorted(loaded.texts):
        h.update(name.encode() + b"\0" + loaded.texts[name].encode() + b"\0")
    return h.hexdigest()


def _job_options(options: Options) -> tuple[object, ...]:
    o = options
    return (o.render, o.size, o.fps, o.verify, o.rate, o.keypoints)


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("reactive-gest")
    except metadata.PackageNotFoundError:
        return "unknown"
