"""A settled chain is not stepped: that must change the cost, not the motion.

The SMS tasks skip the loops of a chain that is idle and has come to rest (`settle`),
(the loops take their time from the tick), and publish a chain's state only when it changes. These
tests run each task against the same task made to step every tick, through a rest, a
movement, a second rest and new targets: the same events at the same times, and angles
within 1e-9 rad at every tick.
"""

from __future__ import annotations

import asyncio
from typing import Any

import numpy as np
import pytest

from reactive_gest.avatar import load_avatar
from reactive_gest.control.arm import ArmSms
from reactive_gest.control.hand import HandSms
from reactive_gest.control.wrist import WristSms
from reactive_gest.modules.sms import ArmModule, HandModule
from reactive_gest.protocols.messages import ChainState, TargetTrack
from reactive_gest.runtime.clock import Tick
from reactive_gest.runtime.module import Module

RATE = 100.0
#: The arm's slow drift after a movement (its posture pull) dies out within 80 s.
ARM_AGAIN = 8500
ARM_TICKS = 9000


class _TirelessArm(ArmSms):
    settled = property(lambda self: False)  # type: ignore[assignment]


class _TirelessWrist(WristSms):
    settled = property(lambda self: False)  # type: ignore[assignment]


class _TirelessHand(HandSms):
    settled = property(lambda self: False)  # type: ignore[assignment]


def _tireless(module: Module) -> Module:
    if isinstance(module, ArmModule):
        module.limb.arm.__class__ = _TirelessArm
        module.limb.wrist.__class__ = _TirelessWrist
    elif isinstance(module, HandModule):
        module.hand.__class__ = _TirelessHand
    return module


def _wire(module: Module) -> list[tuple[str, Any]]:
    out: list[tuple[str, Any]] = []

    def publish(topic: str, message: Any) -> bool:
        out.append((topic, message))
        return True

    module.attach(publish)
    return out


SETTLED: list[bool] = []


def _settled(module: Module) -> bool:
    if isinstance(module, ArmModule):
        return module.limb.settled
    assert isinstance(module, HandModule)
    return module.hand.settled


def _script(module: Module, tracks: dict[int, Any], ticks: int) -> list[tuple[str, Any]]:
    """Tick ``module``, handing it ``tracks[k]`` before tick k; what it published (and
    in `SETTLED`, whether it was settled before each tick)."""
    out = _wire(module)
    SETTLED.clear()

    async def run() -> None:
        for k in range(ticks):
            if k in tracks:
                await module.on_message("target", tracks[k])
            module.tick = Tick(k, RATE)
            SETTLED.append(_settled(module))
            await module.on_tick(module.tick)

    asyncio.run(run())
    return out


def _states(published: list[tuple[str, Any]]) -> list[tuple[str, float, tuple[float, ...]]]:
    return [(m.chain, m.t, tuple(np.asarray(m.q).tolist())) for _, m in published
            if isinstance(m, ChainState)]  # fmt: skip


def _track(chain: str, kind: str, row: tuple[float, ...], accuracy: float) -> TargetTrack:
    """One settled target for ``chain``."""
    return TargetTrack(
        chain=chain,
        kind=kind,  # type: ignore[arg-type]
        values=np.array([row], dtype=np.float64),
        accuracy=[accuracy],
        window=[0.1],
        frame=["absolute"] if kind == "orientation" else [],
        coarticulated=False,
        key=f"{chain}-{kind}",
        t=0.0,
    )


def _arm_tracks(side: str) -> dict[int, Any]:
    sign = 1.0 if side == "right" else -1.0
    return {
        20: _track(f"{side}-arm", "position", (0.2 * sign, 0.3, 1.2), 0.02),
        30: _track(f"{side}-wrist", "orientation", (0.0, 0.0, -1.0, 0.0, 1.0, 0.0), 0.1),
        ARM_AGAIN: _track(f"{side}-arm", "position", (0.1 * sign, 0.35, 1.3), 0.02),
    }


def _angles(published: list[tuple[str, Any]], ticks: int) -> np.ndarray:
    """The chain's angles after each tick (a state holds until the next)."""
    states = [m for _, m in published if isinstance(m, ChainState)]
    out = np.zeros((ticks, len(states[0].q)))
    for k, m in enumerate(states):
        out[round(m.t * RATE) - 1 :] = m.q
        assert k == 0 or states[k - 1].t < m.t
    return out


def _events(published: list[tuple[str, Any]]) -> list[Any]:
    return [m for _, m in published if not isinstance(m, ChainState)]


@pytest.mark.parametrize("side", ["left", "right"])
def test_a_settled_arm_moves_on_as_an_arm_stepped_every_tick_does(side: str) -> None:
    avatar = load_avatar()
    tracks = _arm_tracks(side)
    n = ARM_TICKS
    lazy = _script(ArmModule(avatar, side), tracks, n)  # type: ignore[arg-type]
    rested = list(SETTLED)
    busy = _script(_tireless(ArmModule(avatar, side)), tracks, n)  # type: ignore[arg-type]
    assert _events(lazy) == _events(busy) and len(_events(lazy)) == 3
    assert np.abs(_angles(lazy, n) - _angles(busy, n)).max() < 1e-9
    assert all(rested[1:20]) and not any(rested[20:40])  # at rest, then moving
    assert any(rested[40:ARM_AGAIN]) and not rested[ARM_AGAIN + 1]  # settled, woken again
    assert len(_states(lazy)) < len(_states(busy))


def test_a_resting_hand_publishes_once_and_a_settled_hand_moves_on_like_a_stepped_one() -> None:
    avatar = load_avatar()
    rest = np.asarray(avatar.rest_q)[list(avatar.hand_indices("right"))]
    tracks = {
        50: _track("right-hand", "configuration", tuple(rest + 0.3), 0.05),
        500: _track("right-hand", "configuration", tuple(rest), 0.05),
    }
    lazy = _script(HandModule(avatar, "right"), tracks, 800)  # type: ignore[arg-type]
    rested = list(SETTLED)
    busy = _script(_tireless(HandModule(avatar, "right")), tracks, 800)  # type: ignore[arg-type]
    assert _events(lazy) == _events(busy) and len(_events(lazy)) == 2
    assert np.abs(_angles(lazy, 800) - _angles(busy, 800)).max() < 1e-9
    assert [s[1] for s in _states(lazy)][:2] == [0.01, 0.51]  # at rest: the first tick only
    assert any(rested[60:500]) and not rested[501]
