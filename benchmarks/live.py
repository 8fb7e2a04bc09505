"""The live service at 100 Hz, one avatar: tick lateness, CPU share, pose latency to a
subscriber in another process, and command-to-first-motion latency.

The service runs in this process (as `reactive-gest serve` does, on loopback TCP); a
client process subscribes to the pose stream and sends commands. Both use the same
monotonic clock (Linux CLOCK_MONOTONIC), so a pose frame's latency is its arrival time
minus its tick's deadline. First motion: from the reply's arrival to the first pose frame
that differs from the one before (each trial starts at rest, after an interrupt).
Then a flood: ``--flood-clients`` client processes (4) each send ``--flood-commands``
commands lock-step (status, estimate by id and perform by id in turn, performs cut short
with ``now``) while the clock's lateness is measured afresh.
Prints the figures and writes JSON (``--out``, default benchmarks/results/live.json).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import multiprocessing as mp
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any

import msgspec
import numpy as np
import zmq

from reactive_gest.avatar import load_avatar
from reactive_gest.modules.service import Service
from reactive_gest.protocols import codec
from reactive_gest.protocols.messages import Interrupt, Load, Perform, PoseFrame
from reactive_gest.runtime.clock import RealTimeClock

ROOT = Path(__file__).resolve().parent.parent
#: A joint step (rad per tick) below this is no motion; the loops settle below it.
STILL = 1e-4


def client(commands: str, streams: str, t0: float, rate: float, trials: int, out: Any) -> None:
    """The other process: pose arrival times, and first motion after each command."""
    ctx = zmq.Context()
    sub = ctx.socket(zmq.SUB)
    sub.subscribe(b"pose")
    sub.connect(streams)
    dealer = ctx.socket(zmq.DEALER)
    dealer.connect(commands)
    latencies: list[float] = []
    first_motion: list[float] = []
    last: np.ndarray | None = None

    def frame(timeout_ms: int = 1000) -> tuple[float, np.ndarray] | None:
        nonlocal last
        if not sub.poll(timeout_ms):
            return None
        frames = sub.recv_multipart()
        now = time.perf_counter()
        _, msg = codec.decode_frames(frames[:3])
        assert isinstance(msg, PoseFrame)
        latencies.append(now - (t0 + msg.seq / rate))
        q = np.array(msg.q)
        moved = last is not None and float(np.abs(q - last).max()) > STILL
        last = q
        return (now, q) if moved else (now, np.empty(0))

    def settle(seconds: float) -> None:
        """Read frames until none has moved for ``seconds``."""
        quiet_since = time.perf_counter()
        give_up = quiet_since + 5.0
        while time.perf_counter() - quiet_since < seconds and time.perf_counter() < give_up:
            got = frame()
            if got is not None and got[1].size:
                quiet_since = time.perf_counter()

    settle(0.5)
    for i in range(trials):
        dealer.send(codec.encode(Perform(id="You", ref=str(i)))[0])
        if not dealer.poll(5000):
            break
        reply = dealer.recv()
        replied = time.perf_counter()
        if b"accepted" not in reply:
            print("refused:", reply, file=sys.stderr)
            break
        give_up = replied + 2.0
        while (got := frame()) is not None and not got[1].size and time.perf_counter() < give_up:
            pass
        if got is not None:
            first_motion.append(got[0] - replied)
        deadline = time.perf_counter() + 0.4
        while time.perf_counter() < deadline:
            frame()
        dealer.send(codec.encode(Interrupt())[0])
        dealer.poll(5000)
        dealer.recv()
        settle(0.4)
    out.put({"pose_latency": latencies, "first_motion": first_motion})
    sub.close(linger=0)
    dealer.close(linger=0)
    ctx.term()


FLOOD = {
    "status": {"v": 1, "type": "status"},
    "estimate": {"v": 1, "type": "estimate", "id": "Me"},
    "perform": {"v": 1, "type": "perform", "id": "Me", "mode": "now"},
}


def flooder(commands: str, count: int, kinds: list[dict[str, Any]], out: Any) -> None:
    """One flooding client: ``count`` commands, each sent when the last was answered."""
    ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
    dealer = ctx.socket(zmq.DEALER)
    dealer.connect(commands)
    replies: dict[str, int] = {}
    start = time.perf_counter()
    for k in range(count):
        dealer.send(msgspec.msgpack.encode(kinds[k % len(kinds)]))
        if not dealer.poll(30_000):
            break
        kind = msgspec.msgpack.decode(dealer.recv()).get("reason") or "ok"
        replies[kind] = replies.get(kind, 0) + 1
    out.put({"seconds": time.perf_counter() - start, "replies": replies})
    ctx.destroy(linger=0)


async def flood(rate: float, clients: int, count: int, kinds: list[str]) -> dict[str, Any]:
    service = Service(load_avatar(), "tcp://127.0.0.1:0", clock=RealTimeClock(rate))
    async with service:
        text = (ROOT / "examples" / "thanks.qsl").read_text()
        service.gateway.submit(Load(text=text, name="thanks.qsl"))
        stop = asyncio.Event()
        runner = asyncio.create_task(service.serve(stop))
        await asyncio.sleep(1.0)
        before = service.clock.lateness()
        spawn = mp.get_context("spawn")
        out: Any = spawn.Queue()
        procs = [
            spawn.Process(
                target=flooder,
                args=(service.addresses.commands, count, [FLOOD[k] for k in kinds], out),
            )
            for _ in range(clients)
        ]
        for p in procs:
            p.start()
        loop = asyncio.get_running_loop()
        got = [await loop.run_in_executor(None, out.get) for _ in procs]
        late = service.clock.lateness()
        stop.set()
        await runner
        for p in procs:
            p.join(timeout=10)
    replies: dict[str, int] = {}
    for g in got:
        for kind, n in g["replies"].items():
            replies[kind] = replies.get(kind, 0) + n
    return {
        "flood_clients": clients,
        "flood_kinds": kinds,
        "flood_commands": sum(replies.values()),
        "flood_replies": replies,
        "flood_commands_per_s": sum(replies.values()) / max(g["seconds"] for g in got),
        "flood_tick_lateness_p50_ms": late.p50 * 1e3,
        "flood_tick_lateness_p99_ms": late.p99 * 1e3,
        "flood_tick_lateness_max_ms": late.max * 1e3,
        "flood_skipped_ticks": late.skipped - before.skipped,
    }


def pct(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


async def measure(rate: float, trials: int) -> dict[str, Any]:
    service = Service(load_avatar(), "tcp://127.0.0.1:0", clock=RealTimeClock(rate))
    async with service:
        text = (ROOT / "examples" / "thanks.qsl").read_text()
        service.gateway.submit(Load(text=text, name="thanks.qsl"))
        t0 = service.clock.t0  # the monotonic time of tick 0 (same clock as the client's)
        out: Any = mp.get_context("spawn").Queue()
        args = (service.addresses.commands, service.addresses.streams, t0, rate, trials, out)
        proc = mp.get_context("spawn").Process(target=client, args=args)
        cpu0, wall0 = os.times(), time.perf_counter()
        proc.start()
        stop = asyncio.Event()
        runner = asyncio.create_task(service.serve(stop))
        got = await asyncio.get_running_loop().run_in_executor(None, out.get)
        cpu1, wall1 = os.times(), time.perf_counter()
        stop.set()
        await runner
        proc.join(timeout=10)
        late = service.clock.lateness()
    cpu = (cpu1.user - cpu0.user + cpu1.system - cpu0.system) / (wall1 - wall0)
    return {
        "rate_hz": rate,
        "ticks": late.count,
        "skipped_ticks": late.skipped,
        "tick_lateness_p50_ms": late.p50 * 1e3,
        "tick_lateness_p99_ms": late.p99 * 1e3,
        "cpu_share_of_one_core": cpu,
        "pose_frames": len(got["pose_latency"]),
        "pose_latency_p50_ms": pct(got["pose_latency"], 50) * 1e3,
        "pose_latency_p99_ms": pct(got["pose_latency"], 99) * 1e3,
        "trials": len(got["first_motion"]),
        "first_motion_p50_ms": pct(got["first_motion"], 50) * 1e3,
        "first_motion_p99_ms": pct(got["first_motion"], 99) * 1e3,
        "machine": platform.machine(),
        "python": platform.python_version(),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rate", type=float, default=100.0)
    parser.add_argument("--trials", type=int, default=20)
    parser.add_argument("--flood-clients", type=int, default=4)
    parser.add_argument("--flood-commands", type=int, default=300)
    parser.add_argument("--flood-kinds", default="status,estimate,perform", help=", ".join(FLOOD))
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "live.json")
    args = parser.parse_args()
    figures = asyncio.run(measure(args.rate, args.trials))
    kinds = args.flood_kinds.split(",")
    figures |= asyncio.run(flood(args.rate, args.flood_clients, args.flood_commands, kinds))
    for key, value in figures.items():
        print(f"{key:28} {value:.3f}" if isinstance(value, float) else f"{key:28} {value}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(figures, indent=2) + "\n")


if __name__ == "__main__":
    main()
