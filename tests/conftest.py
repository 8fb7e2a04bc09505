"""Shared fixtures: the repository's paths."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

# `python -m pytest` puts the repository root first on sys.path, where the folder
# reactive_gest/ would shadow the installed package and hide the subpackages that live
# at the top level (modules/, protocols/, visualizer/): import the installed one.
# Subprocesses started by tests (`python -m reactive_gest ...`) likewise.
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != ROOT]
os.environ["PYTHONSAFEPATH"] = "1"
EXAMPLES = ROOT / "examples"


@pytest.fixture
def examples_dir() -> Path:
    return EXAMPLES
