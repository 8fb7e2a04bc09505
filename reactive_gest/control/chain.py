"""What the control loops need from an articulated chain, as Protocols.

The avatar's `ArmChain` satisfies `ArmLike`; a hand is described by `HandChain`, built
from the avatar's joint table (see `hand_chain`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from .errors import ControlError

Array = npt.NDArray[np.float64]
Floats = Sequence[float]
#: A matrix's rows in plain floats.
Rows = Sequence[Sequence[float]]


class PoseLike(Protocol):
    """The hand frame: palm centre (3,) and rotation (3, 3), world frame."""

    @property
    def position(self) -> Array: ...

    @property
    def rotation(self) -> Array: ...


class ArmLike(Protocol):
    """A 7-DOF arm: shoulder 3, elbow flexion, forearm rotation, wrist 2 (in that order)."""

    @property
    def lower(self) -> Array: ...

    @property
    def upper(self) -> Array: ...

    @property
    def rest(self) -> Array: ...

    def fk(self, q: Array) -> PoseLike: ...

    def jacobians(self, q: Array) -> tuple[Array, Array]: ...


KinematicsFloats = Callable[[list[float]], tuple[Floats, Rows, Rows, Rows]]


def kinematics_floats_of(chain: ArmLike) -> KinematicsFloats:
    """The chain's kinematics in plain floats, a function of the 7 angles: palm centre, the
    hand frame's rows and the rows of both Jacobians (what the loops' arithmetic works on).
    The chain's own `kinematics_floats` where it has one (no arrays built only to be taken
    apart again), else from its array forms. Looked up once by a caller that steps often."""
    floats: KinematicsFloats | None = getattr(chain, "kinematics_floats", None)
    if floats is not None:
        return floats
    return lambda q: _kinematics_from_arrays(chain, q)


def _kinematics_from_arrays(chain: ArmLike, q: list[float]) -> tuple[Floats, Rows, Rows, Rows]:
    angles = np.array(q, dtype=np.float64)
    pose = chain.fk(angles)
    jp, jw = chain.jacobians(angles)
    position = np.asarray(pose.position, dtype=np.float64).tolist()
    rotation = np.asarray(pose.rotation, dtype=np.float64).tolist()
    return position, rotation, jp.tolist(), jw.tolist()


#: Joints of the arm chain the arm SMS drives (the hand's position) and the wrist SMS
#: drives (the hand's orientation: forearm rotation and the two wrist joints).
POSITION_JOINTS = slice(0, 4)
ORIENTATION_JOINTS = slice(4, 7)


@dataclass(frozen=True)
class Mimic:
    """Joint `joint` follows `source`: q[joint] = multiplier * q[source] + offset."""

    joint: int
    source: int
    multiplier: float
    offset: float = 0.0


@dataclass(frozen=True)
class HandChain:
    """The 20 finger joints of one hand (finger-major), their limits and couplings."""

    lower: Array
    upper: Array
    rest: Array
    mimic: tuple[Mimic, ...]

    def __post_init__(self) -> None:
        for name in ("lower", "upper", "rest"):
            if np.shape(getattr(self, name)) != (20,):
                raise ControlError(f"hand chain {name} must hold 20 angles")
        if np.any(self.lower > self.upper):
            raise ControlError("hand chain has a joint with lower limit above upper")
        for m in self.mimic:
            if not (0 <= m.joint < 20 and 0 <= m.source < 20):
                raise ControlError(f"hand chain mimic {m} names a joint outside 0..19")

    def couple(self, q: Array) -> None:
        """Set every mimic joint from its source, in place."""
        for m in self.mimic:
            q[m.joint] = m.multiplier * q[m.source] + m.offset
