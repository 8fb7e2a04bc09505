"""BML live at 100 Hz: a block of one speech and three gestures, from the `bml` command to
its `predictionFeedback` and to the first motion, measured by a client in another process.

The service runs in this process (as `reactive-gest serve` does, on loopback TCP); the
client subscribes to the event and pose streams, sends the block, and times the reply,
the block's predictionFeedback on the event stream and the first pose frame that moves.
The first block of a run measures its gestures (one performance each on the virtual clock,
kept); it is reported apart ("first"), the trials after it are the steady state. Each
trial starts at rest (after an interrupt), with a block id of its own.
Prints the figures and writes JSON (``--out``, default benchmarks/results/bml.json).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import multiprocessing as mp
import platform
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import zmq

from reactive_gest.avatar import load_avatar
from reactive_gest.modules.service import Service
from reactive_gest.protocols import codec
from reactive_gest.protocols.messages import Bml, Feedback, Interrupt, PoseFrame
from reactive_gest.runtime.clock import RealTimeClock

ROOT = Path(__file__).resolve().parent.parent
#: A joint step (rad per tick) below this is no motion.
STILL = 1e-4
BLOCK = """<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="{id}" characterId="Ada">
  <speech id="s"><text>Good morning, <sync id="a"/>I wanted to <sync id="b"/>show you
  <sync id="c"/>this.</text></speech>
  <gesture id="g1" lexeme="BEAT" stroke="s:a"/>
  <gesture id="g2" lexeme="WAVE" mode="LEFT_HAND" stroke="s:b"/>
  <gesture id="g3" lexeme="POINT" stroke="s:c"/>
</bml>"""


def client(commands: str, streams: str, trials: int, out: Any) -> None:
    ctx = zmq.Context()
    sub = ctx.socket(zmq.SUB)
    sub.subscribe(b"event")
    sub.subscribe(b"pose")
    sub.connect(streams)
    dealer = ctx.socket(zmq.DEALER)
    dealer.connect(commands)
    rows: list[dict[str, float]] = []
    last: np.ndarray | None = None
    time.sleep(0.5)
    for i in range(trials + 1):
        sent = time.perf_counter()
        dealer.send(codec.encode(Bml(xml=BLOCK.format(id=f"b{i}"), ref=str(i)))[0])
        replied = predicted = moved = None
        give_up = sent + 20.0
        while (None in (replied, predicted, moved)) and time.perf_counter() < give_up:
            if replied is None and dealer.poll(0):
                reply = dealer.recv()
                replied = time.perf_counter()
                if b"accepted" not in reply:
                    print("refused:", reply, file=sys.stderr)
                    return
            if not sub.poll(5):
                continue
            frames = sub.recv_multipart()
            now = time.perf_counter()
            _, msg = codec.decode_frames(frames[:3])
            if isinstance(msg, Feedback) and msg.xml.startswith("<predictionFeedback"):
                predicted = predicted or now
            elif isinstance(msg, PoseFrame):
                q = np.array(msg.q)
                if last is not None and float(np.abs(q - last).max()) > STILL and moved is None:
                    moved = now
                last = q
        if None in (replied, predicted, moved):
            break
        assert replied is not None and predicted is not None and moved is not None
        rows.append(
            {
                "reply": replied - sent,
                "prediction": predicted - sent,
                "first_motion": moved - sent,
                "reply_to_motion": moved - replied,
            }
        )
        time.sleep(0.3)
        dealer.send(codec.encode(Interrupt())[0])
        dealer.poll(5000)
        dealer.recv()
        quiet = time.perf_counter()
        while time.perf_counter() - quiet < 0.5:  # back at rest, still
            if sub.poll(100):
                _, msg = codec.decode_frames(sub.recv_multipart()[:3])
                if isinstance(msg, PoseFrame):
                    q = np.array(msg.q)
                    if last is not None and float(np.abs(q - last).max()) > STILL:
                        quiet = time.perf_counter()
                    last = q
    out.put(rows)
    sub.close(linger=0)
    dealer.close(linger=0)
    ctx.term()


def pct(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


async def measure(rate: float, trials: int) -> dict[str, Any]:
    service = Service(load_avatar(), "tcp://127.0.0.1:0", clock=RealTimeClock(rate))
    async with service:
        out: Any = mp.get_context("spawn").Queue()
        args = (service.addresses.commands, service.addresses.streams, trials, out)
        proc = mp.get_context("spawn").Process(target=client, args=args)
        proc.start()
        stop = asyncio.Event()
        runner = asyncio.create_task(service.serve(stop))
        rows = await asyncio.get_running_loop().run_in_executor(None, out.get)
        stop.set()
        await runner
        proc.join(timeout=10)
        late = service.clock.lateness()
    first, steady = rows[:1], rows[1:]
    figures: dict[str, Any] = {"rate_hz": rate, "trials": len(steady)}
    for key in ("reply", "prediction", "first_motion", "reply_to_motion"):
        figures[f"first_{key}_ms"] = first[0][key] * 1e3 if first else float("nan")
        values = [r[key] for r in steady]
        figures[f"{key}_p50_ms"] = pct(values, 50) * 1e3
        figures[f"{key}_p99_ms"] = pct(values, 99) * 1e3
    figures |= {
        "tick_lateness_p99_ms": late.p99 * 1e3,
        "skipped_ticks": late.skipped,
        "machine": platform.machine(),
        "python": platform.python_version(),
    }
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rate", type=float, default=100.0)
    parser.add_argument("--trials", type=int, default=30)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "bml.json")
    args = parser.parse_args()
    figures = asyncio.run(measure(args.rate, args.trials))
    for key, value in figures.items():
        print(f"{key:28} {value:.3f}" if isinstance(value, float) else f"{key:28} {value}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(figures, indent=2) + "\n")


if __name__ == "__main__":
    main()
