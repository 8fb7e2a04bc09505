"""The 58 blocks of a public BML parser's test suite (parser_tests/, MIT): each is either
scheduled as its comment says, or refused with the right warning; none raises.

The comments' "Required timing" lines are read as claims (``h2:start = 6``,
``g1:start = welkom:deicticheart1 = transleft:end-1 = 1``, ``speech1:start < 10``) and
checked against the schedule, the behaviours this realizer only times included.
"""

from __future__ import annotations

import re

import pytest
from bml_helpers import PARSER_TESTS, realizer

from reactive_gest.bml.reader import canonical_sync, parse_bml
from reactive_gest.bml.realize import Realized

FILES = sorted(PARSER_TESTS.glob("*.xml"))

#: Files whose claims cannot all hold, and the warning that says why.
REFUSED: dict[str, tuple[str, str]] = {
    # not well-formed XML: the block is dropped
    "testinvalidxml.xml": ("PARSING_FAILURE", ""),
    # an attribute with a prefix no namespace declares is not well-formed XML either
    "testnod_unknownattributes.xml": ("PARSING_FAILURE", ""),
    # an end before the start
    "testnod_invalidtime.xml": ("IMPOSSIBLE_TO_SCHEDULE", "bml1:nod1"),
    "testspeech_invalidtime.xml": ("IMPOSSIBLE_TO_SCHEDULE", "bml1:speech1"),
    # a BEAT's preparation is longer than one second
    "testbeatreadytimed.xml": ("IMPOSSIBLE_TO_SCHEDULE", "bml1:beat1"),
    # a BEAT, preparation to retraction, in two seconds
    "testspeechgestures.xml": ("IMPOSSIBLE_TO_SCHEDULE", "bml1:transleft"),
    # a speech that would start before the block to end at 0.1 s, or say its first word
    # 10 s after its start
    "testspeech_endtimed2.xml": ("IMPOSSIBLE_TO_SCHEDULE", "bml1:speech1"),
    "testspeech_invalidtimesync.xml": ("IMPOSSIBLE_TO_SCHEDULE", "bml1:speech1"),
    "testspeech_invalidtimesync2.xml": ("IMPOSSIBLE_TO_SCHEDULE", "bml1:speech1"),
    # a BEAT of one second, start to end
    "testoffset.xml": ("IMPOSSIBLE_TO_SCHEDULE", "bml1:g2"),
    "testoffset2.xml": ("IMPOSSIBLE_TO_SCHEDULE", "bml1:g2"),
    "testoffset3.xml": ("IMPOSSIBLE_TO_SCHEDULE", "bml1:g2"),
    # references to what does not exist
    "testspeech_unknownbehavior.xml": ("NO_SUCH_TARGET", "bml1:welkom"),
    "testspeech_unknownsync.xml": ("NO_SUCH_TARGET", "bml1:nod1"),
    # a sync point that is not a name: parsed as not a time
    "testinvalidxml2.xml": ("PARSING_FAILURE", "bml1:speech1"),
    # a BEAT, preparation to retraction, in two seconds
    "testspeech_syncatstartandtobeat.xml": ("IMPOSSIBLE_TO_SCHEDULE", "bml1:g1"),
}

#: Claims of the comments that are not about these blocks (the comment is not the
#: file's, or gives the times of another realizer's head nods), and why.
NOT_THIS_BLOCK: dict[str, str] = {
    "beat1:end = 5": "the block says end=7",
    "nod1:end = 3": "a nod of two seconds: this realizer does not perform nods",
    "nod1:start = 2": "the block says start=0",
    "nod1:end = 0": "the block says end=2",
    "h2:end   = h1:end > h1:start": "h2:start is what the block sets",
    "h2:end   = 6": "h2:start is what the block sets",
    "gaze1:ready = speech1:ready": "a speech has no ready: the block sets speech1:start",
}

_TERM = re.compile(r"^(?:(?P<b>\w+):(?P<s>[^\W\d]\w*(?:-[^\W\d]\w*)*))?(?P<o>[+-]?\d+(?:\.\d+)?)?$")


def claims(path) -> list[str]:
    text = path.read_text()
    found = re.search(r"(?:Required|Expected) timing:\s*\n(.*?)\n\s*\n", text, re.S)
    if found is None:
        return []
    out = []
    for line in found.group(1).splitlines():
        line = line.split(",")[0].strip().rstrip(";")
        if re.search(r"[=<>]", line) and "Error" not in line:
            out.append(line)
    return out


def value(term: str, times: dict[str, dict[str, float]]) -> float:
    term = term.replace(" ", "")
    m = _TERM.match(term)
    assert m is not None, term
    offset = float(m["o"] or 0)
    if m["b"] is None:
        return offset
    points = times[m["b"]]
    sync = m["s"] if m["s"] in points else canonical_sync(m["s"])
    assert sync in points, f"{term}: no such sync point in {sorted(points)}"
    return points[sync] + offset


def check(claim: str, times: dict[str, dict[str, float]]) -> bool:
    parts = re.split(r"\s*([=<>])\s*", claim)
    values = [value(t, times) for t in parts[::2]]
    for a, op, b in zip(values, parts[1::2], values[1:], strict=False):
        ok = abs(a - b) < 1e-3 if op == "=" else (a < b if op == "<" else a > b)
        if not ok:
            return False
    return True


def realized(path) -> tuple[Realized | None, list]:
    read = parse_bml(path.read_bytes(), path.name)
    if read.block is None:
        return None, list(read.warnings)
    done = realizer().realize(read.block)
    return done, done.warnings


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_scheduled_as_the_comment_says_or_refused_with_the_right_warning(path) -> None:
    done, warnings = realized(path)
    refused = REFUSED.get(path.name)
    if refused is not None:
        kind, about = refused
        if kind:
            assert any(w.type == kind and w.id.startswith(about) for w in warnings), warnings
        return
    assert done is not None, warnings
    assert not [w for w in warnings if w.type in ("IMPOSSIBLE_TO_SCHEDULE", "PARSING_FAILURE")]
    for claim in claims(path):
        # a comment may name a behaviour the block calls otherwise ("nod" for nod1)
        if claim in NOT_THIS_BLOCK or _unknown(claim, done):
            continue
        assert check(claim, done.scheduled), f"{claim}: {done.scheduled}"


def _unknown(claim: str, done: Realized) -> bool:
    return any(
        m["b"] is not None and m["b"] not in done.scheduled
        for t in re.split(r"\s*[=<>]\s*", claim)
        if (m := _TERM.match(t.replace(" ", ""))) is not None
    )


def test_every_file_has_a_verdict() -> None:
    assert len(FILES) == 58
    checked = [p for p in FILES if p.name not in REFUSED and claims(p)]
    assert len(checked) >= 30  # the claims are read, not skipped
