"""Moving what is queued on one socket to another, a batch at a time: the brokers' loop.

Frame by frame with int flags and options, and no raised `zmq.Again` at the end.
"""

from __future__ import annotations

import contextlib
from typing import cast

import zmq

#: The most messages moved in one call, so that the loop stays responsive.
MAX_BATCH = 512
NOBLOCK = int(zmq.NOBLOCK)
MORE = int(zmq.NOBLOCK | zmq.SNDMORE)
_EVENTS, _POLLIN = int(zmq.EVENTS), int(zmq.POLLIN)
#: getsockopt without pyzmq's wrapper, which turns `EVENTS` into an enum
_get = zmq.backend.Socket.get


def readable(socket: zmq.Socket[bytes]) -> bool:
    """Whether a message is queued on ``socket``."""
    return bool(cast(int, _get(socket, _EVENTS)) & _POLLIN)


def forward(src: zmq.Socket[bytes], dst: zmq.Socket[bytes]) -> int:
    """Move what is queued (at most a batch, so that the loop stays responsive); how many.

    Frame by frame with int flags and options, and no raised `zmq.Again` at the end."""
    recv, send = src.recv, dst.send
    for n in range(MAX_BATCH):
        if not readable(src):
            return n
        more = True
        while more:
            frame = recv(NOBLOCK, copy=False)
            more = frame.more
            with contextlib.suppress(zmq.Again):
                send(frame, MORE if more else NOBLOCK, copy=False)
    return MAX_BATCH
