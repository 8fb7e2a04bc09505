"""Running the real `reactive-gest` commands as processes for the live tests."""

from __future__ import annotations

import os
import queue
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import msgspec.msgpack as msgpack
import zmq

ROOT = Path(__file__).resolve().parent.parent
THANKS = ROOT / "examples" / "thanks.qsl"


def command(*args: str) -> list[str]:
    return [sys.executable, "-m", "reactive_gest", *args]


@dataclass
class Process:
    """A running command; `lines` is what it printed so far (read by a thread)."""

    proc: subprocess.Popen[str]
    lines: list[str] = field(default_factory=list)
    _queue: queue.Queue[str | None] = field(default_factory=queue.Queue)

    def __post_init__(self) -> None:
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self._queue.put(line.rstrip("\n"))
        self._queue.put(None)

    def expect(self, prefix: str, timeout: float = 20.0) -> str:
        """The first printed line starting with ``prefix`` (reading on as needed)."""
        deadline = time.monotonic() + timeout
        for line in self.lines:
            if line.startswith(prefix):
                return line
        while time.monotonic() < deadline:
            try:
                got = self._queue.get(timeout=0.1)
            except queue.Empty:
                continue
            if got is None:
                break
            self.lines.append(got)
            if got.startswith(prefix):
                return got
        raise AssertionError(f"no line starting {prefix!r}; printed: {self.lines}")

    def drain(self, timeout: float = 5.0) -> list[str]:
        """Every line, once the process has ended."""
        while (got := self._queue.get(timeout=timeout)) is not None:
            self.lines.append(got)
        return self.lines

    def address(self, label: str) -> str:
        return self.expect(label).split()[1]

    def stop(self, sig: int = signal.SIGTERM, timeout: float = 10.0) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            raise


@contextmanager
def running(*args: str, cwd: Path, env: dict[str, str] | None = None) -> Iterator[Process]:
    """Start ``reactive-gest ARGS`` (from ``cwd``, so the source tree shadows nothing)."""
    env = {**os.environ, "PYTHONUNBUFFERED": "1", **(env or {})}
    proc = subprocess.Popen(
        command(*args),
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=env,
    )
    p = Process(proc)
    try:
        yield p
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for stream in (proc.stdout, proc.stderr):
            if stream is not None:
                stream.close()


@contextmanager
def served(cwd: Path, *extra: str) -> Iterator[tuple[Process, str, str]]:
    """`serve` on free loopback ports with the paper's signs loaded: (process, commands,
    streams)."""
    with running(
        "serve", "--bind", "tcp://127.0.0.1:0", "--lexicon", str(THANKS), *extra, cwd=cwd
    ) as p:
        commands, streams = p.address("commands"), p.address("streams")
        p.expect("serving")
        yield p, commands, streams


def rss_bytes(pid: int) -> int:
    with open(f"/proc/{pid}/status") as f:
        line = next(line for line in f if line.startswith("VmRSS"))
    return int(line.split()[1]) * 1024


def status_ok(ctx: zmq.Context[zmq.Socket[bytes]], to: str) -> bool:
    dealer = ctx.socket(zmq.DEALER)
    dealer.linger = 0
    dealer.connect(to)
    dealer.send(msgpack.encode({"v": 1, "type": "status"}))
    answered = bool(dealer.poll(5000))
    dealer.close()
    return answered
