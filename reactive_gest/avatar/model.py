"""The avatar: the shipped URDF loaded, scaled to a body height, with named frames.

``joint_names`` is every revolute joint (mimic joints included) in the order the URDF
lists them; the shipped file lists the right arm (7), the right hand (20), the left arm
(7), then the left hand (20). Each hand's joints are finger-major (thumb, index, middle,
ring, little) and, per finger, abduction, flexion1, flexion2, flexion3 (the mimic).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cache, cached_property
from importlib import resources
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .arm import ArmChain
from .arm_chain import SIDES, Side, arm_geometry
from .body import Body
from .errors import AvatarError
from .readonly import ReadOnly
from .tree import KinematicTree
from .urdf import Mimic, UrdfModel, parse_urdf, read_urdf

Arr = NDArray[np.float64]

SHIPPED_URDF = "signer.urdf"
MAX_POSES = 10_000  # poses per frame_poses call: each costs about 10 kB of results
FINGERS = ("thumb", "index", "middle", "ring", "little")
FINGER_JOINTS = ("abduction", "flexion1", "flexion2", "flexion3")
BODY_LOCATIONS = (
    "head", "ear", "eye", "nose", "mouth", "chin", "forehead", "temple", "top_head",
    "cheek", "shoulder", "chest", "arm", "elbow", "forearm", "wrist", "hand",
)  # fmt: skip
PAIRED = ("ear", "eye", "temple", "cheek", "shoulder", "arm", "elbow", "forearm", "wrist", "hand")
#: Arm rest posture in chain order (flexion, abduction, rotation, elbow, forearm, wrist x2):
#: hanging beside the body, slightly away from it, the elbow a little bent.
REST_ARM = (0.0, math.radians(5.0), 0.0, math.radians(10.0), 0.0, 0.0, 0.0)


def location_frame_names() -> tuple[str, ...]:
    """Frame names of the body locations: ``chin``, ``ear_left``, ``ear_right``, ..."""
    out: list[str] = []
    for name in BODY_LOCATIONS:
        out.extend((f"{name}_left", f"{name}_right") if name in PAIRED else (name,))
    return (*out, "sign_space_origin")


class Avatar(ReadOnly):
    """The body model; read-only, built once per (height, dominant, file)."""

    def __init__(self, model: UrdfModel, height: float, dominant: Side) -> None:
        if not (0.5 <= height <= 2.5) or not math.isfinite(height):
            raise AvatarError(f"height {height} m is outside 0.5 to 2.5 m")
        if dominant not in SIDES:
            raise AvatarError(f"dominant hand {dominant!r} is not 'left' or 'right'")
        self.source = model.source
        self.height = height
        self.dominant: Side = dominant
        unscaled = KinematicTree(model, 1.0)
        if "top_head" not in unscaled.index:
            raise AvatarError(f"{model.source}: the avatar has no link 'top_head'")
        top = unscaled.poses(np.zeros((1, len(unscaled.joints))))[1][0, unscaled.index["top_head"]]
        if top[2] <= 0.0:
            raise AvatarError(f"{model.source}: link 'top_head' is not above the ground")
        self.file_height = float(top[2])
        self.scale = height / self.file_height
        self.tree = KinematicTree(model, self.scale)
        self.joint_names: tuple[str, ...] = self.tree.joint_names
        self.frame_names: tuple[str, ...] = tuple(link.name for link in self.tree.links)
        #: Index in frame_names of each frame's parent (-1 for the root ``base``).
        self.frame_parents: tuple[int, ...] = tuple(link.parent for link in self.tree.links)
        self.q_min: Arr = np.array([j.lower for j in self.tree.joints])
        self.q_max: Arr = np.array([j.upper for j in self.tree.joints])
        self.mimic: dict[str, Mimic] = {
            j.name: j.mimic for j in self.tree.joints if j.mimic is not None
        }
        self.boxes = {name: size * self.scale for name, size in model.boxes.items()}
        self.spheres = {name: radius * self.scale for name, radius in model.spheres.items()}
        missing = [n for n in location_frame_names() if n not in self.tree.index]
        if missing:
            raise AvatarError(f"{model.source}: the avatar has no link {missing[0]!r}")
        self._index = {name: i for i, name in enumerate(self.joint_names)}
        self._arms = {side: self._make_arm(side) for side in SIDES}
        for array in (self.q_min, self.q_max):
            array.setflags(write=False)
        self._seal()

    def _make_arm(self, side: Side) -> ArmChain:
        return ArmChain(arm_geometry(self.tree, side, self.source), np.array(REST_ARM))

    # ---- joints ---------------------------------------------------------------------

    @cached_property
    def body(self) -> Body:
        """The solid body: the torso's box and the cranium's sphere."""
        return Body(self)

    def arm(self, side: Side) -> ArmChain:
        """The 7-joint chain of one arm."""
        if side not in self._arms:
            raise AvatarError(f"side {side!r} is not 'left' or 'right'")
        return self._arms[side]

    def arm_indices(self, side: Side) -> tuple[int, ...]:
        """Indices in joint_names of the arm's 7 joints, in chain order."""
        return tuple(self._index[n] for n in self.arm(side).joint_names)

    def hand_joint_names(self, side: Side) -> tuple[str, ...]:
        """The hand's 20 joints, finger-major, mimic joints included."""
        self.arm(side)
        names = tuple(f"{side}_{f}_{j}" for f in FINGERS for j in FINGER_JOINTS)
        for name in names:
            if name not in self._index:
                raise AvatarError(f"{self.source}: the avatar has no joint {name!r}")
        return names

    def hand_indices(self, side: Side) -> tuple[int, ...]:
        """Indices in joint_names of the hand's 20 joints."""
        return tuple(self._index[n] for n in self.hand_joint_names(side))

    def joint_index(self, name: str) -> int:
        """Index of one joint in joint_names."""
        if name not in self._index:
            raise AvatarError(f"{self.source}: unknown joint {name!r}")
        return self._index[name]

    def apply_mimic(self, q: Arr) -> Arr:
        """q with every mimic joint set from its source (works on (J,) and (N, J))."""
        out = np.array(q, dtype=np.float64)
        dst, src, mult, off = self._mimic_arrays
        if dst.size:  # one pass: no source is itself a mimic joint (checked when built)
            out[..., dst] = mult * out[..., src] + off
        return out

    @cached_property
    def _mimic_arrays(self) -> tuple[NDArray[np.intp], NDArray[np.intp], Arr, Arr]:
        dst = [self._index[name] for name in self.mimic]
        src = [self._index[m.source] for m in self.mimic.values()]
        if set(dst) & set(src):
            raise AvatarError(f"{self.source}: a mimic joint follows another mimic joint")
        mult = [m.multiplier for m in self.mimic.values()]
        off = [m.offset for m in self.mimic.values()]
        return (np.array(dst, dtype=np.intp), np.array(src, dtype=np.intp),
                np.array(mult, dtype=np.float64), np.array(off, dtype=np.float64))  # fmt: skip

    @cached_property
    def rest_q(self) -> Arr:
        """Rest posture: arms hanging beside the body, hands relaxed."""
        from .hand import REST_HAND

        q = np.clip(np.zeros(len(self.joint_names)), self.q_min, self.q_max)
        for side in SIDES:
            q[list(self.arm_indices(side))] = self.arm(side).rest
            q[list(self.hand_indices(side))] = REST_HAND
        q = self.apply_mimic(q)
        q.setflags(write=False)
        return q

    # ---- frames ---------------------------------------------------------------------

    def frame_index(self, name: str) -> int:
        """Index of one frame in frame_names; an unknown name is an AvatarError."""
        if name not in self.tree.index:
            raise AvatarError(f"{self.source}: unknown frame {name!r}")
        return self.tree.index[name]

    def frame_poses(self, q: Arr) -> tuple[Arr, Arr]:
        """World rotations (N, P, 3, 3) and positions (N, P, 3) of every frame, q (N, J)."""
        q = np.asarray(q, dtype=np.float64)
        if q.ndim != 2 or q.shape[1] != len(self.joint_names):
            raise AvatarError(f"q has shape {q.shape}, expected (N, {len(self.joint_names)})")
        if q.shape[0] > MAX_POSES:
            raise AvatarError(f"{q.shape[0]} poses in one call; at most {MAX_POSES} (split them)")
        return self.tree.poses(q)

    def frame_points(self, q: Arr, rotations_of: Sequence[str] = ()) -> tuple[Arr, Arr]:
        """World positions (N, P, 3) of every frame and rotations (N, K, 3, 3) of the
        frames named in ``rotations_of``, for any number N of poses q (N, J)."""
        q = np.asarray(q, dtype=np.float64)
        if q.ndim != 2 or q.shape[1] != len(self.joint_names):
            raise AvatarError(f"q has shape {q.shape}, expected (N, {len(self.joint_names)})")
        return self.tree.points(q, [self.frame_index(name) for name in rotations_of])

    def frame_positions(self, q: Arr) -> Arr:
        """World positions of every frame: (P, 3) for q (J,), (N, P, 3) for q (N, J)."""
        q = np.asarray(q, dtype=np.float64)
        single = q.ndim == 1
        _, pos = self.frame_poses(q[None, :] if single else q)
        return pos[0] if single else pos

    @cached_property
    def location_names(self) -> tuple[str, ...]:
        """Body-location frames (``chin``, ``ear_left``, ...) and ``sign_space_origin``."""
        return location_frame_names()

    @cached_property
    def locations(self) -> Arr:
        """(L, 3) positions of location_names in the rest pose."""
        pos = self.frame_positions(self.rest_q)
        out = pos[[self.tree.index[n] for n in self.location_names]]
        out.setflags(write=False)
        return np.asarray(out)


def _shipped_text() -> str:
    return resources.files(__package__).joinpath(SHIPPED_URDF).read_text(encoding="utf-8")


@cache
def _load_cached(height: float, dominant: Side) -> Avatar:
    return Avatar(parse_urdf(_shipped_text(), SHIPPED_URDF), height, dominant)


def load_avatar(height: float = 1.75, dominant: Side = "right", urdf: Path | None = None) -> Avatar:
    """The avatar for a body height (m) and dominant hand, from the shipped URDF or ``urdf``."""
    if urdf is None:
        return _load_cached(float(height), dominant)
    return Avatar(read_urdf(Path(urdf)), float(height), dominant)


def shipped_urdf_text() -> str:
    """The text of the shipped URDF (written for 1.75 m)."""
    return _shipped_text()
