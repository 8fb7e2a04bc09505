"""`reactive-gest view` as a user runs it, against a real `serve` process, drawn offscreen
(EGL): it shows the live signer, survives the engine's restart, never holds the engine
back, and says plainly when there is no display."""

from __future__ import annotations

import itertools
import os
import signal
import subprocess
from pathlib import Path

import numpy as np
import pytest
import zmq
from live_helpers import THANKS, command, running, served
from live_view_helpers import (
    figure_share,
    frames_index,
    free_base_port,
    hand_box,
    image,
    send,
    view_args,
    wait_frames,
)

from reactive_gest.cli import main
from reactive_gest.protocols import codec, topics

pytest.importorskip("open3d")


def test_view_draws_the_live_signer_and_the_hand_moves_while_a_phrase_plays(
    tmp_path: Path,
) -> None:
    out = tmp_path / "frames"
    with served(tmp_path) as (engine, to, streams):
        with running(*view_args(streams, out), cwd=tmp_path) as viewer:
            viewer.expect("viewing")
            wait_frames(out, 4)
            done = send(tmp_path, "--to", to, "--id", "Thank you", "--wait")
            assert done.returncode == 0 and "ended Thank you" in done.stdout, done.stdout
            wait_frames(out, len(list(out.glob("frame-*.png"))) + 3)
            assert viewer.stop(signal.SIGINT) == 0
            assert viewer.expect("stopped: drew")
        assert engine.stop() == 0
    frames = frames_index(out)
    live = [f for f in frames if not f["waiting"]]
    signing = [f for f in live if f["caption"] == "Thank you"]
    assert signing, [f["caption"] for f in frames]
    assert all(a["seq"] < b["seq"] for a, b in itertools.pairwise(live))
    rest = image(out, live[0])
    assert figure_share(rest) > 0.05  # not blank: the signer is drawn
    rows, cols = hand_box()
    moved = max(np.abs(image(out, f) - rest)[rows, cols].mean() for f in signing)
    assert moved > 5.0  # the right hand left its place at rest
    assert "caption Thank you" in viewer.lines


def test_view_outlives_a_killed_and_restarted_serve(tmp_path: Path) -> None:
    port = free_base_port()
    bind = ["--bind", f"tcp://127.0.0.1:{port}"]
    out = tmp_path / "frames"
    with running(*view_args(f"tcp://127.0.0.1:{port + 2}", out), cwd=tmp_path) as viewer:
        viewer.expect("caption waiting for the engine")
        with running("serve", *bind, cwd=tmp_path) as first:
            first.expect("serving")
            wait_frames(out, 6)  # frames are drawn for poses: the stream is heard
            first.proc.kill()
            first.proc.wait()
        viewer.lines.clear()
        viewer.expect("caption waiting for the engine")
        with running("serve", *bind, cwd=tmp_path) as second:
            second.expect("serving")
            drawn = len(list(out.glob("frame-*.png")))
            wait_frames(out, drawn + 6)
            assert viewer.stop(signal.SIGTERM) == 0
            assert second.stop() == 0
        assert "1 restarts" in viewer.expect("stopped: drew")
    frames = frames_index(out)
    waits = [k for k, f in enumerate(frames) if f["waiting"]]
    assert len(waits) == 2 and waits[0] == 0  # before the first engine, after the kill
    before, after = frames[1 : waits[1]], frames[waits[1] + 1 :]
    assert before and after
    assert figure_share(image(out, after[-1])) > 0.05


def test_a_frozen_viewer_does_not_hold_the_engine_back(tmp_path: Path) -> None:
    """The viewer stopped dead (SIGSTOP) while a phrase plays: the engine performs it to the
    end, and the viewer, once resumed, draws the newest pose instead of a backlog."""
    out = tmp_path / "frames"
    with served(tmp_path) as (engine, to, streams):
        with running(*view_args(streams, out), cwd=tmp_path) as viewer:
            wait_frames(out, 4)
            viewer.proc.send_signal(signal.SIGSTOP)
            try:
                done = send(tmp_path, "--to", to, "--id", "Thank you", "--wait")
                assert done.returncode == 0 and "ended Thank you" in done.stdout
                now = newest_seq(streams)
            finally:
                viewer.proc.send_signal(signal.SIGCONT)
            drawn = len(list(out.glob("frame-*.png")))
            wait_frames(out, drawn + 10)
            assert viewer.stop(signal.SIGINT) == 0
        assert engine.stop() == 0
    frames = frames_index(out)
    assert frames[-1]["seq"] > now  # caught up with the live stream: nothing was queued


def newest_seq(streams: str) -> int:
    """The sequence number of the next pose the stream publishes."""
    ctx = zmq.Context()
    sub = ctx.socket(zmq.SUB)
    sub.linger = 0
    sub.setsockopt(zmq.SUBSCRIBE, topics.POSE.encode())
    sub.connect(streams)
    try:
        assert sub.poll(10_000), "the engine published no pose"
        _, pose = codec.decode_frames(sub.recv_multipart()[:3])
        return int(pose.seq)
    finally:
        sub.close()
        ctx.term()


def test_view_without_a_display_says_so_and_exits_1(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["view"]) == 1
    err = capsys.readouterr().err
    assert "no display" in err and "--offscreen" in err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--broker", "udp://127.0.0.1:1"], "is not tcp://HOST:PORT or ipc://PATH"),
        (["--broker", "tcp://no port"], "cannot subscribe at"),
        (["--offscreen", "0"], "--offscreen 0: give 1 to"),
    ],
)
def test_view_refuses_bad_arguments_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    assert main(["view", "--offscreen", "1", "-o", str(tmp_path / "f"), *args]) == 1
    err = capsys.readouterr().err
    assert err.startswith("error: ") and message in err and err.count("\n") == 1


def test_render_show_without_a_display_skips_the_window_and_succeeds(tmp_path: Path) -> None:
    sign = tmp_path / "you.qsl"
    sign.write_text(THANKS.read_text() + "\nbegin phrase Short\n  You\nend phrase\n")
    done = subprocess.run(
        command("render", str(sign), "-o", str(tmp_path / "sheet.png"), "--size", "160x120",
                "--show"),
        cwd=tmp_path, capture_output=True, text=True, timeout=120, env=no_display(),
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "wrote" in done.stdout and "no display: skipped" in done.stdout


def no_display() -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    return {**env, "PYTHONUNBUFFERED": "1"}


def test_play_starts_the_viewer_process_and_it_follows_the_performance(tmp_path: Path) -> None:
    """With a display named, `play` runs `view` as its own process and waits for it to
    subscribe, so the viewer hears the performance from its start. (This open3d build
    draws through EGL whatever DISPLAY says, so a made-up display is enough here.)"""
    sign = tmp_path / "you.qsl"
    sign.write_text(THANKS.read_text() + "\nbegin phrase Short\n  You\nend phrase\n")
    with running("play", str(sign), cwd=tmp_path, env={"DISPLAY": ":99"}) as p:
        assert p.proc.wait(timeout=120) == 0
        lines = p.drain()
    if any("could not open a rendering context" in line for line in lines):
        pytest.skip("open3d here needs a real display")
    assert lines.index(next(x for x in lines if x.startswith("view: viewing"))) < lines.index(
        "accepted: request 1"
    )
    assert "view: caption Short > You" in lines
    stopped = next(x for x in lines if x.startswith("view: stopped: drew"))
    assert int(stopped.split()[3]) > 0
