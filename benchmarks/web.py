"""The web viewer at 100 Hz: pose to drawn frame and frames drawn per second in headless
Chromium, bytes per second on one viewer's WebSocket, and the engine's extra CPU and tick
lateness with 1, 10 and 50 viewers connected.

The service runs in this process with `--web` (as `reactive-gest serve --web` does) and
the signer keeps moving (the paper's phrase, queued again a second before it ends). The
browser is Debian's Chromium, headless, driven by Selenium; its page records, for each
pose, the wall-clock time from the pose leaving the engine to the first frame drawn with
it (same machine, same clock). The viewers are real WebSocket clients (aiohttp) in
another process, so their work is not counted as the engine's; the engine's CPU is this
process's, with no viewer as the baseline. Prints the figures and writes JSON (``--out``,
default benchmarks/results/web.json).
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import multiprocessing as mp
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from reactive_gest.avatar import load_avatar
from reactive_gest.modules.service import Service
from reactive_gest.protocols.messages import Load, Perform
from reactive_gest.runtime.clock import RealTimeClock

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))  # the tests' headless Chromium


def viewers(url: str, count: int, seconds: float, out: Any) -> None:
    """``count`` WebSocket viewers for ``seconds`` after all are connected: bytes and
    poses each received."""
    import aiohttp

    async def one(http: aiohttp.ClientSession, ready: asyncio.Event, go: asyncio.Event,
                  got: list[float]) -> None:  # fmt: skip
        async with http.ws_connect(url + "ws") as ws:
            ready.set()
            end = None
            while end is None or time.monotonic() < end:
                msg = await ws.receive()  # read all along: nothing piles up before the count
                if go.is_set() and end is None:
                    end, got[2] = time.monotonic() + seconds, time.monotonic()
                if end is not None and msg.type == aiohttp.WSMsgType.BINARY:
                    got[0] += len(msg.data)
                    got[1] += 1
            got[2] = time.monotonic() - got[2]

    async def main() -> None:
        connector = aiohttp.TCPConnector(limit=0)
        async with aiohttp.ClientSession(connector=connector) as http:
            readies = [asyncio.Event() for _ in range(count)]
            go = asyncio.Event()
            counts = [[0.0, 0.0, 0.0] for _ in range(count)]
            tasks = [asyncio.ensure_future(one(http, r, go, c))
                     for r, c in zip(readies, counts, strict=True)]  # fmt: skip
            for r in readies:
                await r.wait()
            out.put("connected")
            await asyncio.sleep(1.0)  # settle
            out.put("measuring")
            go.set()
            await asyncio.gather(*tasks)
            out.put(counts)

    asyncio.run(main())


async def keep_moving(service: Service, stop: asyncio.Event) -> None:
    """The phrase queued again a second before it ends: the signer never stops."""
    while not stop.is_set():
        reply = await service.gateway.answer(Perform(id="Thanks", mode="queue"))
        ends = max((e.start + e.duration for e in getattr(reply, "estimates", [])), default=3.0)
        with contextlib.suppress(TimeoutError):
            await asyncio.wait_for(stop.wait(), max(ends - service.gateway.now - 1.0, 0.5))


async def viewer_phase(service: Service, count: int, seconds: float) -> dict[str, float]:
    loop = asyncio.get_running_loop()
    cpu0 = wall0 = 0.0
    counts: list[list[float]] = []
    if count:
        out: Any = mp.get_context("spawn").Queue()
        proc = mp.get_context("spawn").Process(
            target=viewers, args=(service.addresses.web, count, seconds, out)
        )
        proc.start()
        assert await loop.run_in_executor(None, out.get) == "connected"
        assert await loop.run_in_executor(None, out.get) == "measuring"
        t = os.times()
        cpu0, wall0 = t.user + t.system, time.perf_counter()
        counts = await loop.run_in_executor(None, out.get)
        proc.join(timeout=10)
    else:
        await asyncio.sleep(1.0)
        t = os.times()
        cpu0, wall0 = t.user + t.system, time.perf_counter()
        await asyncio.sleep(seconds)
    t = os.times()
    wall = time.perf_counter() - wall0
    late = service.clock.lateness(int(wall * service.clock.rate_hz))
    return {
        "cpu": (t.user + t.system - cpu0) / wall,
        "late_p99_ms": late.p99 * 1e3,
        "late_max_ms": late.max * 1e3,
        "bytes_per_s": float(np.mean([b / d for b, _, d in counts])) if counts else 0.0,
        "poses_per_s": float(np.mean([n / d for _, n, d in counts])) if counts else 0.0,
    }


def browse(url: str, seconds: float) -> dict[str, float]:
    """Open the page in headless Chromium; its frame rate and pose latencies while the
    signer moves."""
    from browser import chromium

    driver = chromium(800, 700)
    try:
        driver.get(url)
        deadline = time.monotonic() + 60
        while not driver.execute_script("return window.reactiveGest && window.reactiveGest.ready"):
            if time.monotonic() > deadline:
                raise RuntimeError("the page never connected")
            time.sleep(0.1)
        time.sleep(2.0)
        read = "const r = window.reactiveGest; return [r.drawn, r.latencies.length];"
        drawn0, seen0 = driver.execute_script(read)
        start = time.perf_counter()
        time.sleep(seconds)
        drawn1, _ = driver.execute_script(read)
        wall = time.perf_counter() - start
        latencies = driver.execute_script(
            "return window.reactiveGest.latencies.slice(arguments[0])", seen0
        )
        errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    finally:
        driver.quit()
    return {
        "browser_fps": (drawn1 - drawn0) / wall,
        "pose_to_drawn_p50_ms": float(np.percentile(latencies, 50)),
        "pose_to_drawn_p99_ms": float(np.percentile(latencies, 99)),
        "poses_drawn": len(latencies),
        "browser_console_errors": len(errors),
    }


async def measure(rate: float, seconds: float, counts: list[int]) -> dict[str, Any]:
    service = Service(load_avatar(), "tcp://127.0.0.1:0", clock=RealTimeClock(rate),
                      web="127.0.0.1:0")  # fmt: skip
    figures: dict[str, Any] = {"rate_hz": rate}
    async with service:
        text = (ROOT / "examples" / "thanks.qsl").read_text()
        service.gateway.submit(Load(text=text, name="thanks.qsl"))
        stop = asyncio.Event()
        runner = asyncio.create_task(service.serve(stop))
        mover = asyncio.create_task(keep_moving(service, stop))
        figures |= await asyncio.to_thread(browse, service.addresses.web, seconds)
        base = await viewer_phase(service, 0, seconds)
        figures["engine_cpu_no_viewer"] = base["cpu"]
        figures["tick_lateness_p99_ms_no_viewer"] = base["late_p99_ms"]
        for n in counts:
            got = await viewer_phase(service, n, seconds)
            figures[f"engine_extra_cpu_{n}_viewers"] = got["cpu"] - base["cpu"]
            figures[f"tick_lateness_p99_ms_{n}_viewers"] = got["late_p99_ms"]
            figures[f"tick_lateness_max_ms_{n}_viewers"] = got["late_max_ms"]
            figures[f"poses_per_s_per_viewer_{n}_viewers"] = got["poses_per_s"]
            if n == 1:
                figures["websocket_bytes_per_s_one_viewer"] = got["bytes_per_s"]
        stop.set()
        await asyncio.gather(runner, mover)
    figures |= {"machine": platform.machine(), "python": platform.python_version()}
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rate", type=float, default=100.0)
    parser.add_argument("--seconds", type=float, default=12.0, help="each phase's length")
    parser.add_argument("--viewers", default="1,10,50")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "web.json")
    args = parser.parse_args()
    counts = [int(x) for x in args.viewers.split(",")]
    figures = asyncio.run(measure(args.rate, args.seconds, counts))
    for key, value in figures.items():
        print(f"{key:36} {value:.3f}" if isinstance(value, float) else f"{key:36} {value}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(figures, indent=2) + "\n")


if __name__ == "__main__":
    main()
