"""BML over the wire: a `serve` process realizes blocks that `send --bml` sends from
another process, and the feedback comes back on the event stream, in order."""

from __future__ import annotations

import re
import signal
import subprocess
from pathlib import Path

from live_helpers import command, served

BLOCK = """<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="greet" characterId="Ada">
  <speech id="s"><text>Hello <sync id="m"/>there, friend.</text></speech>
  <gesture id="g" lexeme="BEAT" stroke="s:m"/>
  <gaze id="look" target="listener"/>
</bml>"""


SYNC = re.compile(r'id="greet:(\w+):(\w+)" time="([\d.]+)"')


def send(cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        command("send", *args), cwd=cwd, capture_output=True, text=True, timeout=120
    )


def test_a_block_sent_from_another_process_is_performed_with_its_feedback(tmp_path: Path) -> None:
    block = tmp_path / "greet.bml"
    block.write_text(BLOCK)
    with served(tmp_path) as (proc, to, _):
        done = send(tmp_path, "--to", to, "--bml", str(block), "--wait")
        assert done.returncode == 0, done.stderr
        lines = done.stdout.splitlines()
        assert lines[0].startswith("accepted: request")
        said = [line.split(" feedback ", 1)[1] for line in lines if " feedback " in line]
        kinds = [re.match(r"<(\w+)", x).group(1) for x in said]  # type: ignore[union-attr]
        assert kinds[0] == "warningFeedback" and 'type="BEHAVIOR_TYPE_NOT_SUPPORTED"' in said[0]
        assert kinds[1] == "predictionFeedback"
        assert 'id="greet:start"' in said[2] and 'id="greet:end"' in said[-1]
        points = [SYNC.search(x).groups() for x in said if x.startswith("<syncPoint")]  # type: ignore[union-attr]
        gesture = [p for b, p, _ in points if b == "g"]
        assert gesture == ["start", "ready", "strokeStart", "stroke", "strokeEnd", "relax", "end"]
        assert [p for b, p, _ in points if b == "s"] == ["start", "m", "end"]
        times = {f"{b}:{p}": float(t) for b, p, t in points}
        assert abs(times["g:stroke"] - times["s:m"]) <= 0.02
        bad = tmp_path / "bad.bml"
        bad.write_text("<bml id='x'><gesture id='g'></bml>")
        refused = send(tmp_path, "--to", to, "--bml", str(bad))
        assert refused.returncode == 1 and "PARSING_FAILURE" in refused.stdout
        assert proc.stop(signal.SIGTERM) == 0
