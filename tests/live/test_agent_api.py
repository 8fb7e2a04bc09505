"""The Python API (`from reactive_gest import Engine`) inside the caller's asyncio loop:
handles with estimates and start / end awaitables, the event iterator, refusals with
QSL positions, interrupt; and the example agent as a user runs it."""

from __future__ import annotations

import asyncio
import subprocess
import sys
from pathlib import Path

import pytest
from live_helpers import ROOT, THANKS

from reactive_gest import (
    CommandError,
    Engine,
    Event,
    PerformanceCancelled,
    PerformanceInterrupted,
)
from reactive_gest.runtime.clock import VirtualClock

BAD = """begin gesture Bad
  parbegin elementary-gesture
    begin seq-gestem
      pointing(point(forward, medail))
    end seq-gestem
  parend elementary-gesture
end gesture
"""


def engine() -> Engine:
    return Engine([THANKS], clock=VirtualClock(100.0))


def test_a_handle_resolves_its_start_and_end_as_the_events_say() -> None:
    async def go() -> None:
        async with engine() as e:
            seen: list[Event] = []

            async def read() -> None:
                async for m in e.events():
                    if isinstance(m, Event):
                        seen.append(m)
                        if m.kind == "ended" and m.key == "You":
                            return

            reader = asyncio.create_task(read())
            await asyncio.sleep(0)
            h = await e.perform(id="You")
            assert h.estimates[0].description_id == "You"
            start, end = await h.started, await h.ended
            assert start == pytest.approx(h.estimates[0].start, abs=0.02)
            assert end - start == pytest.approx(h.estimates[0].duration, rel=0.5)
            assert not h.cancelled
            assert await h.wait() == end
            await asyncio.wait_for(reader, 10)
            ours = [m for m in seen if m.request_id == h.request_id]
            assert (ours[0].kind, ours[0].key) == ("started", h.root)
            assert (ours[-1].kind, ours[-1].key) == ("ended", h.root)

    asyncio.run(go())


def test_refusals_raise_command_error_with_the_qsl_position() -> None:
    async def go() -> None:
        async with engine() as e:
            with pytest.raises(CommandError) as caught:
                await e.perform(qsl=BAD)
            (d,) = caught.value.diagnostics
            assert (d.line, d.column) == (4, 31) and "medial" in d.text
            with pytest.raises(CommandError, match="Nobody"):
                await e.perform(id="Nobody")

    asyncio.run(go())


def test_interrupt_and_now_resolve_the_handles_they_cut_short() -> None:
    async def go() -> None:
        async with engine() as e:
            a = await e.perform(id="Thank you")
            b = await e.perform(id="Me")
            await a.started
            c = await e.perform(id="You", mode="now")
            await a.ended
            await b.ended
            assert a.cancelled and b.cancelled
            await c.started
            e.interrupt()
            await c.ended
            assert c.cancelled
            assert e.status().playing == []
            with pytest.raises(PerformanceInterrupted) as cut:
                await a.wait()
            assert cut.value.detail == "interrupted" and cut.value.handle is a
            with pytest.raises(PerformanceCancelled):
                await b.wait()

    asyncio.run(go())


def test_estimate_and_load_through_the_api() -> None:
    async def go() -> None:
        async with engine() as e:
            assert "Thank you" in e.ids
            added = await e.load(BAD.replace("medail", "medial").replace("Bad", "Good"), "good.qsl")
            assert added == ["Good"]
            est, *_ = await e.estimate(id="Good")
            assert est.start == 0.0 and est.duration > 0.2

    asyncio.run(go())


def test_the_example_agent_signs_the_words_it_knows(tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "agent.py")], input="well, thank you\n",
        cwd=tmp_path, capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "Thank you: request 1" in done.stdout
    assert "#1 ended Thank you" in done.stdout


def test_a_one_line_qsl_text_is_qsl_and_an_id_is_an_id() -> None:
    async def go() -> None:
        async with engine() as e:
            # one line given as QSL is read as QSL (its error is a QSL position), never
            # looked up as an id
            one_line = "begin seq-gestem Tap right-arm pointing(point(forward)) end seq-gestem"
            with pytest.raises(CommandError) as caught:
                await e.perform(qsl=one_line)
            (d,) = caught.value.diagnostics
            assert (d.line, d.column) == (1, 32)
            tap = "begin seq-gestem Tap right-arm\n  pointing(point(forward))\nend seq-gestem\n"
            h = await e.perform(qsl=tap)
            assert h.root == "Tap"
            await h.wait()
            with pytest.raises(ValueError, match="exactly one"):
                await e.perform(id="You", qsl=one_line)
            with pytest.raises(ValueError, match="exactly one"):
                await e.perform()

    asyncio.run(go())


def test_a_rate_and_a_clock_together_are_refused() -> None:
    with pytest.raises(ValueError, match="not both"):
        Engine([THANKS], rate=50.0, clock=VirtualClock(100.0))


SIGML = """<?xml version="1.0" encoding="utf-8"?>
<sigml>
  <hamgestural_sign gloss="TIK">
    <sign_manual>
      <handconfig handshape="finger2" extfidir="o" palmor="d"/>
      <location_bodyarm location="chest" contact="touch"/>
      <directedmotion direction="o" size="small"/>
    </sign_manual>
  </hamgestural_sign>
</sigml>
"""


def test_sigml_is_loaded_and_performed_through_the_api() -> None:
    async def go() -> None:
        async with engine() as e:
            assert await e.load(SIGML, "tik", format="sigml") == ["TIK"]
            handle = await e.perform(id="TIK")
            assert handle.root == "TIK"
            await handle.wait()
            direct = await e.perform(sigml=SIGML.replace("TIK", "TAK"))
            assert direct.root == "TAK"
            await direct.wait()
            with pytest.raises(CommandError) as caught:  # SiGML errors at their position
                await e.perform(sigml=SIGML.replace("<sign_manual>", "<sign_manual"))
            assert caught.value.diagnostics[0].line > 1
            with pytest.raises(CommandError):  # a QSL text may not be named as SiGML
                await e.load("", "x.sigml")

    asyncio.run(go())


def test_a_bml_block_through_the_api_gives_its_feedback_as_it_comes() -> None:
    block = """<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="hi">
      <gesture id="g" lexeme="WAVE" start="0.5"/></bml>"""

    async def go() -> list[str]:
        async with engine() as e:
            h = await e.perform_bml(block)
            assert h.root == "hi"
            said = [m async for m in h.feedback_messages()]
            assert await h.wait() > 0.5
            with pytest.raises(CommandError, match="PARSING_FAILURE"):
                await e.perform_bml("<bml>")
            return said

    said = asyncio.run(go())
    assert said[0].startswith("<predictionFeedback")
    assert 'id="hi:start"' in said[1] and 'id="hi:end"' in said[-1]
    assert sum("<syncPointProgress" in m for m in said) == 7


def test_a_target_placed_in_the_scene_is_what_bml_pointing_aims_at() -> None:
    block = """<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="p">
      <pointing id="at" target="door" mode="RIGHT_HAND"/></bml>"""

    async def go() -> tuple[list[str], list[str]]:
        async with engine() as e:
            with pytest.raises(CommandError, match="3 finite numbers"):
                e.place("door", (float("nan"), 0.0, 1.0))
            e.place("door", (0.8, 1.5, 1.4))
            placed = await e.perform_bml(block)
            said = [m async for m in placed.feedback_messages()]
            e.place("door", None)
            gone = await e.perform_bml(block.replace('id="p"', 'id="q"'))
            return said, [m async for m in gone.feedback_messages()]

    placed, removed = asyncio.run(go())
    assert not any("warningFeedback" in m for m in placed)
    assert sum("<syncPointProgress" in m for m in placed) == 7
    assert any('type="NO_SUCH_TARGET"' in m for m in removed)


def test_an_embedded_engine_serves_the_web_viewer_too() -> None:
    import json

    import aiohttp

    async def go() -> None:
        async with Engine([THANKS], web="127.0.0.1:0") as e:
            page = e.addresses.web
            assert page.startswith("http://127.0.0.1:") and page.endswith("/")
            async with aiohttp.ClientSession() as http, http.ws_connect(page + "ws") as ws:
                hello = json.loads((await ws.receive(timeout=10)).data)
                assert hello["type"] == "hello"
                h = await e.perform(id="You")
                while True:
                    msg = await ws.receive(timeout=10)
                    if (
                        msg.type == aiohttp.WSMsgType.TEXT
                        and json.loads(msg.data)["type"] == "caption"
                    ):
                        assert json.loads(msg.data)["text"] == "You"
                        break
                await h.wait()

    asyncio.run(go())
