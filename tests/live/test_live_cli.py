"""`serve`, `send`, `keys` and `play` as a user runs them, as real processes."""

from __future__ import annotations

import signal
import subprocess
from pathlib import Path

import msgspec.msgpack as msgpack
import pytest
import zmq
from live_helpers import THANKS, command, running, served


def send(cwd: Path, *args: str, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        command("send", *args), cwd=cwd, capture_output=True, text=True, timeout=timeout
    )


def test_send_wait_prints_the_reply_then_the_events_until_the_request_ends(tmp_path: Path) -> None:
    with served(tmp_path) as (proc, to, _):
        done = send(tmp_path, "--to", to, "--id", "You", "--wait")
        assert done.returncode == 0, done.stderr
        lines = done.stdout.splitlines()
        assert lines[0] == "accepted: request 1"
        assert any("#1 started You" in line for line in lines)
        assert "#1 ended You" in lines[-1]
        status = send(tmp_path, "--to", to, "--status")
        assert "playing -" in status.stdout
        assert proc.stop(signal.SIGTERM) == 0
        assert proc.expect("stopped")


def test_send_prints_qsl_errors_as_check_does_and_exits_1(tmp_path: Path) -> None:
    bad = tmp_path / "bad.qsl"
    bad.write_text(THANKS.read_text().replace("(fist, f-spread(index))", "(fsit)", 1))
    with served(tmp_path) as (proc, to, _):
        done = send(tmp_path, "--to", to, str(bad))
        assert done.returncode == 1
        assert f"{bad}:" not in done.stdout  # the text is sent, not the path
        assert "<perform>:" in done.stdout and "^" in done.stdout and "did you mean" in done.stdout
        assert proc.stop(signal.SIGINT) == 0


def test_serve_refuses_a_public_address_without_curve_keys(tmp_path: Path) -> None:
    done = subprocess.run(
        command("serve", "--bind", "tcp://0.0.0.0:0"), cwd=tmp_path, capture_output=True,
        text=True, timeout=60,
    )  # fmt: skip
    assert done.returncode == 2
    assert "--curve-keys" in done.stderr and "Traceback" not in done.stderr


def test_with_curve_keys_a_client_without_the_key_gets_nothing(tmp_path: Path) -> None:
    keys = tmp_path / "keys"
    made = subprocess.run(command("keys", str(keys)), cwd=tmp_path, capture_output=True, text=True)
    assert made.returncode == 0 and (keys / "authorized" / "client.key").exists()
    with served(tmp_path, "--curve-keys", str(keys)) as (proc, to, _):
        ok = send(tmp_path, "--to", to, "--status", "--curve-keys", str(keys))
        assert ok.returncode == 0 and ok.stdout.startswith("t "), ok.stderr
        ctx = zmq.Context()
        plain = ctx.socket(zmq.DEALER)
        plain.linger = 0
        plain.connect(to)
        plain.send(msgpack.encode({"v": 1, "type": "status"}))
        assert not plain.poll(1500)
        stranger = ctx.socket(zmq.DEALER)
        stranger.linger = 0
        public, secret = zmq.curve_keypair()
        stranger.curve_publickey, stranger.curve_secretkey = public, secret
        stranger.curve_serverkey = (keys / "server.key").read_text().split('"')[1].encode()
        stranger.connect(to)
        stranger.send(msgpack.encode({"v": 1, "type": "status"}))
        assert not stranger.poll(1500)
        plain.close()
        stranger.close()
        ctx.term()
        assert proc.stop() == 0


def test_keys_refuses_to_overwrite_existing_keys(tmp_path: Path) -> None:
    for expected in (0, 1):
        made = subprocess.run(
            command("keys", str(tmp_path / "k")), cwd=tmp_path, capture_output=True, text=True
        )
        assert made.returncode == expected
    assert "exist already" in made.stderr


def test_play_performs_the_file_and_stops_back_at_rest(tmp_path: Path) -> None:
    sign = tmp_path / "you.qsl"
    sign.write_text(THANKS.read_text() + "\nbegin phrase Short\n  You\nend phrase\n")
    with running("play", str(sign), cwd=tmp_path, env={"DISPLAY": ""}) as p:
        assert p.proc.wait(timeout=60) == 0
        lines = p.drain()
    assert "accepted: request 1" in lines
    assert "playing without" in "\n".join(lines)
    ended = next(i for i, line in enumerate(lines) if "#1 ended Short" in line)
    assert " rest " in lines[-1] and ended < len(lines) - 1


@pytest.mark.parametrize(
    "args", [["--rate", "0"], ["--bind", "udp://x"], ["--bind", "tcp://127.0.0.1:70000"]]
)
def test_serve_usage_errors_exit_2_without_traceback(tmp_path: Path, args: list[str]) -> None:
    done = subprocess.run(
        command("serve", *args), cwd=tmp_path, capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 2 and "error:" in done.stderr and "Traceback" not in done.stderr
