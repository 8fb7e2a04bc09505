"""How long the SMS take, for the compiler's estimates: fits measured on the SMS themselves.

Every fit is T = a + b log2(2A/W), A the distance (m) or angle (rad) to cover, W the
target's accuracy radius, and was measured by `reactive-gest laws` on the default
avatar at 100 Hz (see docs/motion-model.md); tests/control re-measure a few movements
and check these constants still hold within 10%. Rerun the experiment and update the
constants whenever the loops' parameters change.

A target the chain is already within takes no time. Via points of a coarticulated
sequence are not fitted: the SMS schedules them itself (eq. 2's t_j), so `via_time` is
that schedule (a segment's share of the sequence's beat).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .bell import BellParams
from .sequence import SequenceParams


@dataclass(frozen=True)
class FittsFit:
    """T = a + b log2(2A/W) (s, s/bit)."""

    a: float
    b: float

    def time(self, amount: float, accuracy: float, tempo: float = 1.0) -> float:
        """At `tempo` (`params.at_tempo`) the slope is b / tempo."""
        if not (amount > accuracy > 0.0):
            return 0.0
        return self.a + self.b / tempo * math.log2(2.0 * amount / accuracy)


#: Pointing with the arm SMS: 48 movements, D 0.1-0.4 m, W 0.5-4 cm, r = 0.999.
POINTING = FittsFit(a=0.1300, b=0.1047)
#: The wrist SMS turning the hand: 12 rotations, 0.3-1.4 rad, W 0.03-0.12 rad, r = 0.999.
ORIENTATION = FittsFit(a=0.1300, b=0.1049)
#: The finger SMS: 12 configuration changes, 0.2-1.0 rad, W 0.03-0.12 rad, r = 0.9996.
CONFIGURATION = FittsFit(a=0.1359, b=0.1022)

_BELL = BellParams()
_SEQ = SequenceParams()


def movement_time(
    distance_m: float, accuracy_m: float, lengthening: float = 1.0, tempo: float = 1.0
) -> float:
    """Seconds for the arm SMS to bring the palm from rest into a sphere `distance_m` away;
    `lengthening`: how much longer than the bell's time scale for that distance the
    movement was planned (`ArmSms`: a joint-space path longer than the straight line, or
    one whose palm would otherwise exceed its top speed)."""
    return POINTING.time(distance_m, accuracy_m, tempo) * lengthening


def via_time(distance_m: float, accuracy_m: float, tempo: float = 1.0) -> float:
    """Seconds the SMS schedules for one segment of a coarticulated sequence."""
    if not accuracy_m > 0.0:
        return 0.0
    bits = math.log2(max(2.0 * distance_m / accuracy_m, 1.0))
    scale = max(_BELL.t0 + bits / (_BELL.capacity * tempo), _BELL.min_time)
    return _SEQ.segment_factor * scale


def orientation_time(angle_rad: float, accuracy_rad: float, tempo: float = 1.0) -> float:
    """Seconds for the wrist SMS to turn the hand by `angle_rad` to within `accuracy_rad`."""
    return ORIENTATION.time(angle_rad, accuracy_rad, tempo)


def configuration_time(
    max_angle_change_rad: float, accuracy_rad: float, tempo: float = 1.0
) -> float:
    """Seconds for the finger SMS to change a hand shape whose largest joint change is given."""
    return CONFIGURATION.time(max_angle_change_rad, accuracy_rad, tempo)
