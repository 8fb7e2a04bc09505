"""The Khronos glTF validator (npm's `gltf-validator`, which scripts/setup.sh installs in
.venv/node) run on a file."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
VALIDATOR = ROOT / ".venv/node/node_modules/gltf-validator"
SCRIPT = Path(__file__).with_name("validate_gltf.mjs")


def validate(path: Path) -> dict[str, Any]:
    """The validator's report: numErrors, numWarnings, numInfos, messages."""
    assert (VALIDATOR / "index.js").exists(), (
        f"no glTF validator at {VALIDATOR}: run scripts/setup.sh"
    )
    done = subprocess.run(
        ["node", str(SCRIPT), str(VALIDATOR), str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    report: dict[str, Any] = json.loads(done.stdout)
    return report
