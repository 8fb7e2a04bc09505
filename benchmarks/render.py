"""How fast the offscreen renderer draws the signer at 640x480 (goal: at least 30 frames/s;
the paper's system drew 8 frames/s on an SGI O2).

Plays the paper's phrase (examples/thanks.qsl, simulated first) and measures: posing the
character mesh alone, a whole frame (pose, upload, draw, read back), and an MP4 written
end to end. ``--filament`` also times open3d's Filament OffscreenRenderer on the same
mesh, the alternative that was measured against the legacy Visualizer.
Prints the figures and writes them as JSON (``--out``, default benchmarks/results/render.json).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from reactive_gest.motion import Motion, read_motion
from reactive_gest.visualizer.camera import preset
from reactive_gest.visualizer.character import Character
from reactive_gest.visualizer.frames import FrameOptions, Scene, avatar_for, sample_q
from reactive_gest.visualizer.render import render_motion

ROOT = Path(__file__).resolve().parents[1]


def phrase(workdir: Path) -> Motion:
    out = workdir / "thanks.npz"
    cmd = [sys.executable, "-m", "reactive_gest", "simulate", str(ROOT / "examples/thanks.qsl"),
           "-o", str(out)]  # fmt: skip
    subprocess.run(cmd, check=True, cwd=workdir, capture_output=True, timeout=300)
    return read_motion(out)


def rate(count: int, seconds: float) -> float:
    return count / seconds if seconds > 0 else float("inf")


def filament_fps(character: Character, positions: list[tuple[Any, Any]], w: int, h: int) -> float:
    import open3d as o3d
    import open3d.visualization.rendering as rendering

    renderer = rendering.OffscreenRenderer(w, h)
    material = rendering.MaterialRecord()
    material.shader = "defaultLit"
    cam = preset("front")
    renderer.setup_camera(cam.fov_deg, cam.center, cam.eye, cam.up)
    mesh = o3d.geometry.TriangleMesh()
    mesh.triangles = o3d.utility.Vector3iVector(character.triangles)
    mesh.vertex_colors = o3d.utility.Vector3dVector(character.colors)
    start = time.perf_counter()
    for p in positions:
        posed = character.pose(*p)
        mesh.vertices = o3d.utility.Vector3dVector(posed.vertices)
        mesh.vertex_normals = o3d.utility.Vector3dVector(posed.normals)
        if renderer.scene.has_geometry("signer"):
            renderer.scene.remove_geometry("signer")
        renderer.scene.add_geometry("signer", mesh, material)
        renderer.render_to_image()
    return rate(len(positions), time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--size", default="640x480")
    parser.add_argument("--frames", type=int, default=300, help="frames timed (300)")
    parser.add_argument("--repeats", type=int, default=3, help="timed passes, best kept (3)")
    parser.add_argument("--filament", action="store_true", help="also time Filament")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks/results/render.json")
    args = parser.parse_args()
    w, h = (int(x) for x in args.size.split("x"))

    with tempfile.TemporaryDirectory() as tmp:
        motion = phrase(Path(tmp))
        avatar = avatar_for(motion)
        times = np.linspace(motion.t[0], motion.t[-1], args.frames)
        rot, pos = avatar.frame_poses(sample_q(motion, times))
        positions = list(zip(rot, pos, strict=True))
        scene = Scene(avatar, FrameOptions(w, h, "three-quarter"))
        character = scene.character
        fig: dict[str, float | str | int] = {"size": args.size, "frames": args.frames}
        fig["vertices"], fig["triangles"] = len(character.colors), len(character.triangles)

        start = time.perf_counter()
        for p in positions:
            character.pose(*p)
        fig["pose_ms"] = (time.perf_counter() - start) / len(positions) * 1e3

        scene.draw(*positions[0])  # warm-up
        runs = []
        for _ in range(args.repeats):  # best of: the machine is shared and noisy
            start = time.perf_counter()
            for p in positions:
                scene.draw(*p)
            runs.append(rate(len(positions), time.perf_counter() - start))
        fig["frame_fps"], fig["frame_fps_median"] = max(runs), float(np.median(runs))

        video = Path(tmp) / "thanks.mp4"
        start = time.perf_counter()
        result = render_motion(motion, video, FrameOptions(w, h, "three-quarter"), fps=25.0)
        fig["mp4_fps"] = rate(result.frames, time.perf_counter() - start)
        fig["mp4_frames"] = result.frames
        if args.filament:
            fig["filament_frame_fps"] = filament_fps(character, positions[:60], w, h)
    fig["machine"] = f"{platform.machine()} {platform.python_version()}"
    fig["load_average_1min"] = os.getloadavg()[0]
    for key, value in fig.items():
        print(f"{key:>22}: {value:.2f}" if isinstance(value, float) else f"{key:>22}: {value}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(fig, indent=2) + "\n")


if __name__ == "__main__":
    main()
