"""The web viewer's server: a page, the character as glTF, and a WebSocket, on the engine's
event loop (aiohttp), beside the command socket.

``GET /`` is the page (`visualizer/web/`, three.js vendored with it), ``GET
/character.glb`` the signer at rest (`visualizer/gltf.character_gltf`), ``POST /motion``
a motion file turned into a .glb for the page to play, ``GET /ws`` the WebSocket:

- to the page: a ``hello`` (the streamed channels, the poses' rate, the caption), each
  pose (at most `MAX_POSE_RATE` a second) as one binary message (float64 ``seq``, ``t``
  (s, engine time), ``sent`` (ms, wall clock, when it left), then float32 values, channel
  after channel: `Rig.stream`), a
  ``caption`` when the signs running change, and the ``reply`` to each of its commands;
- from the page: commands as JSON maps with the fields of the command socket's msgpack
  maps (protocols/PROTOCOL.md), turned into msgpack and answered by the gateway exactly
  as that socket's are: the same decoding, limits, budget and replies.

Each viewer has a one-slot mailbox of the newest pose: a slow page skips poses, never
holds the engine up. Loopback only unless told otherwise; off loopback, every request
needs the ``token`` printed in the page's address. A WebSocket is accepted only from the
page's own origin (or from a client that sends none, as non-browser clients do), and only
for a Host the server answers to (no DNS rebinding).
"""

from __future__ import annotations

import asyncio
import contextlib
import itertools
import json
import math
import secrets
import tempfile
import time
from pathlib import Path
from typing import Any

import msgspec
import numpy as np
from aiohttp import WSMsgType, web

from .. import visualizer
from ..avatar import Avatar
from ..motion import MotionFileError, read_motion
from ..protocols import codec, topics
from ..protocols.messages import Diagnostic, ErrorReply, Event, PoseBlock, PoseFrame, Reply
from ..runtime.address import AddressError
from ..runtime.clock import Tick
from ..runtime.module import Module
from ..runtime.security import is_loopback_host
from ..visualizer.gltf import GltfTooLarge, character_gltf, glb_bytes, motion_gltf
from ..visualizer.live_caption import LiveCaption
from ..visualizer.rig import Rig
from .gateway import GatewayModule

#: the page's files (package data of the visualizer)
PAGE = Path(visualizer.__file__).resolve().parent / "web"
#: Viewers connected at once; more are refused (503).
MAX_VIEWERS = 100
#: A motion file posted to be played: at most this many bytes.
MAX_UPLOAD = 64 << 20
#: Text messages waiting for one viewer; a viewer that lets more pile up is cut off.
MAX_QUEUED = 256
#: Commands of one viewer being answered at once; more get `busy`.
MAX_IN_FLIGHT = 8
#: Poses a second sent to pages at most (every k-th tick: at 100 Hz, every other one). A
#: browser draws at most at its display's rate, commonly 60 Hz, interpolating between
#: poses; more would only cost the engine and the pages.
MAX_POSE_RATE = 60.0
_TYPES = {
    ".html": "text/html",
    ".js": "text/javascript",
    ".css": "text/css",
}


def parse_web_bind(text: str) -> tuple[str, int]:
    """``HOST:PORT`` (``[v6]:PORT``) to its parts; port 0 takes a free one."""
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or int(port) > 65535:
        raise AddressError(f"web address {text!r} is not HOST:PORT (port 0 takes a free one)")
    return host.strip("[]"), int(port)


class _Viewer:
    """One connected page: the newest pose waiting for it, and its text messages."""

    def __init__(self, ws: web.WebSocketResponse) -> None:
        self.ws = ws
        self.pose: bytes | None = None
        self.texts: list[str] = []
        self.ready = asyncio.Event()
        self.in_flight = 0

    def offer_pose(self, frame: bytes) -> None:
        self.pose = frame
        self.ready.set()

    def say(self, text: str) -> bool:
        """Queue a text message; False when the page lets too many pile up."""
        if len(self.texts) >= MAX_QUEUED:
            return False
        self.texts.append(text)
        self.ready.set()
        return True

    async def run(self) -> None:
        """Send what waits (its texts, then the newest pose) whenever there is some,
        until the page goes."""
        while not self.ws.closed:
            await self.ready.wait()
            self.ready.clear()
            texts, self.texts = self.texts, []
            for text in texts:
                await self.ws.send_str(text)
            pose, self.pose = self.pose, None
            if pose is not None:
                await self.ws.send_bytes(pose)


class WebModule(Module):
    """The page and its WebSocket at ``bind`` (``HOST:PORT``), commands through ``gateway``."""

    subscriptions = (topics.POSE, topics.EVENT)

    def __init__(self, avatar: Avatar, bind: str, gateway: GatewayModule) -> None:
        super().__init__("web")
        self.host, self.port = parse_web_bind(bind)
        self.public = not is_loopback_host(self.host)
        #: off loopback, what every request must carry (in the page's address)
        self.token = secrets.token_urlsafe(16) if self.public else ""
        self.gateway = gateway
        self.rig = Rig(avatar)
        self.address = ""
        self.viewers: set[_Viewer] = set()
        self.caption = LiveCaption()
        self._character = glb_bytes(character_gltf(self.rig))
        self._runner: web.AppRunner | None = None
        self._tasks: set[asyncio.Task[None]] = set()
        self._ids = itertools.count(1)
        self._rate = 100.0

    # ---- the module ----------------------------------------------------------------------

    async def on_start(self) -> None:
        app = web.Application(client_max_size=MAX_UPLOAD, middlewares=[self._guard])
        app.router.add_get("/", self._page)
        app.router.add_get("/character.glb", self._model)
        app.router.add_post("/motion", self._motion)
        app.router.add_get("/ws", self._socket)
        app.router.add_get("/{path:.+}", self._static)
        runner = web.AppRunner(app, access_log=None, handle_signals=False)
        await runner.setup()
        site = web.TCPSite(runner, self.host, self.port, reuse_address=True)
        try:
            await site.start()
        except OSError as exc:
            await runner.cleanup()
            raise OSError(
                f"the web viewer cannot listen on {self.host}:{self.port}: {exc}"
            ) from None
        self.port = int(runner.addresses[0][1])
        host = f"[{self.host}]" if ":" in self.host else self.host
        self.address = f"http://{host}:{self.port}/" + (
            f"?token={self.token}" if self.token else ""
        )
        self._runner = runner

    async def on_tick(self, tick: Tick) -> None:
        self._rate = tick.rate_hz

    @property
    def _every(self) -> int:
        """Send the pose of one tick in this many."""
        return max(1, math.ceil(self._rate / MAX_POSE_RATE - 1e-9))

    async def on_message(self, topic: str, message: Any) -> None:
        if isinstance(message, PoseFrame):
            if self.viewers and message.seq % self._every == 0:
                self._send_poses(message.seq, [message.t], message.q[None])
        elif isinstance(message, PoseBlock):
            if self.viewers:
                self._send_poses(message.seq, message.t, message.q)
        elif isinstance(message, Event) and message.kind in ("started", "ended"):
            before = self.caption.text
            self.caption.hear(message)
            if self.caption.text != before:
                self._tell_all({"type": "caption", "text": self.caption.text, "t": message.t})

    async def on_stop(self) -> None:
        for viewer in list(self.viewers):
            with contextlib.suppress(Exception):
                await viewer.ws.close()
        for task in list(self._tasks):
            task.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await task
        if self._runner is not None:
            await self._runner.cleanup()
            self._runner = None

    # ---- poses and text to the pages -----------------------------------------------------

    def _send_poses(self, seq: int, t: list[float], q: np.ndarray) -> None:  # type: ignore[type-arg]
        if q.ndim != 2 or q.shape[1] != len(self.rig.avatar.joint_names):
            return  # not this avatar's pose: nothing to draw
        values = self.rig.stream(q[-1:])  # only the newest: a page draws at its own rate
        header = np.array([seq + len(q) - 1, t[-1], time.time() * 1e3], dtype=np.float64)
        frame = header.tobytes() + values.tobytes()
        for viewer in self.viewers:
            viewer.offer_pose(frame)

    def _tell_all(self, message: dict[str, Any]) -> None:
        text = json.dumps(message)
        for viewer in list(self.viewers):
            if not viewer.say(text):
                self._spawn(viewer.ws.close(code=1008, message=b"too slow"))

    def _hello(self) -> dict[str, Any]:
        return {
            "type": "hello",
            "stream": [{"node": c.node + 1, "path": c.path} for c in self.rig.channels],
            "width": self.rig.stream_width,
            "rate": self._rate / self._every,
            "caption": self.caption.text,
        }

    def _spawn(self, coro: Any) -> None:
        task = asyncio.ensure_future(coro)
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)

    # ---- HTTP ----------------------------------------------------------------------------

    @web.middleware
    async def _guard(self, request: web.Request, handler: Any) -> web.StreamResponse:
        if not self.public and not is_loopback_host(_host_name(request.host)):
            return web.Response(status=421, text="this server answers on loopback only\n")
        if self.token and not secrets.compare_digest(request.query.get("token", ""), self.token):
            return web.Response(status=403, text="the page's address carries a token: use it\n")
        response: web.StreamResponse = await handler(request)
        return response

    async def _page(self, request: web.Request) -> web.StreamResponse:
        return self._file(PAGE / "index.html")

    async def _static(self, request: web.Request) -> web.StreamResponse:
        path = (PAGE / request.match_info["path"]).resolve()
        if not path.is_relative_to(PAGE.resolve()) or not path.is_file():
            raise web.HTTPNotFound()
        return self._file(path)

    def _file(self, path: Path) -> web.StreamResponse:
        kind = _TYPES.get(path.suffix, "application/octet-stream")
        return web.Response(body=path.read_bytes(), content_type=kind,
                            headers={"Cache-Control": "no-cache"})  # fmt: skip

    async def _model(self, request: web.Request) -> web.StreamResponse:
        return web.Response(body=self._character, content_type="model/gltf-binary")

    async def _motion(self, request: web.Request) -> web.StreamResponse:
        """A motion file (the request's body) as a .glb, or a 400 saying what is wrong."""
        body = await request.read()
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "dropped.npz"
            path.write_bytes(body)
            try:
                motion = await asyncio.to_thread(read_motion, path)
                ours = self.rig.avatar
                same = (motion.height, motion.dominant) == (ours.height, ours.dominant)
                # another signer's motion is drawn on its own avatar, as the file says
                doc = await asyncio.to_thread(motion_gltf, motion, self.rig if same else None)
            except (MotionFileError, GltfTooLarge, ValueError) as exc:
                message = str(exc).replace(str(path), "the dropped file")
                return web.Response(status=400, text=message)
        return web.Response(body=glb_bytes(doc), content_type="model/gltf-binary")

    # ---- the WebSocket -------------------------------------------------------------------

    async def _socket(self, request: web.Request) -> web.StreamResponse:
        origin = request.headers.get("Origin")
        if origin is not None and origin not in self._origins(request):
            return web.Response(status=403, text=f"origin {origin!r} may not connect\n")
        if len(self.viewers) >= MAX_VIEWERS:
            return web.Response(status=503, text=f"{MAX_VIEWERS} viewers are connected\n")
        ws = web.WebSocketResponse(max_msg_size=codec.MAX_MESSAGE_BYTES, heartbeat=20.0)
        await ws.prepare(request)
        viewer = _Viewer(ws)
        client = f"web-{next(self._ids)}".encode()
        viewer.say(json.dumps(self._hello()))
        self.viewers.add(viewer)
        sender = asyncio.ensure_future(viewer.run())
        try:
            async for msg in ws:
                if msg.type == WSMsgType.TEXT or msg.type == WSMsgType.BINARY:
                    self._command(viewer, client, msg.data)
        finally:
            self.viewers.discard(viewer)
            sender.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await sender
        return ws

    def _origins(self, request: web.Request) -> set[str]:
        return {f"http://{request.host}"}

    def _command(self, viewer: _Viewer, client: bytes, data: str | bytes) -> None:
        if viewer.in_flight >= MAX_IN_FLIGHT:
            message = f"{MAX_IN_FLIGHT} commands of this page are being answered: wait"
            busy = ErrorReply(reason="busy", diagnostics=[Diagnostic(message=message)])
            self._reply(viewer, busy)
            return
        viewer.in_flight += 1
        self._spawn(self._answer(viewer, client, data))

    async def _answer(self, viewer: _Viewer, client: bytes, data: str | bytes) -> None:
        try:
            try:  # the page speaks JSON; the gateway reads the command socket's msgpack
                body = msgspec.msgpack.encode(msgspec.json.decode(data))
            except (msgspec.DecodeError, RecursionError, ValueError) as exc:
                reply: Reply = self.gateway.refuse(f"a command is a JSON map: {exc}")
            else:
                reply = await self.gateway.request(body, client)
        finally:
            viewer.in_flight -= 1
        self._reply(viewer, reply)

    def _reply(self, viewer: _Viewer, reply: Reply) -> None:
        viewer.say('{"type":"reply","reply":' + msgspec.json.encode(reply).decode() + "}")


def _host_name(host: str) -> str:
    """The name in a Host header, without its port (``[::1]:80`` -> ``::1``)."""
    if host.startswith("["):
        return host[1 : host.find("]")] if "]" in host else host
    return host.rpartition(":")[0] if ":" in host else host
