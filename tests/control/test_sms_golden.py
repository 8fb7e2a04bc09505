"""The loops' trajectories and events against a golden run recorded before they were
rewritten for speed: the optimised step must give the same motion to 1e-9.

Two scenarios on the whole body: every chain inside a long coarticulated sequence (what
the benchmark times), and discrete targets (one out of reach, relative and absolute wrist
turns, a hand retargeted mid-movement). Regenerate only on a deliberate change of the
motion: `python tests/control/test_sms_golden.py`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from reactive_gest.avatar import load_avatar, metacarpus_direction, palm_normal
from reactive_gest.control.avatar_sms import SIDES, AvatarSms
from reactive_gest.control.targets import ConfigurationTarget, OrientationTarget, PositionTarget

GOLDEN = Path(__file__).parent / "golden"
DT = 0.01
EVERY = 5
_ARM = ("shoulder_flexion", "shoulder_abduction", "shoulder_rotation", "elbow_flexion")


def _ring(side: str, n: int, turns: float) -> list[PositionTarget]:
    sign = 1.0 if side == "right" else -1.0
    out = []
    for a in np.linspace(0.0, 2 * turns * math.pi, n):
        p = (0.15 * sign + 0.1 * math.cos(a), 0.35, 1.25 + 0.1 * math.sin(a))
        out.append(PositionTarget(p, 0.03, 0.12))
    return out


def _busy(body: AvatarSms) -> None:
    for side in SIDES:
        sign = 1.0 if side == "right" else -1.0
        body.set_targets(f"{side}-arm", _ring(side, 64, 8.0), True)
        palms = ((0.0, 0.0, -1.0), (-sign, 0.0, 0.0))
        turn = [
            OrientationTarget(palms[k % 2], (0.0, 1.0, 0.0), "absolute", 0.05, 0.12)
            for k in range(40)
        ]
        body.set_targets(f"{side}-wrist", turn, True)
        hand = body.hands[side].q
        shape = [ConfigurationTarget(tuple(hand + 0.4 * (k % 2)), 0.05, 0.12) for k in range(40)]
        body.set_targets(f"{side}-hand", shape, True)


def _discrete(body: AvatarSms) -> None:
    body.set_targets(
        "right-arm",
        [
            PositionTarget((0.25, 0.35, 1.25), 0.02),
            PositionTarget((0.9, 0.9, 1.3), 0.02),
            PositionTarget((0.1, 0.3, 1.1), 0.01),
        ],
        False,
    )
    body.set_targets("left-arm", _ring("left", 8, 1.0), True)
    body.set_targets(
        "right-wrist",
        [
            OrientationTarget((0.0, 0.0, -1.0), (0.0, 1.0, 0.0), "relative", 0.05),
            OrientationTarget((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), "relative", 0.05),
        ],
        False,
    )
    body.set_targets(
        "left-wrist",
        [
            OrientationTarget((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), "absolute", 0.05),
            OrientationTarget((0.0, 0.0, -1.0), (0.0, 1.0, 0.0), "absolute", 0.05),
        ],
        False,
    )
    for side in SIDES:
        hand = body.hands[side].q
        body.set_targets(f"{side}-hand", [ConfigurationTarget(tuple(hand + 0.5), 0.05)], False)


def _run(scenario: str) -> tuple[np.ndarray, list[list[Any]]]:
    body = AvatarSms(load_avatar(), palm_normal, metacarpus_direction)
    (_busy if scenario == "busy" else _discrete)(body)
    rows, events = [], []
    for k in range(400):
        if scenario == "discrete" and k == 60:  # the hands change their mind mid-way
            for side in SIDES:
                hand = body.hands[side].q
                body.set_targets(
                    f"{side}-hand", [ConfigurationTarget(tuple(hand - 0.2), 0.02)], False
                )
        for chain, e in body.step(DT):
            events.append([chain, e.kind, e.index, e.t, e.error])
        if k % EVERY == 0:
            rows.append(body.q)
    return np.array(rows), events


def _check(scenario: str, strained: float = 1e-9) -> None:
    """Same motion to 1e-9; `strained` for the right arm's position joints, which the
    discrete scenario stretches towards a target out of reach: there the damped solve is
    ill-conditioned and amplifies round-off (an operation order changed by one rounding
    moves them by about 1e-9 there, and by 2e-15 in the busy scenario)."""
    q, events = _run(scenario)
    want = np.load(GOLDEN / f"sms_{scenario}_q.npy")
    want_events = json.loads((GOLDEN / f"sms_{scenario}_events.json").read_text())
    assert q.shape == want.shape
    names = load_avatar().joint_names
    arm = [names.index(f"right_{j}") for j in _ARM]
    gap = np.abs(q - want)
    assert float(np.max(gap[:, arm])) <= strained
    gap[:, arm] = 0.0
    assert float(np.max(gap)) <= 1e-9
    assert [e[:3] for e in events] == [e[:3] for e in want_events]
    for got, ref in zip(events, want_events, strict=True):
        assert math.isclose(got[3], ref[3], abs_tol=1e-9)
        assert math.isclose(got[4], ref[4], abs_tol=1e-9)


def test_coarticulated_whole_body_moves_as_recorded() -> None:
    _check("busy")


def test_discrete_targets_move_and_report_as_recorded() -> None:
    _check("discrete", strained=1e-7)


if __name__ == "__main__":
    for name in ("busy", "discrete"):
        q, ev = _run(name)
        np.save(GOLDEN / f"sms_{name}_q.npy", q)
        (GOLDEN / f"sms_{name}_events.json").write_text(json.dumps(ev))
        print(name, q.shape, len(ev), {e[1] for e in ev})
