"""Fixtures for bus tests: short ipc folders, and sockets closed with linger 0."""

from __future__ import annotations

import shutil
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
import zmq


@pytest.fixture
def ipc_dir() -> Iterator[Path]:
    """A fresh short folder (ipc paths are limited to about 100 characters)."""
    path = Path(tempfile.mkdtemp(prefix="rg-", dir="/tmp"))
    yield path
    shutil.rmtree(path, ignore_errors=True)


@pytest.fixture
def raw_sockets() -> Iterator[Callable[[int], zmq.Socket[bytes]]]:
    """Make plain pyzmq sockets that are all closed (linger 0) after the test."""
    ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
    made: list[zmq.Socket[bytes]] = []

    def make(kind: int) -> zmq.Socket[bytes]:
        sock = ctx.socket(kind)
        sock.setsockopt(zmq.LINGER, 0)
        made.append(sock)
        return sock

    yield make
    for sock in made:
        sock.close(linger=0)
    ctx.term()
