"""Does the live viewer hold the engine back? The engine's ticks seen from outside, with no
viewer, a viewer drawing, and a viewer frozen (SIGSTOP), while the paper's signs play.

Starts a real `reactive-gest serve` (100 Hz, free ports) and, in this process, a probe
that subscribes to the pose stream and notes when each pose arrives. A pose's lateness is
its arrival time minus when its tick was due (``t0 + seq / rate``, ``t0`` fitted as the
earliest arrival); ``gaps`` counts ticks the engine skipped. The viewer is
`reactive-gest view --offscreen` (EGL), so its draw rate is the offscreen one.
Prints the figures and writes them as JSON (``--out``, default benchmarks/results/viewer.json).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import zmq

from reactive_gest.protocols import codec, topics

ROOT = Path(__file__).resolve().parent.parent
THANKS = ROOT / "examples" / "thanks.qsl"
RATE = 100.0


def rg(*args: str) -> list[str]:
    return [sys.executable, "-m", "reactive_gest", *args]


class Probe:
    """Arrival times of the pose stream, on a thread."""

    def __init__(self, streams: str) -> None:
        self.ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        self.sub = self.ctx.socket(zmq.SUB)
        self.sub.setsockopt(zmq.SUBSCRIBE, topics.POSE.encode())
        self.sub.setsockopt(zmq.RCVHWM, 100_000)
        self.sub.connect(streams)
        self.seen: list[tuple[int, float]] = []
        self.recording = False
        self._stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            if self.sub.poll(50):
                frames = self.sub.recv_multipart()
                now = time.perf_counter()
                if self.recording:
                    _, pose = codec.decode_frames(frames[:3])
                    self.seen.append((int(pose.seq), now))

    def window(self, seconds: float) -> dict[str, float]:
        self.seen, self.recording = [], True
        time.sleep(seconds)
        self.recording = False
        seq = np.array([s for s, _ in self.seen], dtype=np.float64)
        at = np.array([a for _, a in self.seen])
        late = at - seq / RATE
        late -= late.min()
        return {
            "poses": len(seq),
            "gaps": int(seq[-1] - seq[0] + 1 - len(seq)),
            "late_p50_ms": float(np.percentile(late, 50) * 1e3),
            "late_p99_ms": float(np.percentile(late, 99) * 1e3),
            "late_max_ms": float(late.max() * 1e3),
        }

    def close(self) -> None:
        self._stop.set()
        self.thread.join()
        self.sub.close(linger=0)
        self.ctx.term()


def perform(commands: str, stop: threading.Event) -> None:
    """Keep the engine busy: the paper's signs, one after another."""
    while not stop.is_set():
        subprocess.run(rg("send", "--to", commands, "--id", "Thank you", "--wait"),
                       capture_output=True, timeout=60)  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=6.0, help="per phase (6)")
    parser.add_argument("--size", default="640x480")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks/results/viewer.json")
    args = parser.parse_args()
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    serve = subprocess.Popen(rg("serve", "--bind", "tcp://127.0.0.1:0", "--lexicon", str(THANKS)),
                             stdout=subprocess.PIPE, text=True, env=env)  # fmt: skip
    assert serve.stdout is not None
    lines = [serve.stdout.readline() for _ in range(4)]
    commands, streams = lines[0].split()[1], lines[1].split()[1]
    probe = Probe(streams)
    busy = threading.Event()
    worker = threading.Thread(target=perform, args=(commands, busy), daemon=True)
    worker.start()
    results: dict[str, Any] = {"machine": platform.platform(), "cpus": os.cpu_count(),
                               "load": os.getloadavg()[0], "size": args.size}  # fmt: skip
    results["no_viewer"] = probe.window(args.seconds)
    with tempfile.TemporaryDirectory(prefix="rgv-") as folder:
        view = subprocess.Popen(
            rg("view", "--broker", streams, "--offscreen", "100000", "-o", folder,
               "--size", args.size),
            stdout=subprocess.PIPE, text=True, env=env,
        )  # fmt: skip
        time.sleep(4.0)  # the viewer's start (imports, the EGL context) is not what is measured
        drawn0 = len(list(Path(folder).glob("*.png")))
        results["viewer_drawing"] = probe.window(args.seconds)
        drawn = len(list(Path(folder).glob("*.png"))) - drawn0
        results["viewer_drawing"]["viewer_fps"] = drawn / args.seconds
        view.send_signal(signal.SIGSTOP)
        results["viewer_frozen"] = probe.window(args.seconds)
        view.send_signal(signal.SIGCONT)
        view.send_signal(signal.SIGINT)
        out, _ = view.communicate(timeout=30)
        results["viewer_report"] = out.strip().splitlines()[-1]
    busy.set()
    worker.join(timeout=60)
    probe.close()
    serve.send_signal(signal.SIGINT)
    serve.wait(timeout=30)
    for phase in ("no_viewer", "viewer_drawing", "viewer_frozen"):
        r = results[phase]
        extra = f", viewer {r['viewer_fps']:.1f} frames/s" if "viewer_fps" in r else ""
        print(f"{phase:15s} poses {r['poses']:4d}  gaps {r['gaps']:3d}  late p50 "
              f"{r['late_p50_ms']:.2f} ms  p99 {r['late_p99_ms']:.2f} ms  "
              f"max {r['late_max_ms']:.2f} ms{extra}")  # fmt: skip
    print(results["viewer_report"])
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=1) + "\n")


if __name__ == "__main__":
    main()
