"""The bus and the clocks: latency, throughput, tick overhead, real-time lateness.

Prints the figures and writes them as JSON (``--out``, default benchmarks/results/bus.json):
- one-way latency through the broker, inproc (one process) and ipc (to another process),
  p50/p99, from the sender's perf_counter stamp (CLOCK_MONOTONIC, shared by processes);
- messages per second, inproc, a 27-joint pose frame each;
- virtual-clock cost of one tick per module (modules that do nothing but take part);
- real-time clock at 100 Hz with a few modules: tick lateness p50/p99 and CPU share.
"""

from __future__ import annotations

import argparse
import asyncio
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
import zmq
import zmq.asyncio

from reactive_gest.protocols.messages import PoseFrame
from reactive_gest.runtime import (
    Broker,
    BrokerAddress,
    Endpoint,
    Engine,
    Module,
    RealTimeClock,
    Tick,
    VirtualClock,
)
from reactive_gest.runtime.wiring import wire

Q = np.zeros(27)


def pct(values: list[float]) -> dict[str, float]:
    a = np.asarray(values) * 1e6
    return {"p50_us": float(np.percentile(a, 50)), "p99_us": float(np.percentile(a, 99))}


async def _pair(base: str) -> tuple[zmq.asyncio.Context, Broker, Endpoint, Endpoint]:
    ctx = zmq.asyncio.Context()
    broker = Broker(zmq.Context.shadow(ctx.underlying), BrokerAddress.parse(base))
    a, b = Endpoint(ctx, broker.address, "a"), Endpoint(ctx, broker.address, "b")
    await wire(a, (), 5.0, base)
    await wire(b, ("pose",), 5.0, base)
    return ctx, broker, a, b


async def latency_inproc(n: int) -> dict[str, float]:
    ctx, broker, a, b = await _pair("inproc://bench")
    samples = []
    for i in range(n):
        a.publish("pose", PoseFrame(t=time.perf_counter(), seq=i, q=Q))
        for inc in await b.receive(timeout=5.0):
            if inc.topic == "pose":
                samples.append(time.perf_counter() - inc.message.t)
    for x in (a, b):
        x.close()
    broker.stop()
    ctx.term()
    return pct(samples)


RECEIVER = """
import asyncio, json, sys, time
import zmq.asyncio
from reactive_gest.runtime import BrokerAddress, Endpoint
from reactive_gest.runtime.wiring import wire
async def main():
    ctx = zmq.asyncio.Context()
    ep = Endpoint(ctx, BrokerAddress.parse(sys.argv[1]), "receiver")
    await wire(ep, ("pose",), 10.0, sys.argv[1])
    print("ready", flush=True)
    out = []
    while len(out) < int(sys.argv[2]):
        for inc in await ep.receive(timeout=10.0):
            if inc.topic == "pose":
                out.append(time.perf_counter() - inc.message.t)
    print(json.dumps(out), flush=True)
    ep.close(); ctx.term()
asyncio.run(main())
"""


async def latency_ipc(n: int, folder: Path) -> dict[str, float]:
    base = f"ipc://{folder}/bus"
    ctx = zmq.asyncio.Context()
    broker = Broker(zmq.Context.shadow(ctx.underlying), BrokerAddress.parse(base))
    a = Endpoint(ctx, broker.address, "a")
    await wire(a, (), 5.0, base)
    proc = subprocess.Popen(
        [sys.executable, "-c", RECEIVER, base, str(n)],
        cwd=folder,
        stdout=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None
    await asyncio.to_thread(proc.stdout.readline)
    await asyncio.sleep(0.2)
    for i in range(n):
        a.publish("pose", PoseFrame(t=time.perf_counter(), seq=i, q=Q))
        await asyncio.sleep(0.001)  # one message at a time, as a 1 kHz stream
    samples = json.loads(await asyncio.to_thread(proc.stdout.readline))
    proc.wait(timeout=10)
    a.close()
    broker.stop()
    ctx.term()
    return pct(samples)


async def throughput(n: int) -> float:
    ctx, broker, a, b = await _pair("inproc://rate")
    frame = PoseFrame(t=0.0, seq=0, q=Q)
    got = 0
    start = time.perf_counter()
    sent = 0
    while got < n:
        while sent < n and sent - got < 2000:
            a.publish("pose", frame)
            sent += 1
        got += sum(1 for inc in await b.receive(timeout=5.0) if inc.topic == "pose")
    rate = n / (time.perf_counter() - start)
    for x in (a, b):
        x.close()
    broker.stop()
    ctx.term()
    return rate


class Idle(Module):
    async def on_tick(self, tick: Tick) -> None:
        pass


class Chatty(Module):
    """Publishes a pose-sized frame each tick and takes everybody else's."""

    subscriptions = ("state",)

    async def on_tick(self, tick: Tick) -> None:
        self.publish(f"state.{self.name}", PoseFrame(t=tick.t, seq=tick.index, q=Q))


async def tick_cost(kind: type[Module], n_modules: int, ticks: int) -> float:
    modules = [kind(f"m{i}") for i in range(n_modules)]
    async with Engine(modules, VirtualClock(100.0)) as engine:
        await engine.run(10)
        start = time.perf_counter()
        await engine.run(ticks)
        return (time.perf_counter() - start) / ticks


async def realtime(seconds: float, n_modules: int) -> dict[str, float]:
    clock = RealTimeClock(100.0)
    modules = [Chatty(f"m{i}") for i in range(n_modules)]
    async with Engine(modules, clock) as engine:
        cpu, wall = time.process_time(), time.perf_counter()
        await engine.run_for(seconds)
        cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    late = clock.lateness()
    return {
        "lateness_p50_us": late.p50 * 1e6,
        "lateness_p99_us": late.p99 * 1e6,
        "lateness_max_us": late.max * 1e6,
        "skipped": late.skipped,
        "cpu_share": cpu / wall,
        "modules": n_modules,
    }


async def main(quick: bool) -> dict[str, Any]:
    n = 500 if quick else 3000
    results: dict[str, Any] = {"machine": platform.platform(), "cpus": os.cpu_count()}
    results["latency_inproc"] = await latency_inproc(n)
    with tempfile.TemporaryDirectory(prefix="rgb-", dir="/tmp") as folder:
        results["latency_ipc_process"] = await latency_ipc(n, Path(folder))
    results["messages_per_s_inproc"] = await throughput(20_000 if quick else 100_000)
    ticks = 200 if quick else 1000
    results["virtual_tick_s"] = {
        f"{kind.__name__.lower()}_{m}": await tick_cost(kind, m, ticks)
        for kind in (Idle, Chatty)
        for m in (1, 4, 16)
    }
    results["realtime_100hz"] = await realtime(2.0 if quick else 10.0, 4)
    return results


def report(r: dict[str, Any]) -> None:
    li, lp = r["latency_inproc"], r["latency_ipc_process"]
    print(f"one-way latency inproc:  p50 {li['p50_us']:.0f} us  p99 {li['p99_us']:.0f} us")
    print(
        f"one-way latency ipc (other process):  p50 {lp['p50_us']:.0f} us  "
        f"p99 {lp['p99_us']:.0f} us"
    )
    print(f"throughput inproc: {r['messages_per_s_inproc']:.0f} messages/s")
    for key, s in r["virtual_tick_s"].items():
        kind, m = key.rsplit("_", 1)
        print(
            f"virtual tick, {m:>2} {kind} modules: {s * 1e6:7.0f} us/tick  "
            f"{s * 1e6 / int(m):6.0f} us per module"
        )
    rt = r["realtime_100hz"]
    print(
        f"real-time 100 Hz, {rt['modules']} modules: lateness p50 {rt['lateness_p50_us']:.0f} "
        f"us  p99 {rt['lateness_p99_us']:.0f} us  max {rt['lateness_max_us']:.0f} us  "
        f"skipped {rt['skipped']}  CPU {rt['cpu_share'] * 100:.1f}% of one core"
    )


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/bus.json"))
    parser.add_argument("--quick", action="store_true", help="fewer samples")
    args = parser.parse_args()
    figures = asyncio.run(main(args.quick))
    report(figures)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(figures, indent=2) + "\n", encoding="utf-8")
