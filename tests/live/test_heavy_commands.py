"""A large lexicon does not freeze the real-time loop: `serve` as a real process, four
legal 1 MiB loads, then performs by id and by text, with the pose stream watched."""

from __future__ import annotations

import itertools
import threading
import time
from pathlib import Path
from typing import Any

import msgspec.msgpack as msgpack
import zmq
from live_helpers import served

GESTURE = """begin gesture G{n}
  parbegin elementary-gesture
    begin seq-gestem
      pointing(point(right-forward-up, distal))
    end seq-gestem
    begin seq-gestem
      configuration(fist, f-spread(index))
    end seq-gestem
  parend elementary-gesture
end gesture
"""


def lexicon_text(first: int, size: int = 1_000_000) -> tuple[str, int]:
    """Distinct gestures from ``G{first}`` on, about ``size`` characters; the next index."""
    parts, n, total = [], first, 0
    while total < size:
        parts.append(GESTURE.format(n=n))
        total += len(parts[-1])
        n += 1
    return "".join(parts), n


class PoseWatch(threading.Thread):
    """Arrival times of the pose stream's frames, in another thread."""

    def __init__(self, ctx: zmq.Context[zmq.Socket[bytes]], streams: str) -> None:
        super().__init__(daemon=True)
        self.sub = ctx.socket(zmq.SUB)
        self.sub.linger = 0
        self.sub.subscribe(b"pose")
        self.sub.connect(streams)
        self.arrivals: list[float] = []
        self.running = True

    def run(self) -> None:
        while self.running:
            if self.sub.poll(50):
                self.sub.recv_multipart()
                self.arrivals.append(time.monotonic())
        self.sub.close()

    def largest_gap(self, since: float) -> float:
        times = [t for t in self.arrivals if t >= since]
        return max(b - a for a, b in itertools.pairwise(times))


def ask(dealer: zmq.Socket[bytes], ref: str, **command: Any) -> None:
    dealer.send(msgpack.encode({"v": 1, "ref": ref, **command}))


def replies(dealer: zmq.Socket[bytes], count: int, timeout: float = 60) -> list[dict[str, Any]]:
    got: list[dict[str, Any]] = []
    deadline = time.monotonic() + timeout
    while len(got) < count and dealer.poll(max(0, int((deadline - time.monotonic()) * 1000))):
        reply = msgpack.decode(dealer.recv())
        got.append({**reply, "at": time.monotonic()})
    return got


def test_loads_and_performs_on_a_large_lexicon_keep_the_clock_ticking(tmp_path: Path) -> None:
    texts, n = [], 0
    for _ in range(4):  # made before the watch starts: this process's GIL would blur it
        text, n = lexicon_text(n)
        texts.append(msgpack.encode({"v": 1, "type": "load", "name": f"lex{n}.qsl", "text": text}))
    with served(tmp_path) as (proc, to, streams):
        ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        watch = PoseWatch(ctx, streams)
        watch.start()
        dealer = ctx.socket(zmq.DEALER)
        dealer.linger = 0
        dealer.connect(to)
        try:
            time.sleep(0.5)
            begin = time.monotonic()
            for k, load in enumerate(texts):
                dealer.send(load)
                ask(dealer, f"status{k}", type="status")
                first, second = replies(dealer, 2)
                # status is answered while the load is under way, not after it
                assert [first["ref"], second.get("ref")] == [f"status{k}", ""], first
                assert second["type"] == "accepted", second
                assert len(second["loaded"]) == 1000  # the reply lists 1000 at most
            asked = time.monotonic()
            ask(dealer, "by-id", type="perform", id=f"G{n - 1}")
            (by_id,) = replies(dealer, 1)
            assert by_id["type"] == "accepted" and by_id["at"] - asked < 1.0
            phrase = "begin phrase P\n  G0\n  G7\nend phrase\n"
            asked = time.monotonic()
            ask(dealer, "by-text", type="perform", qsl=phrase)
            (by_text,) = replies(dealer, 1)
            assert by_text["type"] == "accepted", by_text
            time.sleep(0.3)
            assert watch.largest_gap(begin) < 0.25
        finally:
            watch.running = False
            watch.join()
            dealer.close()
            ctx.term()
        assert proc.stop() == 0
