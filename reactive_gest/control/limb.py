"""One arm's two loops on its seven joints: the arm SMS (the palm centre, joints 0-3) and
the wrist SMS (the hand's orientation, joints 4-6), stepped on one forward kinematics.

Both loops read the posture the whole arm has at the start of the step: the palm centre
and position Jacobian for the arm, the hand frame and angular Jacobian for the wrist, all
from one `kinematics_floats` call. Whatever steps an arm (the whole-body stepper of the
experiments, the runtime's arm task) steps a `Limb`. Given the solid body and the hand's
solid points, the arm loop feels the body with the hand (`guard`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .arm import ArmSms
from .chain import ArmLike, kinematics_floats_of
from .guard import HandShape, SolidLike, guarded
from .params import ArmParams, WristParams
from .rotation import DirectionOf
from .targets import OrientationTarget, PositionTarget, SmsEvent
from .wrist import WristSms

Array = npt.NDArray[np.float64]


class Limb:
    """An arm's position and orientation loops (`arm`, `wrist`) and their chain."""

    def __init__(
        self,
        chain: ArmLike,
        palm_normal: DirectionOf,
        metacarpus: DirectionOf,
        arm: ArmParams | None = None,
        wrist: WristParams | None = None,
        q0: Array | None = None,
        body: SolidLike | None = None,
        hand: HandShape | None = None,
    ) -> None:
        self.chain = chain
        #: the solid body the hand feels and the hand's shape (`guard`; without both the
        #: hand passes through)
        self.body, self.hand = body, hand
        self.arm = ArmSms(chain, arm, q0)
        self.wrist = WristSms(chain, palm_normal, metacarpus, wrist, q0)
        self._kinematics = kinematics_floats_of(chain)  # looked up once, used each step

    @property
    def q(self) -> list[float]:
        """The seven arm angles (rad): the arm loop's four, then the wrist loop's three."""
        return self.arm.q + self.wrist.q

    @property
    def palm(self) -> Array:
        """The palm centre (3,) in the current posture."""
        return np.array(self._kinematics(self.q)[0], dtype=np.float64)

    @property
    def idle(self) -> bool:
        return self.arm.idle and self.wrist.idle

    @property
    def settled(self) -> bool:
        """Both loops at rest with nothing to do: a step would move nothing that matters."""
        return self.arm.settled and self.wrist.settled

    def set_arm_targets(
        self, targets: Sequence[PositionTarget], coarticulated: bool, t: float
    ) -> None:
        """The arm loop takes a new sequence at time t, from the current posture."""
        x, _, jp, _ = self._kinematics(self.q)
        self.arm.set_targets(targets, coarticulated, t, x, jp)

    def set_wrist_targets(
        self, targets: Sequence[OrientationTarget], coarticulated: bool, t: float
    ) -> None:
        """The wrist loop takes a new sequence at time t, from the current posture."""
        self.wrist.set_targets(targets, coarticulated, t, self.arm.q)

    def step(self, t: float, dt: float) -> tuple[list[SmsEvent], list[SmsEvent]]:
        """Advance both loops from t to t + dt; the arm's events and the wrist's."""
        q = self.arm.q + self.wrist.q
        x, rotation, jp, jw = self._kinematics(q)
        # the arm's joint goal is solved for the wrist's own goal where it has one (a
        # relative frame: the angles it is heading to), else for its angles now
        heading = self.wrist.heading
        body, hand = self.body, self.hand
        guard = None
        if body is not None and hand is not None:
            arm, lead = self.arm, self.arm.params.loop.lead

            def guard(command: list[float]) -> list[float]:
                return guarded(
                    command,
                    body,
                    hand,
                    x,
                    rotation,
                    jp,
                    jw,
                    arm.q,
                    arm.v,
                    arm.lower,
                    arm.upper,
                    lead,
                )

        arm_events = self.arm.step(t, dt, x, jp, q[4:7] if heading is None else heading, guard)
        wrist_events = self.wrist.step(t, dt, q[0:4], rotation, jw)
        return arm_events, wrist_events
