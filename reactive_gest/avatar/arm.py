"""One arm as a 7-joint chain: hand pose and analytic Jacobians, single and batched.

At load time the chain is reduced to, per joint, a fixed offset and rotation from the
previous joint and a rotation about one coordinate axis (a general axis is turned into
z by folding a constant rotation into the neighbouring offsets). The single-pose form
then runs on plain floats, which for 7 joints is several times faster than numpy's
per-call overhead; the batched form runs the same recurrence on (N, 3) columns.

The hand frame (``{side}_palm``): origin at the palm centre, x along the metacarpus
(wrist to knuckles), z out of the palm, y = z x x (towards the little finger on the right
hand, towards the thumb on the left: the hands are mirror images, the frame stays
right-handed).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .arm_chain import ARM_JOINTS, ArmGeometry, Side, Step
from .errors import AvatarError
from .readonly import ReadOnly

Arr = NDArray[np.float64]
#: One joint of the chain for the float kinematics: its fixed rotation (row-major 9, or
#: None), its translation (3), whether it moves the joint, the axis (0, 1, 2) and sign.
_Step = tuple[tuple[float, ...] | None, float, float, float, bool, int, float]


def _float_step(step: Step) -> _Step:
    tx, ty, tz = step.translation.tolist()
    rotation = None if step.rotation is None else tuple(step.rotation.ravel().tolist())
    return (rotation, tx, ty, tz, bool(np.any(step.translation)), step.axis, step.sign)


Floats = tuple[float, ...]
#: Three rows of a matrix, in plain floats.
Rows = Sequence[Floats]


@dataclass(frozen=True)
class HandPose:
    """Palm centre (3,) and hand frame (3, 3), columns = hand axes in the world.

    From the batched forms the arrays carry a leading N: (N, 3) and (N, 3, 3).
    """

    position: Arr
    rotation: Arr


def palm_normal(rotation: Arr) -> Arr:
    """Unit vector out of the palm (the hand frame's z), for (3, 3) or (N, 3, 3)."""
    return np.asarray(rotation[..., :, 2])


def metacarpus_direction(rotation: Arr) -> Arr:
    """Unit vector from the wrist to the knuckles (the hand frame's x)."""
    return np.asarray(rotation[..., :, 0])


class ArmChain(ReadOnly):
    """One arm of the avatar: 7 joints from the shoulder to the palm centre."""

    def __init__(self, geometry: ArmGeometry, rest: Arr) -> None:
        g = geometry
        self.side: Side = g.side
        self.joint_names: tuple[str, ...] = g.joint_names
        self.lower: Arr = g.lower.copy()
        self.upper: Arr = g.upper.copy()
        self.rest: Arr = np.clip(np.asarray(rest, dtype=np.float64), g.lower, g.upper)
        self.shoulder: Arr = g.shoulder.copy()
        for array in (self.lower, self.upper, self.rest, self.shoulder):
            array.setflags(write=False)
        self.upper_arm_length = g.upper_arm_length
        self.forearm_length = g.forearm_length
        self.hand_length = g.hand_length  # wrist centre to palm centre
        self.reach = self.upper_arm_length + self.forearm_length + self.hand_length
        self._g = g
        self._steps = [_float_step(s) for s in g.steps]
        self._end_t = tuple(g.end_translation.tolist())
        self._end_r = tuple(g.end_rotation.ravel().tolist())
        self._seal()

    # ---- single pose, plain floats ---------------------------------------------------

    def _forward(self, q: list[float]) -> tuple[tuple[float, ...], list[tuple[float, ...]]]:
        """Hand rotation (row-major 9) and palm centre, and per joint its (position, axis)."""
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0
        px = py = pz = 0.0
        joints: list[tuple[float, ...]] = []
        cos, sin = math.cos, math.sin
        for (fr, tx, ty, tz, moved, kind, sign), angle in zip(self._steps, q, strict=False):
            if moved:
                px, py, pz = (
                    px + r00 * tx + r01 * ty + r02 * tz,
                    py + r10 * tx + r11 * ty + r12 * tz,
                    pz + r20 * tx + r21 * ty + r22 * tz,
                )
            if fr is not None:
                f00, f01, f02, f10, f11, f12, f20, f21, f22 = fr
                r00, r01, r02, r10, r11, r12, r20, r21, r22 = (
                    r00 * f00 + r01 * f10 + r02 * f20, r00 * f01 + r01 * f11 + r02 * f21,
                    r00 * f02 + r01 * f12 + r02 * f22, r10 * f00 + r11 * f10 + r12 * f20,
                    r10 * f01 + r11 * f11 + r12 * f21, r10 * f02 + r11 * f12 + r12 * f22,
                    r20 * f00 + r21 * f10 + r22 * f20, r20 * f01 + r21 * f11 + r22 * f21,
                    r20 * f02 + r21 * f12 + r22 * f22,
                )  # fmt: skip
            turn = sign * angle
            c, s = cos(turn), sin(turn)
            if kind == 0:  # R <- R Rx: columns y, z turn
                r01, r02, r11, r12, r21, r22 = (
                    r01 * c + r02 * s, r02 * c - r01 * s, r11 * c + r12 * s,
                    r12 * c - r11 * s, r21 * c + r22 * s, r22 * c - r21 * s,
                )  # fmt: skip
                joints.append((px, py, pz, sign * r00, sign * r10, sign * r20))
            elif kind == 1:  # R <- R Ry: columns z, x turn
                r02, r00, r12, r10, r22, r20 = (
                    r02 * c + r00 * s, r00 * c - r02 * s, r12 * c + r10 * s,
                    r10 * c - r12 * s, r22 * c + r20 * s, r20 * c - r22 * s,
                )  # fmt: skip
                joints.append((px, py, pz, sign * r01, sign * r11, sign * r21))
            else:  # R <- R Rz: columns x, y turn
                r00, r01, r10, r11, r20, r21 = (
                    r00 * c + r01 * s, r01 * c - r00 * s, r10 * c + r11 * s,
                    r11 * c - r10 * s, r20 * c + r21 * s, r21 * c - r20 * s,
                )  # fmt: skip
                joints.append((px, py, pz, sign * r02, sign * r12, sign * r22))
        if len(joints) == len(self._steps):  # the whole arm: go on to the palm centre
            tx, ty, tz = self._end_t
            px, py, pz = (
                px + r00 * tx + r01 * ty + r02 * tz,
                py + r10 * tx + r11 * ty + r12 * tz,
                pz + r20 * tx + r21 * ty + r22 * tz,
            )
            e = self._end_r
            r00, r01, r02, r10, r11, r12, r20, r21, r22 = (
                r00 * e[0] + r01 * e[3] + r02 * e[6], r00 * e[1] + r01 * e[4] + r02 * e[7],
                r00 * e[2] + r01 * e[5] + r02 * e[8], r10 * e[0] + r11 * e[3] + r12 * e[6],
                r10 * e[1] + r11 * e[4] + r12 * e[7], r10 * e[2] + r11 * e[5] + r12 * e[8],
                r20 * e[0] + r21 * e[3] + r22 * e[6], r20 * e[1] + r21 * e[4] + r22 * e[7],
                r20 * e[2] + r21 * e[5] + r22 * e[8],
            )  # fmt: skip
        return (r00, r01, r02, r10, r11, r12, r20, r21, r22, px, py, pz), joints

    def fk(self, q: Arr) -> HandPose:
        """Palm centre and hand frame for joint angles q (7,)."""
        frame, _ = self._forward(self._angles(q))
        out = np.array(frame)
        return HandPose(out[9:], out[:9].reshape(3, 3))

    def kinematics(self, q: Arr) -> tuple[HandPose, Arr, Arr]:
        """Hand pose and both Jacobians (3, 7) in one pass (what a control step needs)."""
        frame, joints = self._forward(self._angles(q))
        ex, ey, ez = frame[9:]
        flat = list(frame)
        for px, py, pz, wx, wy, wz in joints:
            dx, dy, dz = ex - px, ey - py, ez - pz
            flat += (wy * dz - wz * dy, wz * dx - wx * dz, wx * dy - wy * dx, wx, wy, wz)
        out = np.array(flat)
        jac = out[12:].reshape(7, 6).T
        return HandPose(out[9:12], out[:9].reshape(3, 3)), jac[:3], jac[3:]

    def kinematics_floats(self, q: list[float]) -> tuple[Floats, Rows, Rows, Rows]:
        """`kinematics` in plain floats for 7 angles given as floats: palm centre, the hand
        frame's rows, the rows of the position and the angular Jacobians (7 columns each).

        For the control loops, which work on floats: no arrays built to be taken apart."""
        frame, joints = self._forward(q)
        ex, ey, ez = frame[9:]
        cols = []
        for px, py, pz, wx, wy, wz in joints:
            dx, dy, dz = ex - px, ey - py, ez - pz
            cols.append((wy * dz - wz * dy, wz * dx - wx * dz, wx * dy - wy * dx, wx, wy, wz))
        if len(cols) != ARM_JOINTS:
            raise AvatarError(f"{self.side} arm: q has {len(q)} angles, expected 7")
        j = list(zip(*cols, strict=True))
        return frame[9:], (frame[0:3], frame[3:6], frame[6:9]), j[0:3], j[3:6]

    def _angles(self, q: Arr) -> list[float]:
        angles: list[float] = np.asarray(q, dtype=np.float64).ravel().tolist()
        if len(angles) != ARM_JOINTS:
            raise AvatarError(f"{self.side} arm: q has {len(angles)} angles, expected 7")
        return angles

    def jacobians(self, q: Arr) -> tuple[Arr, Arr]:
        """Position Jacobian of the palm centre and angular-velocity Jacobian, (3, 7) each."""
        _, jp, jw = self.kinematics(q)
        return jp, jw

    def elbow_position(self, q: Arr) -> Arr:
        """World position of the elbow centre."""
        return self._frame(q, self._g.elbow)

    def wrist_position(self, q: Arr) -> Arr:
        """World position of the wrist centre."""
        return self._frame(q, self._g.wrist)

    def _frame(self, q: Arr, where: tuple[int, Arr]) -> Arr:
        k, offset = where
        frame, _ = self._forward(self._angles(q)[: k + 1])
        out: Arr = np.array(frame[9:]) + np.array(frame[:9]).reshape(3, 3) @ offset
        return out

    # ---- many poses, numpy ----------------------------------------------------------

    def _forward_batch(self, q: Arr) -> tuple[list[Arr], Arr, list[Arr], list[Arr]]:
        n = q.shape[0]
        cols = [np.zeros((n, 3)) for _ in range(3)]
        for k in range(3):
            cols[k][:, k] = 1.0
        p = np.zeros((n, 3))
        ps: list[Arr] = []
        ws: list[Arr] = []
        for i, step in enumerate(self._g.steps):
            t = step.translation
            for k in range(3):
                if t[k] != 0.0:
                    p = p + cols[k] * t[k]
            if step.rotation is not None:
                f = step.rotation
                cols = [cols[0] * f[0, j] + cols[1] * f[1, j] + cols[2] * f[2, j] for j in range(3)]
            a = step.sign * q[:, i : i + 1]
            c, s = np.cos(a), np.sin(a)
            ia, ib = ((1, 2), (2, 0), (0, 1))[step.axis]
            cols[ia], cols[ib] = cols[ia] * c + cols[ib] * s, cols[ib] * c - cols[ia] * s
            ps.append(p)
            ws.append(cols[step.axis] * step.sign)
        return cols, p, ps, ws

    def fk_batch(self, q: Arr) -> HandPose:
        """Palm centres (N, 3) and hand frames (N, 3, 3) for joint angles (N, 7)."""
        cols, p, _, _ = self._forward_batch(np.asarray(q, dtype=np.float64))
        rot = np.stack(cols, axis=2)
        return HandPose(p + rot @ self._g.end_translation, rot @ self._g.end_rotation)

    def kinematics_batch(self, q: Arr) -> tuple[HandPose, Arr, Arr]:
        """Hand poses and Jacobians (N, 3, 7) for joint angles (N, 7)."""
        cols, p, ps, ws = self._forward_batch(np.asarray(q, dtype=np.float64))
        rot = np.stack(cols, axis=2)
        end = p + rot @ self._g.end_translation
        w = np.stack(ws, axis=2)  # (N, 3, 7)
        d = end[:, :, None] - np.stack(ps, axis=2)
        jp = np.empty_like(w)
        jp[:, 0] = w[:, 1] * d[:, 2] - w[:, 2] * d[:, 1]
        jp[:, 1] = w[:, 2] * d[:, 0] - w[:, 0] * d[:, 2]
        jp[:, 2] = w[:, 0] * d[:, 1] - w[:, 1] * d[:, 0]
        return HandPose(end, rot @ self._g.end_rotation), jp, w

    def jacobians_batch(self, q: Arr) -> tuple[Arr, Arr]:
        """Position and angular-velocity Jacobians (N, 3, 7) for joint angles (N, 7)."""
        _, jp, jw = self.kinematics_batch(q)
        return jp, jw

    def clip(self, q: Arr) -> Arr:
        """q brought within the joint limits."""
        return np.clip(q, self.lower, self.upper)
