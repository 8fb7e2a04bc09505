"""The synthetic signer as one lit triangle mesh, posed from the avatar's frame positions.

Each part (a limb segment, a joint, a phalanx, the palm, the head) is a unit template
placed by one affine map computed from frame positions, so posing the whole character is
a few batched numpy products: about 10k vertices in well under a millisecond's worth of
Python per part group. The mesh's topology and colours never change; only vertices and
normals do, which is what a renderer can update cheaply.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from numpy.typing import NDArray

from reactive_gest.avatar import Avatar

from . import shapes
from .body import BodyLayout, body_layout

Arr = NDArray[np.float64]
#: Base colours, dark enough that the legacy renderer's bright Phong lights do not saturate.
SKIN = (0.62, 0.45, 0.34)
SHIRT = (0.14, 0.22, 0.42)
DARK = (0.05, 0.04, 0.04)
#: Radii (m, for a 1.75 m signer) of the phalanges from the base, per finger.
FINGER_RADII = {
    "thumb": (0.0105, 0.0088, 0.0080, 0.0075),
    "index": (0.0074, 0.0068, 0.0062, 0.0060),
    "middle": (0.0076, 0.0070, 0.0064, 0.0060),
    "ring": (0.0070, 0.0065, 0.0060, 0.0056),
    "little": (0.0062, 0.0057, 0.0053, 0.0050),
}
UPPER_ARM, FOREARM, WRIST = 0.043, 0.032, 0.022
#: The palm's outline in its own coordinates: s across (little -0.5, index +0.5),
#: u from the wrist (0) to the knuckles (1).
PALM_OUTLINE = np.array(
    [[-0.38, -0.08], [0.38, -0.08], [0.58, 0.5], [0.56, 1.02], [-0.56, 1.02], [-0.58, 0.5]]
)


@dataclass(frozen=True)
class PosedMesh:
    """One pose of the character: vertices and unit normals (V, 3)."""

    vertices: Arr
    normals: Arr


class Character:
    """The character of one avatar; ``pose(positions)`` gives its mesh for frame positions."""

    def __init__(self, avatar: Avatar) -> None:
        self.avatar = avatar
        self.layout: BodyLayout = body_layout(avatar)
        self._sphere, self._cyl = shapes.sphere(), shapes.cylinder()
        self._palm = shapes.prism(PALM_OUTLINE)
        self._spheres: list[tuple[int, float, tuple[float, float, float]]] = []
        self._bones: list[tuple[int, int, float, tuple[float, float, float]]] = []
        self._plan()
        self._sphere_scale = np.eye(3) * np.array([r for _, r, _ in self._spheres])[:, None, None]
        self._bone_from = np.array([x[0] for x in self._bones])
        self._bone_to = np.array([x[1] for x in self._bones])
        self._bone_r = np.array([x[2] for x in self._bones])
        parts = (
            [(self._sphere, c) for _, _, c in self._spheres]
            + [(self._cyl, c) for *_, c in self._bones]
            + [(self._palm, SKIN)] * 2
            + [(self._sphere, SKIN), (self._cyl, SHIRT), (self._sphere, SHIRT)]
            + [(self._sphere, SHIRT), (self._cyl, SKIN)]
        )
        self.parts = len(parts)
        #: what each part is made of: its template and colour
        self.part_shapes: tuple[tuple[shapes.Template, tuple[float, float, float]], ...] = tuple(
            parts
        )
        lay, names = self.layout, avatar.frame_names
        trunk = ("head", "torso", "shoulders", "hips", "neck")
        #: the frame each part hangs on (index into the avatar's frames), and its name
        self.part_frames = np.array(
            [i for i, _, _ in self._spheres]
            + [a for a, *_ in self._bones]
            + [hand.wrist for hand in lay.hands]
            + [lay.torso] * len(trunk),
            dtype=np.intp,
        )
        head = lay.head
        trunk_inputs = (lay.torso, *lay.shoulders, head["top_head"], head["chin"],
                        head["cranium"], head["ear_left"], head["ear_right"])  # fmt: skip
        #: the frames each part's map is made from (its own frame among them)
        self.part_inputs: tuple[tuple[int, ...], ...] = (
            *((i,) for i, _, _ in self._spheres),
            *((a, b) for a, b, *_ in self._bones),
            *((h.wrist, h.fingers[1][0], h.fingers[4][0]) for h in lay.hands),
            *(trunk_inputs,) * len(trunk),
        )
        self.part_names: tuple[str, ...] = (
            *(f"{names[i]}:ball" for i, _, _ in self._spheres),
            *(f"{names[a]}>{names[b]}" for a, b, *_ in self._bones),
            *(f"{hand.side}_palm:palm" for hand in lay.hands),
            *trunk,
        )
        sizes = [len(t.vertices) for t, _ in parts]
        # runs of consecutive parts sharing a template: posed with one batched product each
        self._runs: list[tuple[int, int, shapes.Template]] = []
        for k, (template, _) in enumerate(parts):
            if self._runs and self._runs[-1][2] is template:
                self._runs[-1] = (self._runs[-1][0], k + 1, template)
            else:
                self._runs.append((k, k + 1, template))
        offsets = np.cumsum([0, *sizes[:-1]])
        self.triangles = np.concatenate(
            [t.triangles + o for (t, _), o in zip(parts, offsets, strict=True)]
        )
        self.colors: Arr = np.repeat(np.array([c for _, c in parts], dtype=np.float64), sizes, 0)

    def _plan(self) -> None:
        lay, s = self.layout, self.layout.scale
        for arm in lay.arms:
            radii = [UPPER_ARM, FOREARM]
            joints = [UPPER_ARM, FOREARM * 1.1, WRIST]
            for k, i in enumerate(arm):
                self._spheres.append((i, joints[min(k, 2)] * s, SHIRT))
            for k, (a, b) in enumerate(pairwise(arm)):
                self._bones.append((a, b, radii[min(k, 1)] * s, SHIRT))
        for hand in lay.hands:
            for name, chain in zip(FINGER_RADII, hand.fingers, strict=True):
                radii = FINGER_RADII[name][: len(chain) - 1]
                for k, (a, b) in enumerate(pairwise(chain)):
                    self._bones.append((a, b, radii[k] * s, SKIN))
                    self._spheres.append((a, radii[k] * s, SKIN))
                self._spheres.append((chain[-1], radii[-1] * s, SKIN))
        for eye in ("eye_left", "eye_right"):
            self._spheres.append((lay.head[eye], 0.011 * s, DARK))
        self._spheres.append((lay.head["nose"], 0.016 * s, SKIN))

    # ---- posing ---------------------------------------------------------------------------

    def pose_q(self, q: Arr) -> PosedMesh:
        """The mesh for joint angles ``q`` (J,) of the avatar."""
        rot, pos = self.avatar.frame_poses(np.asarray(q, dtype=np.float64)[None])
        return self.pose(rot[0], pos[0])

    def pose(self, rot: Arr, pos: Arr) -> PosedMesh:
        """The mesh for the avatar's frame rotations ``rot`` (P, 3, 3) and positions (P, 3)."""
        return self._apply(*self.world_maps(rot, pos))

    def world_maps(self, rot: Arr, pos: Arr) -> tuple[Arr, Arr]:
        """Each part's affine map (K, 3, 3), (K, 3) in the avatar frame."""
        a, b = self.local_maps(rot, pos)
        r, o = rot[self.part_frames], pos[self.part_frames]
        return r @ a, o + np.einsum("kij,kj->ki", r, b)

    def local_maps(
        self, rot: Arr, pos: Arr, parts: NDArray[np.intp] | None = None
    ) -> tuple[Arr, Arr]:
        """Each part's affine map (K, 3, 3), (K, 3) in the frame it hangs on
        (``part_frames``): a rotation times a scale, so a part that moves with its frame
        has one map for every pose. ``parts`` (indices) computes only those, in that order."""
        want = np.arange(self.parts) if parts is None else np.asarray(parts, dtype=np.intp)
        a = np.empty((len(want), 3, 3))
        b = np.empty((len(want), 3))
        k, m = len(self._spheres), len(self._bones)
        spheres = want < k
        a[spheres], b[spheres] = self._sphere_scale[want[spheres]], 0.0
        bones = (want >= k) & (want < k + m)
        if bones.any():
            j = want[bones] - k
            base = rot[self._bone_from[j]]
            to = np.einsum("kji,kj->ki", base, pos[self._bone_to[j]] - pos[self._bone_from[j]])
            r = self._bone_r[j]
            a[bones], b[bones] = _segments(np.zeros_like(to), to, r, r)
        for side, hand in enumerate(self.layout.hands):
            palm = want == k + m + side
            if palm.any():
                local = (pos - pos[hand.wrist]) @ rot[hand.wrist]
                a[palm], b[palm] = _palm_map(local, hand.wrist, hand.fingers, self.layout.scale)
        trunk = want >= k + m + len(self.layout.hands)
        if trunk.any():
            torso = self.layout.torso
            ta, tb = self._trunk((pos - pos[torso]) @ rot[torso])
            first = k + m + len(self.layout.hands)
            a[trunk], b[trunk] = ta[want[trunk] - first], tb[want[trunk] - first]
        return a, b

    def _trunk(self, p: Arr) -> tuple[Arr, Arr]:
        """Head ellipsoid, torso (cylinder, shoulder and hip caps), neck."""
        lay, h = self.layout, self.layout.head
        left, right = p[lay.shoulders[0]], p[lay.shoulders[1]]
        x = _unit(right - left)
        z = _unit(p[h["top_head"]] - p[lay.torso])
        z = _unit(z - x * (z @ x))
        y = np.cross(z, x)
        frame = np.column_stack([x, y, z])
        w, d, ht = lay.torso_box
        centre = p[lay.torso]
        top, bottom = centre + z * ht / 2, centre - z * ht / 2
        mid = (p[h["top_head"]] + p[h["chin"]]) / 2
        head_c = p[h["cranium"]] + z * ((mid - p[h["cranium"]]) @ z) - y * 0.012 * lay.scale
        head_r = np.array(
            [np.linalg.norm(p[h["ear_left"]] - p[h["ear_right"]]) / 2 + 0.006 * lay.scale,
             0.105 * lay.scale, np.linalg.norm(p[h["top_head"]] - p[h["chin"]]) / 2],
        )  # fmt: skip
        cap = np.array([w / 2, d / 2, 0.07 * lay.scale])
        neck = np.array([0.045 * lay.scale])
        neck_m, neck_t = _segments(
            top[None], (p[h["chin"]] - y * 0.05 * lay.scale)[None], neck, neck
        )
        mats = [
            frame * head_r,
            frame * np.array([w / 2, d / 2, ht]),
            frame * cap,
            frame * (cap * [0.92, 1.0, 1.0]),
            neck_m[0],
        ]
        centres = [head_c, centre, top - z * 0.01 * lay.scale, bottom, neck_t[0]]
        return np.array(mats), np.array(centres)

    def _apply(self, a: Arr, b: Arr) -> PosedMesh:
        normal_maps = np.linalg.inv(a).transpose(0, 2, 1)
        vs, ns = [], []
        for start, end, t in self._runs:
            vs.append((a[start:end] @ t.vertices.T).transpose(0, 2, 1) + b[start:end, None, :])
            ns.append((normal_maps[start:end] @ t.normals.T).transpose(0, 2, 1))
        v = np.concatenate([x.reshape(-1, 3) for x in vs])
        n = np.concatenate([x.reshape(-1, 3) for x in ns])
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
        return PosedMesh(v, n)


def _unit(v: Arr) -> Arr:
    return np.asarray(v / max(float(np.linalg.norm(v)), 1e-12))


def _segments(pa: Arr, pb: Arr, ra: Arr, rb: Arr) -> tuple[Arr, Arr]:
    """Affine maps taking the unit cylinder onto segments pa -> pb (radius ra ~ rb)."""
    d = pb - pa
    length = np.maximum(np.linalg.norm(d, axis=1), 1e-9)
    u = d / length[:, None]
    u = np.where(u[:, 2:3] < 0.0, -u, u)  # rotate from +z or -z, whichever is nearer
    c = u[:, 2]
    vx, vy = -u[:, 1], u[:, 0]  # z x u
    kx = np.zeros((len(u), 3, 3))
    kx[:, 0, 2], kx[:, 1, 2], kx[:, 2, 0], kx[:, 2, 1] = vy, -vx, -vy, vx
    rot = np.eye(3) + kx + (kx @ kx) / (1.0 + c)[:, None, None]
    radius = (ra + rb) / 2
    scale = np.stack([radius, radius, length], axis=1)
    return rot * scale[:, None, :], (pa + pb) / 2


def _palm_map(
    p: Arr, wrist: int, fingers: tuple[tuple[int, ...], ...], s: float
) -> tuple[Arr, Arr]:
    """The affine map of the palm prism: u from the wrist to the knuckles' midpoint, s
    across them (little -> index, square to u)."""
    w, index, little = p[wrist], p[fingers[1][0]], p[fingers[4][0]]
    along = (index + little) / 2 - w
    across = index - little
    # across made square to along: the map is a rotation times a scale, as every part's is
    across = across - along * (across @ along) / max(float(along @ along), 1e-18)
    normal = _unit(np.cross(across, along))
    return np.column_stack([across, along, normal * 0.013 * s]), w
