"""The compiler's `TimingModel` on the control loops' own Fitts fits."""

from __future__ import annotations

from ..control import timing


class SmsTiming:
    """Durations as `reactive_gest.control.timing` measured them on the SMS."""

    def movement_time(self, distance: float, accuracy: float) -> float:
        return timing.movement_time(distance, accuracy)

    def via_time(self, distance: float, accuracy: float) -> float:
        return timing.via_time(distance, accuracy)

    def orientation_time(self, angle: float, accuracy: float) -> float:
        return timing.orientation_time(angle, accuracy)

    def configuration_time(self, max_angle_change: float, accuracy: float) -> float:
        return timing.configuration_time(max_angle_change, accuracy)
