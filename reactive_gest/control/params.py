"""Physical parameters of the control loops (seconds, metres, radians).

Every loop is written in continuous time, so these are rates and times, not per-step
factors: a loop run at 100 Hz or 1 kHz follows the same course.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from .bell import BellParams
from .errors import ControlError
from .sequence import SequenceParams


def _positive(owner: str, **values: float) -> None:
    for name, value in values.items():
        if not (math.isfinite(value) and value > 0.0):
            raise ControlError(f"{owner} parameter {name} must be finite and > 0, got {value}")


@dataclass(frozen=True)
class LoopParams:
    """What every SMS shares: L's bandwidth, the forward model, the coarticulated pull.

    `omega` (rad/s): bandwidth of the critically damped filter L. `lead` (s): the error
    is read on the state predicted this far ahead at the current velocity, which cancels
    most of L's lag (2 / omega) in the loop. `track_gain` (1/s): the gain on the
    coarticulated blend of eq. (2). `max_speed` (rad/s): bound on any joint command.
    """

    omega: float = 70.0
    lead: float = 0.0286
    track_gain: float = 12.0
    max_speed: float = 10.0
    bell: BellParams = field(default_factory=BellParams)
    sequence: SequenceParams = field(default_factory=SequenceParams)

    def __post_init__(self) -> None:
        _positive("loop", omega=self.omega, track_gain=self.track_gain, max_speed=self.max_speed)
        if not (math.isfinite(self.lead) and 0.0 <= self.lead < 1.0):
            raise ControlError(f"loop parameter lead must be in [0, 1) s, got {self.lead}")


#: The tempos a performance may take: a global speed factor of the motion model.
MIN_TEMPO, MAX_TEMPO = 0.25, 4.0


def at_tempo(loop: LoopParams, tempo: float) -> LoopParams:
    """The loop `tempo` times as fast: its bell's capacity and its joints' top speed scaled
    (Fitts' slope divided by `tempo`; the filter and the bell's shape unchanged)."""
    if not (math.isfinite(tempo) and MIN_TEMPO <= tempo <= MAX_TEMPO):
        raise ControlError(f"tempo must be {MIN_TEMPO:g} to {MAX_TEMPO:g}, got {tempo}")
    if tempo == 1.0:
        return loop
    bell = replace(loop.bell, capacity=loop.bell.capacity * tempo)
    return replace(loop, bell=bell, max_speed=loop.max_speed * tempo)


@dataclass(frozen=True)
class ArmParams:
    """The arm SMS: damping of the Jacobian inverse, posture pull, joint-limit margin.

    `damping` (m): regularises J C J^T; it rises to `singular_damping` (m) as the
    manipulability sqrt(det(J C J^T)) (m^3) falls below `manipulability`, near the
    stretched arm. `max_hand_speed` (m/s) bounds the palm's commanded speed; `carry_time`
    (s) is how long the velocity of a movement cut short by new targets fades. `posture_gain`
    (1/s): pull towards `posture` (rad, the 4 position joints; None for the default
    natural posture) in the null space of the hand's task. `limit_margin` (rad): within
    this of a limit, C fades a joint's motion towards that limit to zero.
    """

    loop: LoopParams = field(default_factory=LoopParams)
    damping: float = 0.01
    singular_damping: float = 0.1
    manipulability: float = 0.006
    max_hand_speed: float = 2.0
    carry_time: float = 0.08
    posture_gain: float = 3.0
    limit_margin: float = 0.15
    posture: tuple[float, float, float, float] | None = None

    def at_tempo(self, tempo: float) -> ArmParams:
        """The arm `tempo` times as fast: its loop (`at_tempo`) and the palm's top speed."""
        if tempo == 1.0:
            return self
        loop = at_tempo(self.loop, tempo)
        return replace(self, loop=loop, max_hand_speed=self.max_hand_speed * tempo)

    def __post_init__(self) -> None:
        _positive(
            "arm",
            damping=self.damping,
            singular_damping=self.singular_damping,
            manipulability=self.manipulability,
            max_hand_speed=self.max_hand_speed,
            carry_time=self.carry_time,
            posture_gain=self.posture_gain,
            margin=self.limit_margin,
        )


@dataclass(frozen=True)
class WristParams:
    """The wrist SMS: damping (rad) of the orientation Jacobian inverse, C's margin (rad),
    and the arm posture (4 angles, rad) whose forearm frame `relative` targets are read in:
    upper arm hanging, elbow at a right angle, forearm pointing forward."""

    loop: LoopParams = field(default_factory=LoopParams)
    damping: float = 0.1
    limit_margin: float = 0.1
    reference_posture: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.5707963267948966)

    def __post_init__(self) -> None:
        _positive("wrist", damping=self.damping, margin=self.limit_margin)


@dataclass(frozen=True)
class HandParams:
    """The five finger SMS of one hand (direct control in joint space)."""

    loop: LoopParams = field(default_factory=LoopParams)
