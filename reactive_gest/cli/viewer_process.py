"""The viewer as a process of its own (`reactive-gest view`), as `play` starts it.

`play` waits for the viewer's ``viewing`` line (its window is open and it has subscribed)
before the engine's clock starts, so the window shows the performance from its first
tick, and passes the viewer's lines on, marked ``view:``, read by a thread so that a
viewer that prints a lot never blocks on a full pipe.
"""

from __future__ import annotations

import contextlib
import subprocess
import sys
import threading

#: How long a viewer may take to open its window (open3d's start is slow) before `play`
#: goes on without waiting for it.
READY_TIMEOUT = 30.0


class ViewerProcess:
    """``reactive-gest view ARGS`` running; ``ready`` once it follows the stream."""

    def __init__(self, args: list[str]) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "reactive_gest", "view", *args],
            stdout=subprocess.PIPE,
            text=True,
        )
        self.ready = threading.Event()
        self._reader = threading.Thread(target=self._relay, name="viewer-output", daemon=True)
        self._reader.start()

    def _relay(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            print(f"view: {line.rstrip()}", flush=True)
            if line.startswith("viewing"):
                self.ready.set()
        self.ready.set()  # it ended: nothing to wait for

    def wait_ready(self, timeout: float = READY_TIMEOUT) -> bool:
        return self.ready.wait(timeout)

    def stop(self, timeout: float = 5.0) -> int:
        """SIGTERM (the viewer closes its window and says what it drew), then its exit code."""
        if self.proc.poll() is None:
            self.proc.terminate()
        try:
            code = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            code = self.proc.wait()
        self._reader.join(timeout=timeout)
        if self.proc.stdout is not None:
            with contextlib.suppress(OSError):
                self.proc.stdout.close()
        return code
