"""The compiler's `TimingModel` on the control loops: their Fitts fits, and the arm's own
plan of each discrete movement (`ArmSms.planned_time`)."""

from __future__ import annotations

import math

import numpy as np

from ..avatar import Avatar
from ..avatar.orientation import wrist_angles_for, wrist_angles_from
from ..control import timing
from ..control.arm import ArmSms
from ..control.bell import Bell
from ..control.params import ArmParams, WristParams
from ..score.model import Side, Vec3

#: Planned movements kept per side (a lexicon's signs go between the same places).
_KEPT = 4096
#: The grid (rad) of arm postures on which the hand's turn is solved for the compiler's
#: plans: 0.02 rad of the arm moves a fingertip about 3 mm.
_POSTURE_STEP = 0.02


class SmsTiming:
    """Durations as `reactive_gest.control.timing` measured them on the SMS, a discrete
    arm movement lengthened as the arm loop plans it for the avatar's arms."""

    def __init__(self, avatar: Avatar, params: ArmParams | None = None, tempo: float = 1.0) -> None:
        p = (params or ArmParams()).at_tempo(tempo)
        self.tempo = tempo
        self._avatar = avatar
        self._reference = list(WristParams().reference_posture)
        self._arms = {side: ArmSms(avatar.arm(side), p) for side in ("left", "right")}
        self._bell = Bell(p.loop.bell)
        self._planned: dict[tuple[Side, Vec3, Vec3, float], float] = {}
        self._wrists: dict[tuple[Side, tuple[float, ...], tuple[Vec3, Vec3]], list[float]] = {}

    def movement_time(self, side: Side, start: Vec3, goal: Vec3, accuracy: float) -> float:
        distance = math.dist(start, goal)
        if not distance > accuracy > 0.0:
            return 0.0
        key = (side, start, goal, accuracy)
        lengthening = self._planned.get(key)
        if lengthening is None:
            planned = self._arms[side].planned_time(start, goal, accuracy)
            lengthening = max(planned / self._bell.time_scale(distance, accuracy), 1.0)
            if len(self._planned) < _KEPT:
                self._planned[key] = lengthening
        return timing.movement_time(distance, accuracy, lengthening, self.tempo)

    def goal_posture(
        self,
        side: Side,
        goal: Vec3,
        orientation: tuple[Vec3, Vec3] | None = None,
        frame: str = "absolute",
    ) -> tuple[float, ...]:
        chain = self._avatar.arm(side)
        wrist = [float(a) for a in np.asarray(chain.rest)[4:7]]
        arm = self._arms[side]
        joints = arm.goal_posture(goal, wrist)
        if orientation is not None:
            # a relative orientation is solved with the forearm in its reference pose
            # (control/wrist.py), an absolute one where the arm is
            if frame == "relative":
                at = tuple(self._reference)
            else:
                at = tuple(round(a / _POSTURE_STEP) * _POSTURE_STEP for a in joints)
            wrist = self._wrist_for(side, at, orientation)
            joints = arm.goal_posture(goal, wrist)  # the palm moved with the wrist
        return (*joints, *wrist)

    def _wrist_for(
        self, side: Side, at: tuple[float, ...], orientation: tuple[Vec3, Vec3]
    ) -> list[float]:
        """The wrist angles that turn the hand to `orientation` with the arm's joints 0-3
        at `at` (the forearm's reference pose, or a posture on a grid of `_POSTURE_STEP`:
        a lexicon turns the hand to the same few orientations from nearly the same
        postures, and the solve is the compiler's dearest step). Away from the reference
        pose the search starts from the answer there: the same answer whatever was
        solved before."""
        key = (side, at, orientation)
        found = self._wrists.get(key)
        if found is None:
            chain = self._avatar.arm(side)
            palm, metacarpus = (np.asarray(v, dtype=np.float64) for v in orientation)
            reference = tuple(self._reference)
            if at == reference:  # from every start
                rest = np.asarray(chain.rest, dtype=np.float64)[4:7]
                turned = wrist_angles_for(chain, np.array([*at, *rest]), palm, metacarpus)
            else:  # from the answer with the forearm in its reference pose
                near = self._wrist_for(side, reference, orientation)
                turned = wrist_angles_from(chain, np.array([*at, *near]), palm, metacarpus)
            found = [float(a) for a in turned.q[4:7]]
            if len(self._wrists) < _KEPT:
                self._wrists[key] = found
        return list(found)

    def via_time(self, distance: float, accuracy: float) -> float:
        return timing.via_time(distance, accuracy, self.tempo)

    def orientation_time(self, angle: float, accuracy: float) -> float:
        return timing.orientation_time(angle, accuracy, self.tempo)

    def configuration_time(self, max_angle_change: float, accuracy: float) -> float:
        return timing.configuration_time(max_angle_change, accuracy, self.tempo)
