"""The real-time clock alone: tick lateness and CPU share for each way of waking.

For each timer (``timerfd``, ``sleep-spin``), rate (``--rates``, default 100 and 1000 Hz)
and load (an otherwise idle loop; a busy one that works ``--work`` s per tick, 300 us by
default), a task waits for every tick for ``--seconds`` (default 20) and records how late
each wait returned (perf_counter after the wait minus the tick's deadline, every tick, not
just the clock's window) and the process CPU share (time.process_time / wall). The timers
alternate per condition so that a change in the machine's load falls on both. A bare
``time.sleep`` loop, measured the same way, shows what the machine itself allows.
Prints the figures and writes JSON (``--out``, default benchmarks/results/clock.json).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import platform
import time
from pathlib import Path
from typing import Any

import numpy as np

from reactive_gest.runtime.clock import RealTimeClock

TIMERS = ("timerfd", "sleep-spin")


def work(seconds: float) -> None:
    """Busy the loop for ``seconds`` of CPU, as a tick's modules would."""
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        pass


def summary(late: list[float], skipped: int, cpu: float, wall: float) -> dict[str, Any]:
    a = np.array(late)
    return {
        "ticks": len(late),
        "skipped": skipped,
        "lateness_p50_us": float(np.percentile(a, 50)) * 1e6,
        "lateness_p99_us": float(np.percentile(a, 99)) * 1e6,
        "lateness_max_us": float(a.max()) * 1e6,
        "cpu_share": cpu / wall,
    }


async def run_clock(timer: str, rate: float, seconds: float, busy: float) -> dict[str, Any]:
    clock = RealTimeClock(rate, timer=timer)  # type: ignore[arg-type]
    late: list[float] = []
    clock.start()
    cpu, wall = time.process_time(), time.perf_counter()
    index = 0
    while index < rate * seconds:
        index = await clock.wait(index)
        late.append(time.perf_counter() - (clock.t0 + index / rate))
        if busy:
            work(busy)
        index += 1
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    skipped = clock.lateness().skipped
    assert clock.timer == timer
    clock.close()
    return summary(late, skipped, cpu, wall)


def run_bare_sleep(rate: float, seconds: float, busy: float) -> dict[str, Any]:
    """The floor: a plain blocking ``time.sleep`` to each deadline, no event loop."""
    late: list[float] = []
    t0 = time.perf_counter()
    cpu = time.process_time()
    skipped, index = 0, 0
    while index < rate * seconds:
        now = time.perf_counter()
        due = int((now - t0) * rate)
        if due > index:
            skipped, index = skipped + due - index, due
        deadline = t0 + index / rate
        if deadline > now:
            time.sleep(deadline - now)
        late.append(time.perf_counter() - deadline)
        if busy:
            work(busy)
        index += 1
    return summary(late, skipped, time.process_time() - cpu, time.perf_counter() - t0)


def main(rates: list[float], seconds: float, busy: float) -> dict[str, Any]:
    results: dict[str, Any] = {
        "machine": platform.platform(),
        "python": platform.python_version(),
        "cpus": os.cpu_count(),
        "seconds": seconds,
        "work_s": busy,
        "load_average_before": os.getloadavg(),
        "runs": [],
    }
    for rate in rates:
        for load in ("idle", "busy"):
            per_tick = busy if load == "busy" else 0.0
            for timer in (*TIMERS, "bare-sleep"):
                if timer == "bare-sleep":
                    figures = run_bare_sleep(rate, seconds, per_tick)
                else:
                    figures = asyncio.run(run_clock(timer, rate, seconds, per_tick))
                row = {"timer": timer, "rate_hz": rate, "load": load, **figures}
                results["runs"].append(row)
                print_row(row)
    results["load_average_after"] = os.getloadavg()
    return results


def print_row(r: dict[str, Any]) -> None:
    print(
        f"{r['timer']:>10} {r['rate_hz']:6.0f} Hz {r['load']:>4}: lateness p50 "
        f"{r['lateness_p50_us']:6.0f} us  p99 {r['lateness_p99_us']:7.0f} us  max "
        f"{r['lateness_max_us']:7.0f} us  skipped {r['skipped']:5d} of {r['ticks'] + r['skipped']}"
        f"  CPU {r['cpu_share'] * 100:5.1f}% of one core",
        flush=True,
    )


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/clock.json"))
    parser.add_argument("--seconds", type=float, default=20.0, help="per run")
    parser.add_argument("--rates", type=float, nargs="+", default=[100.0, 1000.0])
    parser.add_argument("--work", type=float, default=3e-4, help="busy loop's work per tick, s")
    args = parser.parse_args()
    figures = main(args.rates, args.seconds, args.work)
    print(
        f"load average before {figures['load_average_before']}, after "
        f"{figures['load_average_after']}"
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(figures, indent=2) + "\n", encoding="utf-8")
