"""A small conversational agent: it reads lines of text and signs the words it knows.

    python examples/agent.py [LEXICON...]      (default: examples/thanks.qsl)

Each line is split into words; runs of words that name a description of the lexicon
(longest first, case-insensitive: "thank you", "listen to") are queued as performances,
and every event is printed as it comes, on the engine's clock. An empty line interrupts.
"""

from __future__ import annotations

import asyncio
import sys
from pathlib import Path

from reactive_gest import CommandError, Engine
from reactive_gest.protocols.messages import Event

HERE = Path(__file__).parent
LONGEST = 4


def signs_in(line: str, known: dict[str, str]) -> list[str]:
    """The lexicon ids the line names, in order, longest phrases first."""
    words, out, i = line.lower().split(), [], 0
    while i < len(words):
        for n in range(min(LONGEST, len(words) - i), 0, -1):
            found = known.get(" ".join(words[i : i + n]).strip(".,!?"))
            if found is not None:
                out.append(found)
                i += n
                break
        else:
            i += 1
    return out


async def show_events(engine: Engine) -> None:
    async for e in engine.events():
        if isinstance(e, Event):
            where = f" {e.chain}" if e.chain else ""
            print(f"  [{e.t:7.3f}] #{e.request_id} {e.kind} {e.description_id}{where}")
        else:
            print(f"  [{e.t:7.3f}] system {e.kind} {e.module} {e.detail}")


async def main(lexicon: list[str]) -> None:
    async with Engine(lexicon) as engine:
        known = {i.lower(): i for i in engine.ids}
        last = None
        printer = asyncio.create_task(show_events(engine))
        print("type a sentence ('thank you', 'me'...); an empty line interrupts; Ctrl-D ends")
        loop = asyncio.get_running_loop()
        while line := await loop.run_in_executor(None, sys.stdin.readline):
            if not line.strip():
                engine.interrupt()
                continue
            for sign in signs_in(line, known):
                try:
                    handle = await engine.perform(id=sign)
                except CommandError as exc:
                    print(exc)
                    continue
                first = handle.estimates[0]
                when = f"at {first.start:.2f} s, {first.duration:.2f} s"
                print(f"{sign}: request {handle.request_id}, {when}")
                last = handle
        if last is not None:
            await last.ended
        printer.cancel()


if __name__ == "__main__":
    asyncio.run(main(sys.argv[1:] or [str(HERE / "thanks.qsl")]))
