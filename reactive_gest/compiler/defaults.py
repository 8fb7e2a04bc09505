"""Accuracy radii and coarticulation windows the compiler gives each kind of target.

QSL has no numbers, so these are the engine's: a pointing must end within 2 cm (a
finger-width, the paper's "accuracy sphere"), a contact within 6 mm (the palm's movement
ends where it enters the sphere: a wider one would stop the hand short of the skin), the
via points of smooth primitives are
looser and flow into the next target (window > 0), the points of sharp primitives and
line ends are taken one by one (window 0). docs/compiler.md lists them.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TargetDefaults:
    """Accuracies (m or rad) and coarticulation windows tau (s) per kind of target."""

    end_accuracy: float = 0.02
    contact_accuracy: float = 0.006
    via_accuracy: float = 0.04
    via_window: float = 0.12
    sharp_accuracy: float = 0.025
    orientation_accuracy: float = 0.12
    configuration_accuracy: float = 0.06


DEFAULTS = TargetDefaults()
