"""Running `reactive-gest view --offscreen` against a real `serve`, and reading its frames."""

from __future__ import annotations

import json
import socket
import subprocess
import time
from pathlib import Path
from typing import Any

import numpy as np
from live_helpers import command
from PIL import Image

from reactive_gest.avatar import load_avatar
from reactive_gest.visualizer.camera import preset

SIZE = (320, 240)


def view_args(streams: str, out: Path, frames: int = 5000) -> list[str]:
    w, h = SIZE
    return ["view", "--broker", streams, "--offscreen", str(frames), "-o", str(out),
            "--size", f"{w}x{h}"]  # fmt: skip


def send(cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(command("send", *args), cwd=cwd, capture_output=True, text=True,
                          timeout=60)  # fmt: skip


def wait_frames(out: Path, count: int, timeout: float = 60.0) -> None:
    """Until the viewer has written ``count`` PNG frames."""
    deadline = time.monotonic() + timeout
    while len(list(out.glob("frame-*.png"))) < count:
        if time.monotonic() > deadline:
            raise AssertionError(f"the viewer wrote fewer than {count} frames in {timeout} s")
        time.sleep(0.05)


def frames_index(out: Path) -> list[dict[str, Any]]:
    index: list[dict[str, Any]] = json.loads((out / "frames.json").read_text())
    return index


def image(out: Path, entry: dict[str, Any]) -> np.ndarray[Any, Any]:
    return np.asarray(Image.open(out / entry["file"]).convert("RGB")).astype(np.int16)


def figure_share(picture: np.ndarray[Any, Any]) -> float:
    """The share of pixels that are not the grey background (the signer, the caption band)."""
    return float((np.abs(picture - picture[0, 0]).sum(axis=2) > 30).mean())


def hand_box(side: str = "right", half: int = 40) -> tuple[slice, slice]:
    """The pixels around a palm at rest, as the front camera sees it."""
    avatar = load_avatar()
    w, h = SIZE
    palm = avatar.frame_positions(avatar.rest_q)[avatar.frame_index(f"{side}_palm")]
    u, v = preset("front", avatar.height).project(palm[None], w, h)[0]
    return slice(max(0, int(v) - half), int(v) + half), slice(max(0, int(u) - half), int(u) + half)


def free_base_port() -> int:
    """A port P with P, P+1 and P+2 free (what `serve --bind tcp://127.0.0.1:P` uses)."""
    for _ in range(50):
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = int(s.getsockname()[1])
        if port > 65530:
            continue
        try:
            for k in (1, 2):
                with socket.socket() as s:
                    s.bind(("127.0.0.1", port + k))
        except OSError:
            continue
        return port
    raise AssertionError("no three free consecutive ports")
