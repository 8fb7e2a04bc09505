"""The arm task knows the hand's shape: shared with the hand task in one process, from the
hand's state stream when it runs alone."""

from __future__ import annotations

import asyncio

import numpy as np

from reactive_gest.avatar import load_avatar
from reactive_gest.modules.assembly import embedded_modules
from reactive_gest.modules.sms import ArmModule, FingerAngles, HandModule
from reactive_gest.protocols import topics
from reactive_gest.protocols.messages import ChainState, StateBlock

AVATAR = load_avatar()


def test_in_one_process_the_arm_and_hand_tasks_share_the_fingers() -> None:
    sms = embedded_modules(AVATAR).sms
    arms = {m.side: m for m in sms if isinstance(m, ArmModule)}
    hands = {m.side: m for m in sms if isinstance(m, HandModule)}
    for side in ("left", "right"):
        assert arms[side].fingers is hands[side].fingers is not None
        assert topics.state(f"{side}-hand") not in arms[side].topics()


def test_the_arm_reads_the_fingers_of_the_ticks_before_its_own() -> None:
    """Whichever task steps first in a tick, the arm sees the same angles."""
    fingers = FingerAngles([0.0])
    fingers.set(4, [4.0])
    assert fingers.before(5) == [4.0]  # the arm first at tick 5
    fingers.set(5, [5.0])
    assert fingers.before(5) == [4.0]  # the hand first at tick 5
    assert fingers.before(6) == [5.0]
    fingers.set(9, [9.0])  # the hand rested from tick 6 to 8
    assert fingers.before(9) == [5.0]


def test_alone_the_arm_task_follows_the_hand_state_stream() -> None:
    arm = ArmModule(AVATAR, "right")
    assert topics.state("right-hand") in arm.topics()
    fist = np.linspace(0.1, 1.5, 20)
    asyncio.run(arm.on_message("", ChainState(chain="right-hand", t=0.0, seq=0, q=fist)))
    assert np.allclose(arm.shape.angles, fist)
    rows = np.stack([fist * 0.5, fist * 0.25])
    block = StateBlock(chain="right-hand", seq=1, ticks=[3, 4], t=[0.03, 0.04], q=rows)
    asyncio.run(arm.on_message("", block))
    assert np.allclose(arm.shape.angles, rows[-1])  # the latest row
    other = ChainState(chain="left-hand", t=0.0, seq=0, q=np.zeros(20))
    asyncio.run(arm.on_message("", other))
    assert np.allclose(arm.shape.angles, rows[-1])  # another hand's is not this arm's
