"""The gateway's heavy work (parsing, checking, compiling QSL) in a process of its own.

A large lexicon costs seconds to parse and check, and its syntax trees make every full
garbage collection of the process that holds them long: on the engine's thread either
would stall the real-time clock (a thread of the same process still does, through the
GIL and the collector). The worker process keeps its own parsed lexicon; the engine's
process sends it each heavy command and gets back the Score, the error reply, or the
ids a load added. Commands go one at a time. A worker that dies is started again with
the texts loaded so far (the caller keeps them), and the command it was on is answered
with an error.
"""

from __future__ import annotations

import asyncio
import contextlib
import multiprocessing
import multiprocessing.connection
from dataclasses import replace
from typing import Any

from ..avatar import Side, load_avatar
from ..bml.realize import Realized
from ..score.model import Vec3
from .commands import Commands, Heavy, LoadedLexicon, Work

#: Seconds the worker is given to leave on its own when the engine stops.
STOP_GRACE = 1.0


class WorkerDied(RuntimeError):
    """The worker process ended while it held a command."""


def _serve(conn: multiprocessing.connection.Connection, height: float, dominant: Side,
           texts: dict[str, str]) -> None:  # fmt: skip
    commands = Commands(load_avatar(height, dominant))
    commands.preload(texts)
    while True:
        try:
            got = conn.recv()
        except EOFError:
            return
        if got is None:
            return
        command, commands.scene = got
        conn.send(_slim(commands.run(command)))


def _exchange(conn: multiprocessing.connection.Connection, order: Any) -> Any:
    """Send ``order`` to the worker and wait for its answer (on a thread)."""
    conn.send(order)
    return conn.recv()


def _slim(work: Work) -> Work:
    """What the engine needs of a load: the ids (the parsed lexicon stays here); of a
    BML block, its realization without the speech's audio (the live service plays none)."""
    if isinstance(work, LoadedLexicon):
        return LoadedLexicon(work.ids, None)
    if isinstance(work, Realized):
        speeches = [replace(s, spoken=replace(s.spoken, audio=None)) for s in work.speeches]
        return replace(work, speeches=speeches)
    return work


class CompileWorker:
    """``await worker.work(command, texts)``: a heavy command's work, in the worker."""

    def __init__(self, height: float, dominant: Side) -> None:
        self.height, self.dominant = height, dominant
        self._ctx = multiprocessing.get_context("spawn")
        self._proc: Any = None
        self._conn: multiprocessing.connection.Connection | None = None

    def start(self, texts: dict[str, str]) -> None:
        """Start the worker (it loads ``texts``, the lexicon so far) unless it runs."""
        if self._proc is not None and self._proc.is_alive():
            return
        self._conn, child = self._ctx.Pipe()
        self._proc = self._ctx.Process(
            target=_serve, args=(child, self.height, self.dominant, texts),
            name="reactive-gest-compile", daemon=True,
        )  # fmt: skip
        self._proc.start()
        child.close()

    async def work(
        self, command: Heavy, texts: dict[str, str], scene: dict[str, Vec3] | None = None
    ) -> Work:
        """Run ``command`` (with the places of the ``scene`` BML pointing aims at);
        `WorkerDied` if the worker ended meanwhile (it is restarted with ``texts`` at the
        next command)."""
        self.start(texts)
        conn = self._conn
        assert conn is not None
        loop = asyncio.get_running_loop()
        try:
            # sent off the loop too: a large load fills the pipe and the send waits for
            # the worker to read (for as long as its start takes, the first time)
            result: Work = await loop.run_in_executor(
                None, _exchange, conn, (command, dict(scene or {}))
            )
        except (EOFError, OSError) as exc:
            self._reap()
            raise WorkerDied(f"the compiler process stopped ({type(exc).__name__})") from None
        return result

    def _reap(self) -> None:
        if self._proc is not None:
            self._proc.kill()
            self._proc.join(STOP_GRACE)
        if self._conn is not None:
            self._conn.close()
        self._proc = self._conn = None

    def close(self) -> None:
        """Stop the worker (killed if it does not leave within `STOP_GRACE`)."""
        if self._conn is not None and self._proc is not None and self._proc.is_alive():
            with contextlib.suppress(OSError):
                self._conn.send(None)
            self._proc.join(STOP_GRACE)
        self._reap()
