"""Every socket that listens off loopback needs CURVE keys: every bind of every command."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
from live_helpers import command, running

from reactive_gest.modules.service import free_port
from reactive_gest.runtime.security import PublicBindError, check_bind, is_loopback


@pytest.mark.parametrize(
    "args",
    [
        ["serve", "--bind", "tcp://0.0.0.0:0"],
        ["serve", "--bind", "tcp://[::]:0"],
        ["broker", "--bind", "tcp://0.0.0.0:0"],
        ["broker", "--bind", "tcp://127.0.0.1:0,tcp://0.0.0.0:0"],
        ["broker", "--bind", "tcp://0.0.0.0:0,tcp://127.0.0.1:0"],
        ["run", "gateway", "--broker", "tcp://127.0.0.1:5999", "--bind", "tcp://0.0.0.0:0"],
        ["run", "gateway", "--broker", "tcp://127.0.0.1:5999", "--bind", "tcp://*:0"],
    ],
)
def test_a_public_bind_without_keys_is_refused(tmp_path: Path, args: list[str]) -> None:
    done = subprocess.run(command(*args), cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert done.returncode == 2, done.stdout + done.stderr
    assert "--curve-keys" in done.stderr and "Traceback" not in done.stderr


def test_the_gateway_as_a_process_listens_on_loopback_without_keys(tmp_path: Path) -> None:
    gate = f"tcp://127.0.0.1:{free_port('127.0.0.1')}"
    with running("broker", "--bind", "tcp://127.0.0.1:0", cwd=tmp_path) as broker:
        base = broker.address("broker")
        with running("run", "gateway", "--broker", base, "--bind", gate, cwd=tmp_path):
            asked = subprocess.run(command("send", "--to", gate, "--status"), cwd=tmp_path,
                                   capture_output=True, text=True, timeout=60)  # fmt: skip
            assert asked.returncode == 0 and asked.stdout.startswith("t "), asked.stderr
        assert broker.stop() == 0


@pytest.mark.parametrize(
    ("endpoint", "private"),
    [
        ("tcp://127.0.0.1:1", True),
        ("tcp://127.9.9.9:1", True),
        ("tcp://[::1]:1", True),
        ("tcp://localhost:1", True),
        ("ipc:///tmp/x", True),
        ("inproc://x", True),
        ("tcp://0.0.0.0:1", False),
        ("tcp://*:1", False),
        ("tcp://[::]:1", False),
        ("tcp://eth0:1", False),
        ("tcp://example.org:1", False),
        ("tcp://10.0.0.1:1", False),
        ("udp://127.0.0.1:1", False),
        ("pgm://eth0;239.1.1.1:1", False),
    ],
)
def test_the_one_bind_check(endpoint: str, private: bool) -> None:
    assert is_loopback(endpoint) is private
    assert check_bind(endpoint, secured=True) == endpoint
    if private:
        assert check_bind(endpoint, secured=False) == endpoint
    else:
        with pytest.raises(PublicBindError, match="--curve-keys"):
            check_bind(endpoint, secured=False)


def test_the_broker_itself_refuses_a_public_bind_without_security() -> None:
    import zmq

    from reactive_gest.runtime.address import BrokerAddress
    from reactive_gest.runtime.broker import Broker

    ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
    try:
        with pytest.raises(PublicBindError):
            Broker(ctx, BrokerAddress.parse("tcp://127.0.0.1:0,tcp://0.0.0.0:0"))
    finally:
        ctx.term()


def _has_ipv6_loopback() -> bool:
    import socket

    try:
        with socket.socket(socket.AF_INET6) as s:
            s.bind(("::1", 0))
        return True
    except OSError:
        return False


@pytest.mark.skipif(not _has_ipv6_loopback(), reason="no IPv6 loopback on this machine")
def test_serve_listens_on_the_ipv6_loopback(tmp_path: Path) -> None:
    with running("serve", "--bind", "tcp://[::1]:0", cwd=tmp_path) as served:
        to = served.address("commands")
        assert to.startswith("tcp://[::1]:")
        served.expect("serving")
        asked = subprocess.run(command("send", "--to", to, "--status"), cwd=tmp_path,
                               capture_output=True, text=True, timeout=60)  # fmt: skip
        assert asked.returncode == 0 and asked.stdout.startswith("t "), asked.stderr
        assert served.stop() == 0


def test_serve_places_a_lexicon_byte_that_is_not_utf8(tmp_path: Path) -> None:
    bad = tmp_path / "bad.qsl"
    bad.write_bytes(b"begin gesture X\n  # caf\xe9\nend gesture\n")
    done = subprocess.run(command("serve", "--bind", "tcp://127.0.0.1:0", "--lexicon", str(bad)),
                          cwd=tmp_path, capture_output=True, text=True, timeout=60)  # fmt: skip
    assert done.returncode != 0 and "Traceback" not in done.stderr
    assert f"{bad}:2:8: error: the file is not UTF-8 text (byte 0xe9)" in done.stderr
