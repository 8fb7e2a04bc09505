"""Batch throughput: signs of the shipped NGT dictionary simulated by `reactive-gest batch`
with 1 and 2 local workers and on a local Ray instance, in one run: jobs per second, the
scaling efficiency, Ray's share of the pool's throughput, identical outputs, and the peak
memory of a worker. ``--signs N`` takes every k-th sign so that N are run (all: 0).
Prints the figures and writes JSON (``--out``, default benchmarks/results/batch.json).
"""

from __future__ import annotations

import argparse
import json
import platform
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
NGT = ROOT / "reactive_gest" / "dictionaries" / "ngt"


def batch(sources: list[str], out: Path, *extra: str) -> float:
    """Seconds of one batch, run as a user runs it."""
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "reactive_gest", "batch", *sources, "-o", str(out), *extra],
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode not in (0, 1):
        raise SystemExit(done.stderr)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--signs", type=int, default=120, help="how many signs (0: all)")
    parser.add_argument(
        "--render-signs", type=int, default=16, help="how many of them also rendered (mp4)"
    )
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "batch.json")
    args = parser.parse_args()
    files = sorted(str(p) for p in NGT.glob("*.qsl"))
    if args.signs:
        files = files[:: max(1, len(files) // args.signs)][: args.signs]
    work = Path(tempfile.mkdtemp())
    try:
        runs = {}
        for name, extra in (
            ("one", ["--workers", "1"]),
            ("two", ["--workers", "2"]),
            ("ray", ["--ray"]),
        ):
            runs[name] = batch(files, work / name, "--lexicon", "ngt", *extra)
        same = all(
            (work / "two" / p.relative_to(work / "one")).read_bytes() == p.read_bytes()
            and (work / "ray" / p.relative_to(work / "one")).read_bytes() == p.read_bytes()
            for p in (work / "one").rglob("*.npz")
        )
        jobs = len(list((work / "one").rglob("*.npz")))
        shown = files[: args.render_signs]
        video = ["--lexicon", "ngt", "--render", "mp4", "--size", "640x480"]
        rendered = {
            name: batch(shown, work / f"mp4-{name}", *video, "--workers", workers)
            for name, workers in (("one", "1"), ("two", "2"))
        }
    finally:
        shutil.rmtree(work, ignore_errors=True)
    children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024  # MiB
    figures: dict[str, Any] = {
        "signs": len(files),
        "jobs_performed": jobs,
        "one_worker_jobs_per_s": jobs / runs["one"],
        "two_workers_jobs_per_s": jobs / runs["two"],
        "scaling_efficiency": runs["one"] / (2 * runs["two"]),
        "ray_jobs_per_s": jobs / runs["ray"],
        "ray_over_pool": runs["two"] / runs["ray"],
        "outputs_identical": same,
        "rendered_jobs": len(shown),
        "mp4_one_worker_jobs_per_s": len(shown) / rendered["one"],
        "mp4_two_workers_jobs_per_s": len(shown) / rendered["two"],
        "mp4_scaling_efficiency": rendered["one"] / (2 * rendered["two"]),
        "peak_worker_mib": children,
        "machine": platform.machine(),
        "python": platform.python_version(),
    }
    for key, value in figures.items():
        print(f"{key:24} {value:.3f}" if isinstance(value, float) else f"{key:24} {value}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(figures, indent=2) + "\n")


if __name__ == "__main__":
    main()
