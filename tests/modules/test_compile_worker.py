"""The compile worker process: the same answers as the engine's own `Commands`, and a
worker that dies is replaced with the lexicon loaded so far."""

from __future__ import annotations

import asyncio
import os
import signal

import pytest

from reactive_gest.avatar import load_avatar
from reactive_gest.modules.commands import Commands, LoadedLexicon
from reactive_gest.modules.compile_worker import CompileWorker, WorkerDied
from reactive_gest.protocols.messages import EstimateRequest, Load, Perform
from reactive_gest.score.model import Score

SIGN = """begin gesture Reach
  parbegin elementary-gesture
    begin seq-gestem
      pointing(point(right-forward, distal))
    end seq-gestem
  parend elementary-gesture
end gesture
"""


def test_the_worker_compiles_what_the_engine_would_and_survives_its_death() -> None:
    avatar = load_avatar()
    here = Commands(avatar)
    here.run(Load(text=SIGN, name="reach.qsl"))
    expected = here.work(Perform(id="Reach"))
    assert isinstance(expected, Score)

    async def scenario() -> None:
        worker = CompileWorker(avatar.height, avatar.dominant)
        try:
            loaded = await worker.work(Load(text=SIGN, name="reach.qsl"), {})
            assert isinstance(loaded, LoadedLexicon) and loaded.ids == {"Reach"}
            assert loaded.loaded is None  # the parsed lexicon stays in the worker
            assert await worker.work(Perform(id="Reach"), {"reach.qsl": SIGN}) == expected
            os.kill(worker._proc.pid, signal.SIGKILL)
            with pytest.raises(WorkerDied):
                await worker.work(EstimateRequest(id="Reach"), {"reach.qsl": SIGN})
            # restarted with the texts given: the lexicon is there again
            assert await worker.work(Perform(id="Reach"), {"reach.qsl": SIGN}) == expected
        finally:
            worker.close()
        assert worker._proc is None

    asyncio.run(scenario())
