"""`reactive-gest batch` as a user runs it: jobs, manifest, resume, failures, executors."""

from __future__ import annotations

import csv
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow.parquet as pq
import pytest

ROOT = Path(__file__).resolve().parents[2]
THANKS = ROOT / "examples" / "thanks.qsl"


def batch(cwd: Path, *args: str, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "reactive_gest", "batch", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def rows(folder: Path) -> list[dict[str, str]]:
    with open(folder / "manifest.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_a_grid_of_jobs_with_its_manifest_and_a_resume_that_skips_what_is_done(
    tmp_path: Path,
) -> None:
    out = tmp_path / "out"
    args = [
        str(THANKS),
        "-o",
        str(out),
        "--play",
        "You",
        "--play",
        "Me",
        "--vary",
        "height=1.6,1.9",
        "dominant=right,left",
        "--workers",
        "2",
    ]
    done = batch(tmp_path, *args)
    assert done.returncode == 0, done.stderr
    table = pq.read_table(out / "manifest.parquet")
    assert table.column_names == [
        "job",
        "description",
        "height",
        "dominant",
        "motion",
        "video",
        "duration_s",
        "frames",
        "warnings",
        "verify",
        "wall_s",
        "status",
        "error",
        "hash",
    ]
    assert str(table.schema.field("height").type) == "double"
    found = rows(out)
    assert len(found) == 8 and {r["status"] for r in found} == {"ok"}
    assert {(r["description"], r["height"], r["dominant"]) for r in found} == {
        (d, h, s) for d in ("You", "Me") for h in ("1.6", "1.9") for s in ("right", "left")
    }
    assert (out / "You" / "height-1.6_dominant-left.npz").is_file()
    again = batch(tmp_path, *args)
    assert again.returncode == 0
    assert {r["status"] for r in rows(out)} == {"skipped"}
    changed = tmp_path / "thanks.qsl"
    changed.write_text(THANKS.read_text().replace("point(forward, distal)", "point(forward)"))
    moved = batch(tmp_path, *[str(changed) if a == str(THANKS) else a for a in args])
    assert {r["status"] for r in rows(out)} == {"ok"}, moved.stderr  # the inputs changed


def test_a_failing_job_is_recorded_and_the_others_go_on(tmp_path: Path) -> None:
    out = tmp_path / "out"
    (out / "Me" / "default.npz").mkdir(parents=True)  # where Me's motion would be written
    done = batch(tmp_path, str(THANKS), "-o", str(out), "--play", "You", "--play", "Me")
    assert done.returncode == 1
    by = {r["description"]: r for r in rows(out)}
    assert by["You"]["status"] == "ok" and by["Me"]["status"] == "failed"
    assert by["Me"]["error"] and "Traceback" not in done.stderr


def test_the_same_job_gives_the_same_bytes_in_the_pool_and_on_ray(tmp_path: Path) -> None:
    common = [
        str(THANKS),
        "--play",
        "You",
        "--play",
        "Thank you",
        "--play",
        "Me",
        "--vary",
        "height=1.7,1.8",
        "tempo=0.8,1.25",
        "dominant=right,left",
    ]
    pool = batch(tmp_path, *common, "-o", "pool", "--workers", "2")
    ray = batch(tmp_path, *common, "-o", "ray", "--ray")
    assert pool.returncode == 0 and ray.returncode == 0, ray.stderr
    files = sorted(p.relative_to(tmp_path / "pool") for p in (tmp_path / "pool").rglob("*.npz"))
    assert len(files) == 24  # a few dozen jobs, on a real local Ray instance
    for f in files:
        assert (tmp_path / "pool" / f).read_bytes() == (tmp_path / "ray" / f).read_bytes()
    lasted = {
        (r["description"], r["height"], r["dominant"], r["tempo"]): float(r["duration_s"])
        for r in rows(tmp_path / "pool")
    }
    for (description, height, hand, tempo), seconds in lasted.items():
        if tempo == "1.25":  # the faster tempo, the shorter performance
            assert seconds < lasted[(description, height, hand, "0.8")]


def test_an_interrupted_batch_leaves_a_consistent_manifest_and_resumes(tmp_path: Path) -> None:
    out = tmp_path / "out"
    args = [
        sys.executable,
        "-m",
        "reactive_gest",
        "batch",
        str(THANKS),
        "-o",
        str(out),
        "--vary",
        "height=1.5,1.6,1.7,1.8,1.9",
        "--workers",
        "1",
    ]
    proc = subprocess.Popen(args, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not (out / "manifest.csv").is_file():
        time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=60)
    first = rows(out)
    assert 0 < len(first) < 25
    for r in first:
        assert r["status"] == "ok" and (out / r["motion"]).is_file()
    assert not list(out.rglob(".*.tmp*"))  # no half-written file left
    done = batch(tmp_path, *args[4:])
    assert done.returncode == 0
    final = rows(out)
    assert len(final) == 25
    assert sum(r["status"] == "skipped" for r in final) == len(first)


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (["--vary", "tempo=5"], "outside 0.25 to 4"),
        (["--vary", "camera=front"], "needs --render or --keypoints"),
        (["--vary", "colour=red"], "the keys are"),
        (["--vary", "height=3"], "outside 1.0 to 2.5"),
        (["--play", "Nobody"], "no such description"),
    ],
)
def test_bad_arguments_are_one_line_errors(tmp_path: Path, args: list[str], says: str) -> None:
    done = batch(tmp_path, str(THANKS), "-o", "out", *args)
    assert done.returncode == 2 and says in done.stderr and "Traceback" not in done.stderr


def test_keypoints_are_the_body_points_in_the_camera_image(tmp_path: Path) -> None:
    out = tmp_path / "out"
    done = batch(
        tmp_path,
        str(THANKS),
        "-o",
        str(out),
        "--play",
        "You",
        "--keypoints",
        "--vary",
        "camera=front,side",
        "--size",
        "320x240",
    )
    assert done.returncode == 0, done.stderr
    from reactive_gest.motion import read_motion

    motion = read_motion(out / "You" / "camera-front.npz")
    with np.load(out / "You" / "camera-front.keypoints.npz") as kp:
        points, k, e = kp["points"], kp["k"], kp["extrinsic"]
        assert list(kp["names"]) == list(motion.point_names)
        assert points.shape == (len(motion.t), len(motion.point_names), 2)
    # the file's own camera: x ~ K (R p + t)
    world = motion.points[10]
    cam = world @ e[:3, :3].T + e[:3, 3]
    pix = (cam @ k.T)[:, :2] / cam[:, 2:3]
    assert np.allclose(pix, points[10], atol=1e-6)
    names = list(motion.point_names)
    hands = points[:, [names.index("right_palm"), names.index("left_palm")]]
    assert np.all((hands[..., 0] > 0) & (hands[..., 0] < 320))  # the frame shows the hands
    assert np.all((hands[..., 1] > 0) & (hands[..., 1] < 240))
    with np.load(out / "You" / "camera-side.keypoints.npz") as side:
        assert not np.allclose(side["points"], points)  # another camera, another image


def test_the_python_api_gives_rows_with_their_arrays(tmp_path: Path) -> None:
    from reactive_gest.batch import LocalPool, Options, parse_grid, plan, run
    from reactive_gest.qsl.loading import load_files

    loaded = load_files([str(THANKS)])
    options = Options((str(THANKS),), (), str(tmp_path / "out"), arrays=True, keypoints=True)
    jobs = plan(loaded, options, ["You", "Me"], parse_grid(["height=1.6,1.9"]))
    rows = list(run(jobs, LocalPool(2)))
    assert sorted((r.description, r.variation) for r in rows) == sorted(
        (d, (("height", h),)) for d in ("You", "Me") for h in ("1.6", "1.9")
    )
    for row in rows:
        assert row.status == "ok" and row.motion_data is not None
        assert row.keypoints_data is not None
        assert row.keypoints_data.points.shape[0] == len(row.motion_data.t)


def test_a_bml_file_is_a_job_with_its_feedback(tmp_path: Path) -> None:
    out = tmp_path / "out"
    greet = ROOT / "examples" / "greet.bml"
    done = batch(tmp_path, str(greet), "-o", str(out), "--vary", "height=1.6,1.9")
    assert done.returncode == 0, done.stderr
    found = rows(out)
    assert [(r["description"], r["status"]) for r in found] == [("greet", "ok")] * 2
    feedback = (out / "greet" / "height-1.6.feedback.xml").read_text().splitlines()
    assert feedback[0].startswith("<predictionFeedback") and 'id="greet:end"' in feedback[-1]


def test_a_worker_that_dies_under_a_job_makes_it_a_failed_row() -> None:
    from concurrent.futures.process import BrokenProcessPool

    from reactive_gest.batch import Options, plan
    from reactive_gest.batch.executors import _result
    from reactive_gest.qsl.loading import load_files

    job = plan(load_files([str(THANKS)]), Options((str(THANKS),), (), "out"), ["You"], {})[0]

    def died() -> Any:
        raise BrokenProcessPool("a process in the pool was terminated abruptly")

    row = _result(died, job)
    assert row.status == "failed" and "terminated abruptly" in row.error
    assert (row.job, row.hash) == (job.index, job.hash)


def test_a_glb_per_job_is_the_jobs_motion_as_a_valid_gltf(tmp_path: Path) -> None:
    from glb_reader import Gltf
    from gltf_validator import validate

    from reactive_gest.motion import read_motion

    out = tmp_path / "out"
    args = [str(THANKS), "-o", str(out), "--play", "Me", "--render", "glb", "--workers", "1"]
    args += ["--vary", "height=1.6"]
    done = batch(tmp_path, *args)
    assert done.returncode == 0, done.stderr
    (row,) = rows(out)
    assert row["video"].endswith(".glb")
    scene = out / row["video"]
    assert validate(scene)["numErrors"] == 0
    motion = read_motion(out / row["motion"])
    gltf = Gltf.read(scene)
    assert len(gltf.times()) == motion.frames
    assert gltf.doc["scenes"][0]["extras"]["height"] == pytest.approx(1.6)
