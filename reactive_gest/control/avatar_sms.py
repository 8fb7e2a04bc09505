"""The whole upper body's control loops: two arms, two wrists, two hands (ten fingers).

`AvatarSms` steps every SMS of the avatar on one clock: each arm as a `Limb` (its arm and
wrist loops on one forward kinematics), both hands as one `Hands`. It is what the laws
experiments and the benchmark drive; the runtime steps the same `Limb` and `Hands` in a
task per arm and per hand instead.

Chains are named as in the score: `left-arm`, `right-arm`, `left-wrist`,
`right-wrist`, `left-hand`, `right-hand`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Literal, Protocol, TypeAlias, TypeVar

import numpy as np
import numpy.typing as npt

from .chain import HandChain, Mimic
from .errors import ControlError
from .hand import Hands, HandSms
from .limb import Limb
from .params import ArmParams, HandParams, WristParams, at_tempo
from .rotation import DirectionOf
from .targets import ConfigurationTarget, OrientationTarget, PositionTarget, SmsEvent

Array = npt.NDArray[np.float64]
Side: TypeAlias = Literal["left", "right"]
SIDES: tuple[Side, Side] = ("left", "right")
Target: TypeAlias = PositionTarget | OrientationTarget | ConfigurationTarget
_T = TypeVar("_T")


class AvatarLike(Protocol):
    """What is used of the avatar model (reactive_gest.avatar.Avatar)."""

    @property
    def joint_names(self) -> tuple[str, ...]: ...

    @property
    def q_min(self) -> Array: ...

    @property
    def q_max(self) -> Array: ...

    @property
    def rest_q(self) -> Array: ...

    def arm(self, side: Side) -> Any: ...

    def arm_indices(self, side: Side) -> tuple[int, ...]: ...

    def hand_indices(self, side: Side) -> tuple[int, ...]: ...


def hand_chain(avatar: AvatarLike, side: Side) -> HandChain:
    """The 20 finger joints of one side, with the URDF's mimic couplings."""
    idx = list(avatar.hand_indices(side))
    names = [avatar.joint_names[i] for i in idx]
    local = {name: k for k, name in enumerate(names)}
    mimic: dict[str, Any] = getattr(avatar, "mimic", {})
    couplings = tuple(
        Mimic(local[name], local[m.source], float(m.multiplier), float(m.offset))
        for name, m in mimic.items()
        if name in local and m.source in local
    )
    lower = np.asarray(avatar.q_min, dtype=np.float64)[idx]
    upper = np.asarray(avatar.q_max, dtype=np.float64)[idx]
    rest = np.asarray(avatar.rest_q, dtype=np.float64)[idx]
    return HandChain(lower, upper, rest, couplings)


@dataclass(frozen=True)
class AvatarParams:
    """Parameters of every loop of the body."""

    arm: ArmParams = field(default_factory=ArmParams)
    wrist: WristParams = field(default_factory=WristParams)
    hand: HandParams = field(default_factory=HandParams)

    def at_tempo(self, tempo: float) -> AvatarParams:
        """Every loop `tempo` times as fast in the information it moves: each bell's
        capacity (bits/s) scaled, so Fitts' slope is divided by `tempo` and the laws
        hold (docs/motion-model.md, "Tempo")."""
        return AvatarParams(
            self.arm.at_tempo(tempo),
            replace(self.wrist, loop=at_tempo(self.wrist.loop, tempo)),
            replace(self.hand, loop=at_tempo(self.hand.loop, tempo)),
        )


class AvatarSms:
    """Every SMS of the avatar, stepped together on its own clock; `q` is the avatar's
    full joint vector."""

    def __init__(
        self,
        avatar: AvatarLike,
        palm_normal: DirectionOf,
        metacarpus: DirectionOf,
        params: AvatarParams | None = None,
        q0: Array | None = None,
    ) -> None:
        p = params or AvatarParams()
        q = np.array(avatar.rest_q if q0 is None else q0, dtype=np.float64)
        if q.shape != (len(avatar.joint_names),):
            raise ControlError(f"avatar posture must hold {len(avatar.joint_names)} angles")
        self._q = q
        self._arm_idx = {s: np.array(avatar.arm_indices(s)) for s in SIDES}
        self._hand_idx = {s: np.array(avatar.hand_indices(s)) for s in SIDES}
        self.limbs = {
            s: Limb(avatar.arm(s), palm_normal, metacarpus, p.arm, p.wrist, q[self._arm_idx[s]])
            for s in SIDES
        }
        self.hands = {
            s: HandSms(hand_chain(avatar, s), p.hand, q[self._hand_idx[s]]) for s in SIDES
        }
        self._hands = Hands([self.hands[s] for s in SIDES])
        #: per side, in the order of SIDES: the limb and its chains' names
        self._sides = [(self.limbs[s], (f"{s}-arm", f"{s}-wrist", f"{s}-hand")) for s in SIDES]
        self._t = 0.0

    @property
    def t(self) -> float:
        return self._t

    @property
    def q(self) -> Array:
        """The avatar's joint vector (in `avatar.joint_names` order) after the last step."""
        for s in SIDES:
            self._q[self._arm_idx[s]] = self.limbs[s].q
            self._q[self._hand_idx[s]] = self.hands[s].q
        return self._q.copy()

    @property
    def idle(self) -> bool:
        limbs = all(limb.idle for limb in self.limbs.values())
        return limbs and all(h.idle for h in self.hands.values())

    def set_targets(self, chain: str, targets: Sequence[Target], coarticulated: bool) -> None:
        """Give chain `left-arm` ... `right-hand` a new target sequence, now."""
        side, _, kind = chain.partition("-")
        if side not in SIDES or kind not in ("arm", "wrist", "hand"):
            raise ControlError(f"unknown chain {chain!r} (left|right-arm|wrist|hand)")
        s: Side = "left" if side == "left" else "right"
        t = self._t
        if kind == "arm":
            arm = [_as(PositionTarget, target, chain) for target in targets]
            self.limbs[s].set_arm_targets(arm, coarticulated, t)
        elif kind == "wrist":
            wrist = [_as(OrientationTarget, target, chain) for target in targets]
            self.limbs[s].set_wrist_targets(wrist, coarticulated, t)
        else:
            hand = [_as(ConfigurationTarget, target, chain) for target in targets]
            self.hands[s].set_targets(hand, coarticulated, t)

    def step(self, dt: float) -> list[tuple[str, SmsEvent]]:
        """Advance every loop by dt; the events of this step, tagged with their chain."""
        t = self._t
        out: list[tuple[str, SmsEvent]] = []
        hand_events = self._hands.step(t, dt)  # in the order of SIDES
        for (limb, names), hand in zip(self._sides, hand_events, strict=True):
            arm, wrist = limb.step(t, dt)
            # most steps have no event: no generator made for nothing
            if arm:
                out.extend((names[0], e) for e in arm)
            if wrist:
                out.extend((names[1], e) for e in wrist)
            if hand:
                out.extend((names[2], e) for e in hand)
        self._t += dt
        return out


def _as(kind: type[_T], target: object, chain: str) -> _T:
    if not isinstance(target, kind):
        raise ControlError(f"{chain} takes {kind.__name__}s, got a {type(target).__name__}")
    return target
