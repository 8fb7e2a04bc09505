"""The SiGML reader: positions kept, hostile files refused at their place, never a crash."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from reactive_gest.sigml.reader import MAX_DEPTH, parse_sigml, read_sigml

SIGN = b"""<?xml version="1.0" encoding="UTF-8"?>
<sigml>
  <hamgestural_sign gloss="TWEE">
    <sign_manual>
      <handconfig handshape="finger23spread"/>
    </sign_manual>
  </hamgestural_sign>
  <hamgestural_sign gloss="DRIE">
    <sign_manual/>
  </hamgestural_sign>
</sigml>
"""


def test_signs_and_elements_keep_their_line_and_column() -> None:
    read = parse_sigml(SIGN, "t.sigml")
    assert read.document is not None and not read.diagnostics
    first, second = read.document.signs
    assert (first.gloss, second.gloss) == ("TWEE", "DRIE")
    assert first.manual is not None
    config = first.manual.children[0]
    assert config.tag == "handconfig" and config.get("handshape") == "finger23spread"
    assert (config.span.start.line, config.span.start.column) == (5, 7)
    assert (second.element.span.start.line, second.element.span.start.column) == (8, 3)


HOSTILE = {
    "entity bomb": (
        b'<?xml version="1.0"?><!DOCTYPE s [<!ENTITY a "aaaa"><!ENTITY b "&a;&a;&a;">]>'
        b"<sigml>&b;</sigml>",
        "refused: a document type declaration",
    ),
    "external entity": (
        b'<!DOCTYPE s [<!ENTITY x SYSTEM "http://example.com/x">]><sigml>&x;</sigml>',
        "refused",
    ),
    "external DTD": (b'<!DOCTYPE sigml SYSTEM "http://example.com/s.dtd"><sigml/>', "refused"),
    "truncated": (b'<sigml><hamgestural_sign gloss="A">', "not well-formed XML"),
    "not XML": (b"\x00\x01binary", "not well-formed XML"),
    "empty": (b"", "not well-formed XML"),
    "deep": (
        b"<sigml>" + b"<a>" * (MAX_DEPTH + 5) + b"</a>" * (MAX_DEPTH + 5) + b"</sigml>",
        f"nest more than {MAX_DEPTH}",
    ),
    "other root": (b"<html><body/></html>", "is not SiGML"),
    "unknown encoding": (b'<?xml version="1.0" encoding="x-none"?><sigml/>', "cannot read"),
}


@pytest.mark.parametrize("name", sorted(HOSTILE))
def test_a_hostile_or_broken_file_is_one_positioned_error(name: str) -> None:
    data, expected = HOSTILE[name]
    read = parse_sigml(data, "bad.sigml")
    assert read.document is None
    (diagnostic,) = read.diagnostics
    assert diagnostic.is_error and expected in diagnostic.message
    assert diagnostic.span.source == "bad.sigml" and diagnostic.span.start.line >= 1


def test_a_truncated_file_is_reported_where_it_stops() -> None:
    read = parse_sigml(b"<sigml>\n  <hamgestural_sign gloss='A'>\n    <sign_manual", "t.sigml")
    (diagnostic,) = read.diagnostics
    assert diagnostic.span.start.line == 3


def test_hamnosys_text_signs_are_named_and_the_others_read() -> None:
    data = b'<sigml><hns_sign gloss="X"/><hamgestural_sign gloss="Y"><sign_manual/></hamgestural_sign></sigml>'
    read = parse_sigml(data, "t.sigml")
    assert read.document is not None
    assert [s.gloss for s in read.document.signs] == ["Y"]
    assert "HamNoSys notation is not read" in read.document.diagnostics[0].message


def test_check_answers_every_bad_file_with_an_error_and_no_traceback(tmp_path: Path) -> None:
    paths = []
    for i, (data, _) in enumerate(HOSTILE.values()):
        path = tmp_path / f"bad{i}.sigml"
        path.write_bytes(data)
        paths.append(str(path))
    (tmp_path / "huge.sigml").write_bytes(b"<sigml>" + b" " * (3 * 1024 * 1024) + b"</sigml>")
    paths.append(str(tmp_path / "huge.sigml"))
    proc = subprocess.run(
        [sys.executable, "-m", "reactive_gest", "check", *paths],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr
    for path in paths:
        assert f"{path}:" in proc.stderr


def test_a_missing_file_is_an_error_not_a_crash(tmp_path: Path) -> None:
    read = read_sigml(tmp_path / "none.sigml")
    assert read.document is None and "cannot read" in read.diagnostics[0].message
