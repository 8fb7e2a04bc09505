"""`serve --web` as a client sees it, with a real WebSocket client (aiohttp) against the
real process: the page and its files, the pose stream, commands answered as the command
socket answers them, captions, dropped motion files, and what a stranger may not do."""

from __future__ import annotations

import asyncio
import io
import json
from itertools import pairwise
from pathlib import Path
from typing import Any

import aiohttp
import msgspec.msgpack as msgpack
import numpy as np
import pytest
import zmq
from live_helpers import THANKS, served

from reactive_gest.avatar import load_avatar
from reactive_gest.visualizer.rig import Rig

#: A sign of the paper, written here, with a name the caption shows.
SIGN = """begin seq-gestem Hello_there right-arm
  pointing(point(right-forward-up, distal))
  pointing(point(left-forward-up, medial))
end seq-gestem
"""
TYPO = "begin seq-gestem Bad right-arm\n  pointin(point(forward, distal))\nend seq-gestem\n"


def web_address(proc: Any) -> str:
    line = proc.expect("web ")
    assert line.startswith("web http://127.0.0.1:") and line.endswith("/")
    return line.split()[1]


async def _session(url: str, body: Any) -> Any:
    async with aiohttp.ClientSession(connector=aiohttp.TCPConnector(limit=0)) as http:
        return await body(http, url)


def run(url: str, body: Any) -> Any:
    return asyncio.run(asyncio.wait_for(_session(url, body), 60))


async def _hello(ws: aiohttp.ClientWebSocketResponse) -> dict[str, Any]:
    msg = await ws.receive(timeout=10)
    assert msg.type == aiohttp.WSMsgType.TEXT
    hello: dict[str, Any] = json.loads(msg.data)
    assert hello["type"] == "hello"
    return hello


async def _until(ws: aiohttp.ClientWebSocketResponse, kind: str, timeout: float = 20) -> Any:
    """The next text message of ``kind`` (poses and other texts skipped)."""
    loop = asyncio.get_running_loop()
    deadline = loop.time() + timeout
    while loop.time() < deadline:
        msg = await ws.receive(timeout=deadline - loop.time())
        if msg.type == aiohttp.WSMsgType.TEXT:
            data = json.loads(msg.data)
            if data["type"] == kind:
                return data
    raise AssertionError(f"no {kind!r} message")


def test_the_page_and_its_files_are_served_and_poses_stream(tmp_path: Path) -> None:
    rig = Rig(load_avatar())
    with served(tmp_path, "--web", "127.0.0.1:0") as (proc, _, _):
        url = web_address(proc)

        async def body(http: aiohttp.ClientSession, url: str) -> None:
            async with http.get(url) as r:
                assert r.status == 200 and "three" in await r.text()
            async with http.get(url + "three/build/three.module.js") as r:
                assert r.status == 200
            async with http.get(url + "character.glb") as r:
                assert r.status == 200 and (await r.read())[:4] == b"glTF"
            async with http.ws_connect(url + "ws") as ws:
                hello = await _hello(ws)
                assert hello["width"] == rig.stream_width
                assert [(c["node"] - 1, c["path"]) for c in hello["stream"]] == [
                    (c.node, c.path) for c in rig.channels
                ]
                seqs, values = [], []
                while len(seqs) < 30:
                    msg = await ws.receive(timeout=10)
                    if msg.type == aiohttp.WSMsgType.BINARY:
                        head = np.frombuffer(msg.data, np.float64, 3)
                        seqs.append(head[0])
                        values.append(np.frombuffer(msg.data, np.float32, offset=24))
                assert all(len(v) == rig.stream_width for v in values)
                assert all(b > a for a, b in pairwise(seqs))
                # at most 60 poses a second to a page: every other tick at 100 Hz
                assert hello["rate"] == 50.0
                assert all((b - a) % 2 == 0 for a, b in pairwise(seqs))
                rest = rig.stream(rig.avatar.rest_q[None])[0]
                assert np.abs(values[-1] - rest).max() < 1e-3  # at rest, as the avatar is

        run(url, body)


def test_a_page_performs_and_gets_the_command_sockets_replies(tmp_path: Path) -> None:
    with served(tmp_path, "--web", "127.0.0.1:0") as (proc, to, _):
        url = web_address(proc)

        async def body(http: aiohttp.ClientSession, url: str) -> dict[str, Any]:
            async with http.ws_connect(url + "ws") as ws:
                await _hello(ws)
                await ws.send_str(json.dumps({"type": "perform", "qsl": SIGN, "mode": "now"}))
                reply = (await _until(ws, "reply"))["reply"]
                assert reply["type"] == "accepted", reply
                caption = await _until(ws, "caption")
                assert caption["text"] == "Hello_there"
                await ws.send_str(json.dumps({"type": "perform", "qsl": TYPO, "ref": "t"}))
                typo = (await _until(ws, "reply"))["reply"]
                await ws.send_str("{not json")
                garbled = (await _until(ws, "reply"))["reply"]
                assert garbled["type"] == "error" and garbled["reason"] == "protocol"
                await ws.send_str(json.dumps({"type": "perform", "qsl": SIGN, "v": 99}))
                version = (await _until(ws, "reply"))["reply"]
                assert version["reason"] == "protocol" and "version" in str(version)
                return dict(typo)

        typo = run(url, body)
        ctx = zmq.Context()
        try:
            dealer = ctx.socket(zmq.DEALER)
            dealer.connect(to)
            dealer.send(msgpack.encode({"v": 1, "type": "perform", "qsl": TYPO, "ref": "t"}))
            assert dealer.poll(20_000)
            same = msgpack.decode(dealer.recv())
            dealer.close(0)
        finally:
            ctx.term()
        assert typo == same  # one decoding, one checker, one reply
        assert typo["type"] == "error" and typo["reason"] == "qsl"
        (first, *_) = typo["diagnostics"]
        assert (first["line"], first["column"]) == (2, 3)


def test_a_dropped_motion_file_comes_back_as_a_glb_or_a_clear_error(
    tmp_path: Path, thanks_motion: Path
) -> None:
    with served(tmp_path, "--web", "127.0.0.1:0") as (proc, _, _):
        url = web_address(proc)

        async def body(http: aiohttp.ClientSession, url: str) -> None:
            async with http.post(url + "motion", data=io.BytesIO(thanks_motion.read_bytes())) as r:
                assert r.status == 200 and (await r.read())[:4] == b"glTF"
            async with http.post(url + "motion", data=b"PK\x03\x04 nothing") as r:
                assert r.status == 400
                text = await r.text()
                assert "dropped file" in text and "Traceback" not in text
            async with http.post(url + "motion", data=io.BytesIO(b"x" * (65 << 20))) as r:
                assert r.status == 413

        run(url, body)


def test_strangers_are_refused(tmp_path: Path) -> None:
    with served(tmp_path, "--web", "127.0.0.1:0") as (proc, _, _):
        url = web_address(proc)

        async def body(http: aiohttp.ClientSession, url: str) -> None:
            async with http.get(url, headers={"Host": "attacker.example:80"}) as r:
                assert r.status == 421  # a rebound DNS name reaches nothing
            with pytest.raises(aiohttp.WSServerHandshakeError) as refused:
                await http.ws_connect(url + "ws", origin="http://attacker.example")
            assert refused.value.status == 403
            async with http.get(url + "../../../etc/passwd") as r:
                assert r.status == 404
            async with http.get(url + "%2e%2e/%2e%2e/pyproject.toml") as r:
                assert r.status == 404
            async with http.ws_connect(url + "ws", max_msg_size=0) as ws:
                await _hello(ws)
                await ws.send_str("[" * 100_000 + "]" * 100_000)
                deep = (await _until(ws, "reply"))["reply"]
                assert deep["reason"] == "protocol"
                try:  # past the command socket's bound: the connection is cut
                    await ws.send_str(json.dumps({"type": "perform", "qsl": "x" * (5 << 20)}))
                    kind = aiohttp.WSMsgType.BINARY
                    while kind in (aiohttp.WSMsgType.BINARY, aiohttp.WSMsgType.TEXT):
                        kind = (await ws.receive(timeout=10)).type  # poses sent before it
                except ConnectionError:
                    kind = aiohttp.WSMsgType.CLOSED
                assert kind in (aiohttp.WSMsgType.CLOSE, aiohttp.WSMsgType.CLOSED)
            async with http.ws_connect(url + "ws") as ws:  # the service is still up
                await _hello(ws)
                await ws.send_str(json.dumps({"type": "status"}))
                assert (await _until(ws, "reply"))["reply"]["type"] == "status-reply"

        run(url, body)


@pytest.fixture(scope="module")
def thanks_motion(tmp_path_factory: pytest.TempPathFactory) -> Path:
    import subprocess

    from live_helpers import command

    out = tmp_path_factory.mktemp("motion") / "thanks.npz"
    subprocess.run(command("simulate", str(THANKS), "-o", str(out)), check=True,
                   capture_output=True, timeout=120)  # fmt: skip
    return out


def test_off_loopback_every_request_needs_the_pages_token(tmp_path: Path) -> None:
    with served(tmp_path, "--web", "0.0.0.0:0") as (proc, _, _):
        line = proc.expect("web ")
        assert "?token=" in line
        page = line.split()[1]
        bare = page.split("?")[0].replace("0.0.0.0", "127.0.0.1")
        token = page.split("?token=")[1]

        async def body(http: aiohttp.ClientSession, url: str) -> None:
            async with http.get(bare) as r:
                assert r.status == 403
            async with http.get(bare + "character.glb", params={"token": "guess"}) as r:
                assert r.status == 403
            with pytest.raises(aiohttp.WSServerHandshakeError):
                await http.ws_connect(bare + "ws")
            async with http.get(bare, params={"token": token}) as r:
                assert r.status == 200
            async with http.ws_connect(bare + "ws", params={"token": token}) as ws:
                await _hello(ws)

        run(bare, body)


def test_more_viewers_than_the_bound_are_refused_and_the_rest_keep_streaming(
    tmp_path: Path,
) -> None:
    from reactive_gest.modules.web import MAX_VIEWERS

    with served(tmp_path, "--web", "127.0.0.1:0") as (proc, _, _):
        url = web_address(proc)

        async def body(http: aiohttp.ClientSession, url: str) -> None:
            sockets = [await http.ws_connect(url + "ws") for _ in range(MAX_VIEWERS)]
            with pytest.raises(aiohttp.WSServerHandshakeError) as refused:
                await http.ws_connect(url + "ws")
            assert refused.value.status == 503
            last = sockets[-1]
            await _hello(last)
            msg = await last.receive(timeout=10)
            assert msg.type == aiohttp.WSMsgType.BINARY
            for ws in sockets:
                await ws.close()

        run(url, body)


def test_play_serves_the_page_too(tmp_path: Path) -> None:
    from live_helpers import running

    with running("play", str(THANKS), "--play", "You", "--no-view", "--web", "127.0.0.1:0",
                 cwd=tmp_path) as proc:  # fmt: skip
        url = web_address(proc)

        async def body(http: aiohttp.ClientSession, url: str) -> None:
            async with http.get(url) as r:
                assert r.status == 200

        run(url, body)
        assert proc.proc.wait(timeout=60) == 0
