"""A real performance for the visualizer's tests: the paper's phrase, simulated once."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from reactive_gest.motion import Motion, read_motion

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def thanks(tmp_path_factory: pytest.TempPathFactory) -> Motion:
    """examples/thanks.qsl performed by the engine (`simulate`), as a motion file."""
    tmp = tmp_path_factory.mktemp("thanks")
    out = tmp / "thanks.npz"
    cmd = [sys.executable, "-m", "reactive_gest", "simulate", str(ROOT / "examples/thanks.qsl"),
           "-o", str(out)]  # fmt: skip
    subprocess.run(cmd, check=True, cwd=tmp, capture_output=True, timeout=120)
    return read_motion(out)
