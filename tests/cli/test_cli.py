"""The command line as a user runs it: exit codes, messages, files left intact."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]
EXAMPLES = sorted(str(p) for p in (ROOT / "examples").glob("*.qsl"))


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "reactive_gest", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=60,
    )


def test_check_passes_on_the_examples() -> None:
    result = run("check", *EXAMPLES)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("ok: 6 files")


def test_check_prints_positioned_errors_with_source_caret_and_hint(tmp_path: Path) -> None:
    bad = tmp_path / "me.qsl"
    bad.write_text("begin seq-gestem\n  pointing(point(contact, chess))\nend seq-gestem\n")
    result = run("check", str(bad))
    assert result.returncode == 1
    lines = result.stderr.splitlines()
    assert lines[0] == f"{bad}:2:27: error: 'chess' is not a body location"
    assert lines[1].endswith("|   pointing(point(contact, chess))")
    assert lines[2].index("^~~~~") - lines[1].index("|") - 2 == len("  pointing(point(contact, ")
    assert lines[3] == "  hint: did you mean 'chest'?"
    assert "Traceback" not in result.stderr


def test_warnings_print_but_do_not_fail(tmp_path: Path) -> None:
    src = tmp_path / "w.qsl"
    src.write_text("begin seq-gestem\n  pointing(point(up-right))\nend seq-gestem\n")
    result = run("check", str(src))
    assert result.returncode == 0
    assert f"{src}:2:18: warning: direction 'up-right' is written out of order" in result.stderr


def test_lexicon_folder_provides_references(tmp_path: Path) -> None:
    phrase = tmp_path / "phrase.qsl"
    phrase.write_text("begin phrase Short\n  You right-arm\n  Me right-arm\nend phrase\n")
    assert run("check", str(phrase)).returncode == 1
    assert run("check", str(phrase), "--lexicon", str(ROOT / "examples")).returncode == 0


@pytest.mark.parametrize("content", [b"", b"\xff\xfe\x00garbage", b"begin gesture G\n"])
def test_broken_files_exit_1_without_traceback(tmp_path: Path, content: bytes) -> None:
    src = tmp_path / "broken.qsl"
    src.write_bytes(content)
    result = run("check", str(src))
    assert result.returncode == 1
    assert f"{src}:" in result.stderr and "Traceback" not in result.stderr


def test_missing_file_and_usage_errors(tmp_path: Path) -> None:
    missing = run("check", str(tmp_path / "nope.qsl"))
    assert missing.returncode == 1 and "cannot read the file" in missing.stderr
    no_lexicon = run("check", EXAMPLES[0], "--lexicon", str(tmp_path / "none"))
    assert no_lexicon.returncode == 1 and "no such lexicon folder" in no_lexicon.stderr
    assert run("check").returncode == 2
    assert run("frobnicate").returncode == 2


@pytest.mark.parametrize("command", ["check", "fmt", "parse"])
def test_help_everywhere(command: str) -> None:
    result = run(command, "--help")
    assert result.returncode == 0 and "usage: reactive-gest" in result.stdout


def test_fmt_check_and_write(tmp_path: Path) -> None:
    src = tmp_path / "messy.qsl"
    messy = "begin seq-gestem s   # keep me\n point(up-right) end seq-gestem\n"
    src.write_text(messy)
    assert run("fmt", "--check", str(src)).returncode == 1
    assert src.read_text() == messy
    assert run("fmt", "--write", str(src)).returncode == 0
    assert (
        src.read_text()
        == "begin seq-gestem s  # keep me\n  pointing(point(right-up))\nend seq-gestem\n"
    )
    assert run("fmt", "--check", str(src)).returncode == 0


def test_fmt_never_writes_a_file_with_errors(tmp_path: Path) -> None:
    src = tmp_path / "bad.qsl"
    src.write_text("begin seq-gestem\n pointing(point(chin))\nend seq-gestem\n")
    before = src.read_text()
    assert run("fmt", "--write", str(src)).returncode == 1
    assert src.read_text() == before


def test_parse_json_is_the_ast() -> None:
    result = run("parse", str(ROOT / "examples" / "crowd.qsl"), "--json")
    assert result.returncode == 0
    doc = json.loads(result.stdout)
    kinds = [d["node"] for d in doc["descriptions"]]
    assert kinds == ["seq_gestem", "elementary_gesture"]
    assert doc["descriptions"][1]["rules"][0] == {
        "node": "repeat",
        "count": 3,
        "ids": ["config-crowd"],
        "span": {"line": 13, "column": 3, "end_line": 13, "end_column": 25},
    }
