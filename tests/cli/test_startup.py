"""The language tools start without the engine: `check`, `fmt` and `parse` import neither
ZeroMQ nor the avatar, the service or the renderer (only the subcommand named is loaded),
and `--version` says which version runs."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "thanks.qsl"

PROBE = """
import sys
from reactive_gest.cli import main
code = main(sys.argv[1:])
heavy = sorted(m for m in sys.modules if m.split(".")[0] in ("zmq", "open3d")
               or m.startswith(("reactive_gest.avatar", "reactive_gest.modules",
                                "reactive_gest.control")))
print("HEAVY", heavy, file=sys.stderr)
sys.exit(code)
"""


@pytest.mark.parametrize(
    "args", [["check", str(EXAMPLE)], ["fmt", "--check", str(EXAMPLE)], ["parse", str(EXAMPLE)]]
)
def test_a_language_tool_loads_nothing_of_the_engine(args: list[str]) -> None:
    done = subprocess.run(
        [sys.executable, "-c", PROBE, *args], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert "HEAVY []" in done.stderr, done.stderr


def test_version_is_printed() -> None:
    done = subprocess.run(
        [str(Path(sys.executable).with_name("reactive-gest")), "--version"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0
    assert done.stdout.startswith("reactive-gest ") and done.stdout.split()[1][0].isdigit()
