"""Modules as their own processes (`reactive-gest run`), meeting at a broker: the same
motion as embedded under the virtual clock, and under the real clock a killed module is
reported, the others go on, a restarted one rejoins, and SIGTERM stops them all."""

from __future__ import annotations

import asyncio
import json
import signal
import time
from collections.abc import Iterator
from contextlib import ExitStack
from pathlib import Path

import numpy as np
import zmq
from live_helpers import Process, running

from reactive_gest.avatar import load_avatar
from reactive_gest.compiler.pipeline import prepare_text
from reactive_gest.modules.assembly import simulate
from reactive_gest.modules.recorder import RecorderModule
from reactive_gest.protocols import codec, topics
from reactive_gest.protocols.messages import Play, PoseFrame, SystemEvent
from reactive_gest.runtime import Engine, VirtualClock
from reactive_gest.score.json_form import score_to_json

REMOTE = ("rtc", "left-arm", "right-arm", "left-hand", "right-hand", "pose")
SIGN = """begin gesture Reach
  parbegin elementary-gesture
    begin seq-gestem
      pointing(point(right-forward, distal))
    end seq-gestem
    begin seq-gestem
      configuration(fist, f-spread(index))
    end seq-gestem
  parend elementary-gesture
end gesture
"""


def test_modules_spread_over_processes_move_exactly_as_embedded(tmp_path: Path) -> None:
    avatar = load_avatar()
    score = prepare_text(SIGN, {}, avatar).score
    assert score is not None
    embedded = asyncio.run(simulate(score, avatar))
    bus = f"ipc://{tmp_path}/bus"

    async def spread() -> np.ndarray:
        recorder = RecorderModule(avatar)
        engine = Engine([recorder], VirtualClock(100.0), broker=bus, remote=REMOTE, join_timeout=60)
        async with engine:
            engine.publish(
                topics.COMMAND, Play(request_id=1, score=json.dumps(score_to_json(score)))
            )
            for _ in range(len(embedded.t) + 50):
                if len(recorder.poses) >= len(embedded.t):
                    break
                await engine.run(1)
        return np.array(recorder.poses)

    with ExitStack() as stack:
        procs = [
            stack.enter_context(running("run", m, "--broker", bus, cwd=tmp_path)) for m in REMOTE
        ]
        q = asyncio.run(spread())
        codes = [p.proc.wait(timeout=20) for p in procs]
    assert codes == [0] * len(REMOTE)
    assert q.shape == embedded.q.shape
    assert np.abs(q - embedded.q).max() <= 1e-6


def listen(address: str) -> Iterator[tuple[str, object]]:
    ctx = zmq.Context.instance()
    sub = ctx.socket(zmq.SUB)
    sub.linger = 0
    for t in (topics.SYSTEM, topics.POSE):
        sub.subscribe(t.encode())
    sub.connect(address)
    try:
        while True:
            if sub.poll(100):
                yield codec.decode_frames(sub.recv_multipart()[:3])
            else:
                yield "", None
    finally:
        sub.close()


def wait_for(stream: Iterator[tuple[str, object]], want: object, seconds: float) -> bool:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        _, msg = next(stream)
        if callable(want) and want(msg):
            return True
    return False


def test_a_killed_module_is_reported_the_rest_go_on_and_a_restart_rejoins(tmp_path: Path) -> None:
    with ExitStack() as stack:
        broker = stack.enter_context(
            running("broker", "--bind", f"ipc://{tmp_path}/b", cwd=tmp_path)
        )
        streams = broker.address("streams")
        mods: dict[str, Process] = {}
        for m in ("pose", "left-hand"):
            mods[m] = stack.enter_context(
                running("run", m, "--broker", f"ipc://{tmp_path}/b", cwd=tmp_path)
            )
        stream = listen(streams)
        assert wait_for(
            stream,
            lambda m: (
                isinstance(m, SystemEvent) and m.kind == "module-joined" and m.module == "left-hand"
            ),
            30,
        )
        mods["left-hand"].proc.kill()

        def died(m: object) -> bool:
            return (
                isinstance(m, SystemEvent) and m.kind == "module-died" and m.module == "left-hand"
            )

        assert wait_for(stream, died, 10)
        assert wait_for(stream, lambda m: isinstance(m, PoseFrame), 2), "the pose module stopped"
        again = stack.enter_context(
            running("run", "left-hand", "--broker", f"ipc://{tmp_path}/b", cwd=tmp_path)
        )
        assert wait_for(
            stream,
            lambda m: (
                isinstance(m, SystemEvent) and m.kind == "module-joined" and m.module == "left-hand"
            ),
            30,
        )
        stream.close()
        assert broker.stop(signal.SIGTERM) == 0
        assert mods["pose"].proc.wait(timeout=15) == 0
        assert again.proc.wait(timeout=15) == 0
