"""Streaming in blocks changes how many messages carry the motion, never the motion.

Under the virtual clock the SMS tasks may send their states, and the pose module its
frames, a block of ticks at a time (`simulate` does). These tests hold the blocked
streams to the one-message-per-tick ones: the pose module's frames for any sequence of
states, and whole simulations (arrays and events) for several block sizes.
"""

from __future__ import annotations

import asyncio
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reactive_gest.avatar import load_avatar
from reactive_gest.compiler.pipeline import prepare
from reactive_gest.modules.assembly import simulate
from reactive_gest.modules.pose import PoseModule
from reactive_gest.modules.sms import ArmModule
from reactive_gest.protocols.messages import ChainState, PoseBlock, PoseFrame, StateBlock
from reactive_gest.runtime.clock import Tick

EXAMPLES = Path(__file__).parents[2] / "examples"
AVATAR = load_avatar()
CHAINS = {"left-arm": 7, "right-arm": 7, "left-hand": 20, "right-hand": 20}
RATE = 100.0


def _pose_module(block: int) -> tuple[PoseModule, list[Any]]:
    sent: list[Any] = []
    module = PoseModule(AVATAR, block=block)
    module.attach(lambda topic, message: sent.append(message) or True)
    return module, sent


def _frames(sent: list[Any]) -> list[tuple[int, float, list[float]]]:
    out = []
    for m in sent:
        if isinstance(m, PoseFrame):
            out.append((m.seq, m.t, m.q.tolist()))
        else:
            assert isinstance(m, PoseBlock)
            out += [
                (m.seq + i, t, row.tolist())
                for i, (t, row) in enumerate(zip(m.t, m.q, strict=True))
            ]
    return out


def _run_pose(block: int, script: list[dict[str, list[float]]]) -> list[Any]:
    """Tick through ``script`` (the states each chain publishes during each tick), the
    way the barrier hands them over: tick k's on_message calls get tick k - 1's."""
    module, sent = _pose_module(block)
    kept: dict[str, list[tuple[int, list[float]]]] = {c: [] for c in CHAINS}
    for k in range(len(script) + 1):
        module.tick = Tick(k, RATE)
        if k:
            for chain, q in script[k - 1].items():
                if block == 1:
                    state = ChainState(chain=chain, t=k / RATE, seq=k, q=np.array(q))
                    asyncio.run(module.on_message(f"state.{chain}", state))
                else:
                    kept[chain].append((k - 1, q))
            if block > 1 and k % block == 0:
                for chain, rows in kept.items():
                    if rows:
                        ticks = [i for i, _ in rows]
                        message = StateBlock(
                            chain=chain,
                            seq=k,
                            ticks=ticks,
                            t=[(i + 1) / RATE for i in ticks],
                            q=np.array([q for _, q in rows]),
                        )
                        asyncio.run(module.on_message(f"state.{chain}", message))
                    rows.clear()
        asyncio.run(module.on_tick(module.tick))
    return sent


_SCRIPTS = st.integers(1, 40).flatmap(
    lambda n: st.lists(
        st.dictionaries(
            st.sampled_from(sorted(CHAINS)),
            st.floats(-1.0, 1.0),
        ),
        min_size=n,
        max_size=n,
    )
)


@settings(max_examples=40, deadline=None)
@given(script=_SCRIPTS, block=st.integers(2, 9))
def test_the_pose_modules_frames_in_blocks_are_its_frames_tick_by_tick(
    script: list[dict[str, float]], block: int
) -> None:
    states = [{c: [v + 0.01 * j for j in range(CHAINS[c])] for c, v in s.items()} for s in script]
    single = _frames(_run_pose(1, states))
    blocked = _frames(_run_pose(block, states))
    # a block goes out at its end: the frames after the last whole block are still held
    assert blocked == single[: len(blocked)]
    assert len(single) - len(blocked) < block
    assert [f[0] for f in blocked] == list(range(len(blocked)))


@pytest.mark.parametrize("block", [2, 8, 13])
def test_simulate_in_blocks_performs_exactly_what_one_message_per_tick_performs(
    block: int,
) -> None:
    prepared = prepare([str(EXAMPLES / "thanks.qsl")])
    assert prepared.score is not None
    one = asyncio.run(simulate(prepared.score, prepared.avatar, RATE, block=1))
    blocked = asyncio.run(simulate(prepared.score, prepared.avatar, RATE, block=block))
    for name in ("t", "q", "points", "palm_normal", "metacarpus"):
        assert np.array_equal(getattr(one, name), getattr(blocked, name)), name
    assert one.events == blocked.events


def test_blocks_under_the_general_barrier_perform_what_the_fast_path_performs() -> None:
    prepared = prepare([str(EXAMPLES / "thanks.qsl")])
    assert prepared.score is not None
    fast = asyncio.run(simulate(prepared.score, prepared.avatar, 60.0, block=1))
    general = asyncio.run(simulate(prepared.score, prepared.avatar, 60.0, block=8, fast_path=False))
    assert np.array_equal(fast.q, general.q)
    assert fast.events == general.events


@pytest.mark.parametrize("block", [0, 1025])
def test_a_block_size_out_of_bounds_is_refused_when_the_module_is_made(block: int) -> None:
    with pytest.raises(ValueError, match="1 to 1024 ticks"):
        PoseModule(AVATAR, block=block)
    with pytest.raises(ValueError, match="1 to 1024 ticks"):
        ArmModule(AVATAR, "right", block=block)
