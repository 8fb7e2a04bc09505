"""An ipc path belongs to one process at a time, and is cleaned up when it leaves."""

from __future__ import annotations

import subprocess
from pathlib import Path

from live_helpers import command, running


def test_a_second_serve_at_the_same_ipc_path_is_refused_and_the_files_go_at_exit(
    tmp_path: Path,
) -> None:
    base = f"ipc://{tmp_path}/svc"
    with running("serve", "--bind", base, cwd=tmp_path) as first:
        first.expect("serving")
        second = subprocess.run(command("serve", "--bind", base), cwd=tmp_path,
                                capture_output=True, text=True, timeout=60)  # fmt: skip
        assert second.returncode != 0 and "in use by another process" in second.stderr
        assert "Traceback" not in second.stderr
        asked = subprocess.run(command("send", "--to", f"{base}.cmd", "--status"),
                               cwd=tmp_path, capture_output=True, text=True, timeout=60)  # fmt: skip
        assert asked.returncode == 0, asked.stderr  # the first still answers
        assert first.stop() == 0
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith("svc")) == []


def test_a_broker_leaves_no_socket_files(tmp_path: Path) -> None:
    with running("broker", "--bind", f"ipc://{tmp_path}/bus", cwd=tmp_path) as broker:
        broker.expect("streams")
        assert (tmp_path / "bus.in").exists()
        assert broker.stop() == 0
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith("bus")] == []
