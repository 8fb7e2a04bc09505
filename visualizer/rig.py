"""The character as a tree of nodes: the avatar's frames, and each part hanging on one.

This is the one description of the signer outside the renderer, shared by the glTF export
(`gltf.py`) and the web viewer's live stream (`web/`): node i < P is the avatar's frame i
(named as it, under its parent frame), node P + k is the character's part k (its mesh),
under the frame it hangs on. A node's transform is translation, rotation and scale in
its parent's frame (glTF's TRS), in metres and the avatar's axes (z up, +y in front of
the signer); the viewer of the file turns them to its own axes at the root.

Which of those values the joints can change is read off the avatar once, by posing it
at rest and in a few random postures within its limits (a seeded generator, so the same
avatar always gives the same channels): a value that stays put across them moves with
no joint, is stored once, and is neither animated nor streamed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from reactive_gest.avatar import Avatar

from .character import Character

Arr = NDArray[np.float64]
Path_ = Literal["translation", "rotation", "scale"]
#: Width of each kind of value: a translation (x, y, z), a unit quaternion (x, y, z, w),
#: a scale (x, y, z).
WIDTH: dict[Path_, int] = {"translation": 3, "rotation": 4, "scale": 3}
#: Postures besides rest that decide which values move; their values moving less than
#: this (m, or in a rotation's matrix) count as still.
_PROBES = 4
_STILL = 1e-9
#: Poses turned to node values at a time (bounds the memory of one step).
_CHUNK = 2000


@dataclass(frozen=True)
class Channel:
    """One value a pose changes: node index and which of its TRS."""

    node: int
    path: Path_


@dataclass(frozen=True)
class NodeValues:
    """Every node's TRS for N poses: translation (N, M, 3), rotation (N, M, 4) as
    (x, y, z, w) unit quaternions, scale (N, M, 3)."""

    translation: Arr
    rotation: Arr
    scale: Arr

    def of(self, channel: Channel) -> Arr:
        """(N, width) values of one channel."""
        return np.asarray(getattr(self, channel.path)[:, channel.node])


class Rig:
    """The node tree of one avatar's character, and its node values for any poses."""

    def __init__(self, avatar: Avatar) -> None:
        self.avatar = avatar
        self.character = Character(avatar)
        ch = self.character
        self.frames = len(avatar.frame_names)
        self.names: tuple[str, ...] = (*avatar.frame_names, *ch.part_names)
        #: each node's parent node, -1 for the root frame
        self.parents = np.concatenate(
            [np.asarray(avatar.frame_parents, dtype=np.intp), ch.part_frames]
        )
        #: each frame's place in its parent's frame (the root's: the origin)
        self._offsets = np.array([link.translation for link in avatar.tree.links])
        self.channels: tuple[Channel, ...] = self._moving()
        #: the nodes that have a channel, ascending: all `stream` computes
        self._streamed = np.unique([c.node for c in self.channels]).astype(np.intp)
        self._stream_batches = _batches(self._groups())
        self._stream_columns = self._columns()

    @property
    def nodes(self) -> int:
        return len(self.names)

    def values(self, q: Arr, nodes: NDArray[np.intp] | None = None) -> NodeValues:
        """The TRS of every node (or of ``nodes``, ascending indices, in that order) for
        joint angles ``q`` (N, J)."""
        q = np.asarray(q, dtype=np.float64)
        which = np.arange(self.nodes) if nodes is None else np.asarray(nodes, dtype=np.intp)
        parts = [self._values(q[s : s + _CHUNK], which) for s in range(0, len(q), _CHUNK)]
        return NodeValues(*(np.concatenate([getattr(p, k) for p in parts]) for k in WIDTH))

    def rest(self) -> NodeValues:
        """The node values of the rest pose (one pose)."""
        return self.values(self.avatar.rest_q[None])

    def stream(self, q: Arr) -> NDArray[np.float32]:
        """The moving values of poses ``q`` (N, J), channel after channel: (N, C)."""
        v = self._stream_values(np.asarray(q, dtype=np.float64))
        n = len(v.rotation)
        flat = np.concatenate(
            [v.translation.reshape(n, -1), v.rotation.reshape(n, -1), v.scale.reshape(n, -1)],
            axis=1,
        )
        return flat[:, self._stream_columns].astype(np.float32)

    def _columns(self) -> NDArray[np.intp]:
        """Where each channel's numbers sit in the streamed nodes' values laid flat
        (translations, then rotations, then scales, node after node)."""
        at = {int(node): k for k, node in enumerate(self._streamed)}
        m = len(self._streamed)
        start = {"translation": 0, "rotation": 3 * m, "scale": 7 * m}
        return np.concatenate(
            [start[c.path] + at[c.node] * WIDTH[c.path] + np.arange(WIDTH[c.path])
             for c in self.channels]
        ).astype(np.intp)  # fmt: skip

    @property
    def stream_width(self) -> int:
        """Numbers per pose in `stream`."""
        return sum(WIDTH[c.path] for c in self.channels)

    def _values(self, q: Arr, nodes: NDArray[np.intp]) -> NodeValues:
        p = self.frames
        frames, parts = nodes[nodes < p], nodes[nodes >= p] - p
        a, b = np.empty((len(q), len(parts), 3, 3)), np.empty((len(q), len(parts), 3))
        if len(parts):
            rot, pos = self.avatar.frame_poses(q)
            for i in range(len(q)):
                a[i], b[i] = self.character.local_maps(rot[i], pos[i], parts)
        return self._node_values(q, frames, self.avatar.tree.local_rotations(q), a, b)

    def _stream_values(self, q: Arr) -> NodeValues:
        """`values` of the streamed nodes, a pose's way: each moving part made from its
        inputs' places in its own frame (the few joints between them), not from the whole
        body's forward kinematics."""
        tree = self.avatar.tree
        n, p = len(q), self.frames
        local = tree.local_rotations(q)
        here = np.broadcast_to(np.eye(3), (p, 3, 3))  # each group's own frame: identity
        done, maps, offsets = [], [], []
        for groups in self._stream_batches:
            parts = np.concatenate([g[1] for g in groups])
            done += parts.tolist()
            pos = np.zeros((n, p, 3))
            for base, _, inputs in groups:  # each in its own frame: no input is shared
                pos[:, inputs] = tree.relative_points(q, base, inputs, local)
            a, b = np.empty((n, len(parts), 3, 3)), np.empty((n, len(parts), 3))
            for i in range(n):
                a[i], b[i] = self.character.local_maps(here, pos[i], parts)
            maps.append(a)
            offsets.append(b)
        order = np.argsort(done)  # the parts ascending, as the nodes are
        a = np.concatenate(maps, axis=1)[:, order] if maps else np.empty((n, 0, 3, 3))
        b = np.concatenate(offsets, axis=1)[:, order] if offsets else np.empty((n, 0, 3))
        return self._node_values(q, self._streamed[self._streamed < p], local, a, b)

    def _node_values(
        self, q: Arr, frames: NDArray[np.intp], local: Arr, a: Arr, b: Arr
    ) -> NodeValues:
        """The TRS of ``frames`` (from the tree's local rotations ``local``) and then of
        parts whose local maps are ``a`` (N, K, 3, 3), ``b`` (N, K, 3)."""
        n = len(q)
        scale = np.linalg.norm(a, axis=2)  # each map is a rotation times a scale
        return NodeValues(
            # a frame in its parent's: its joint's turn, and where it sits (no joint slides)
            translation=np.concatenate(
                [np.broadcast_to(self._offsets[frames], (n, len(frames), 3)), b], axis=1
            ),
            rotation=quaternions(
                np.concatenate([local[:, frames], a / scale[:, :, None, :]], axis=1)
            ),
            scale=np.concatenate([np.ones((n, len(frames), 3)), scale], axis=1),
        )

    def _groups(self) -> list[_Group]:
        """The streamed parts by the frame they hang on: (frame, parts, their inputs)."""
        ch = self.character
        parts = self._streamed[self._streamed >= self.frames] - self.frames
        out = []
        for base in np.unique(ch.part_frames[parts]):
            mine = parts[ch.part_frames[parts] == base]
            inputs = sorted({int(base), *(i for k in mine for i in ch.part_inputs[k])})
            out.append((int(base), mine, inputs))
        return out

    def _moving(self) -> tuple[Channel, ...]:
        avatar = self.avatar
        rng = np.random.default_rng(0)
        lo, hi = avatar.q_min, avatar.q_max
        probes = [avatar.apply_mimic(lo + rng.random(len(lo)) * (hi - lo)) for _ in range(_PROBES)]
        values = self.values(np.stack([avatar.rest_q, *probes]))
        rotation = matrices(values.rotation)
        out: list[Channel] = []
        for node in range(self.nodes):
            for path in WIDTH:
                v = rotation[:, node] if path == "rotation" else getattr(values, path)[:, node]
                if np.abs(v - v[0]).max() > _STILL:
                    out.append(Channel(node, path))
        return tuple(out)


_Group = tuple[int, NDArray[np.intp], list[int]]


def _batches(groups: list[_Group]) -> list[list[_Group]]:
    """Groups gathered into batches whose inputs are disjoint: a batch's parts are made
    in one call, each group's inputs placed in its own frame."""
    batches: list[list[_Group]] = []
    used: list[set[int]] = []
    for group in groups:
        for batch, seen in zip(batches, used, strict=True):
            if seen.isdisjoint(group[2]):
                batch.append(group)
                seen.update(group[2])
                break
        else:
            batches.append([group])
            used.append(set(group[2]))
    return batches


def quaternions(r: Arr) -> Arr:
    """Unit quaternions (..., 4) as (x, y, z, w), w >= 0, of rotation matrices (..., 3, 3)."""
    m = r.reshape(-1, 3, 3)
    t = np.einsum("kii->k", m)
    diag = np.stack([m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]], axis=1)
    # from whichever of w, x, y, z is largest (Shepperd): no division by a small number
    big = np.argmax(np.column_stack([t, diag]), axis=1)
    q = np.empty((len(m), 4))
    for case in range(4):
        sel = big == case
        if not sel.any():
            continue
        s = m[sel]
        tt = t[sel]
        if case == 0:
            w = np.sqrt(np.maximum(1.0 + tt, 1e-30)) / 2
            x, y, z = ((s[:, 2, 1] - s[:, 1, 2]), (s[:, 0, 2] - s[:, 2, 0]),
                       (s[:, 1, 0] - s[:, 0, 1])) / (4 * w)  # fmt: skip
        else:
            i = case - 1
            j, k = (i + 1) % 3, (i + 2) % 3
            e = np.empty((int(sel.sum()), 3))
            e[:, i] = np.sqrt(np.maximum(1.0 + 2 * s[:, i, i] - tt, 1e-30)) / 2
            e[:, j] = (s[:, j, i] + s[:, i, j]) / (4 * e[:, i])
            e[:, k] = (s[:, k, i] + s[:, i, k]) / (4 * e[:, i])
            w = (s[:, k, j] - s[:, j, k]) / (4 * e[:, i])
            x, y, z = e[:, 0], e[:, 1], e[:, 2]
        q[sel] = np.column_stack([x, y, z, w])
    q *= np.where(q[:, 3:4] < 0, -1.0, 1.0)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q.reshape(*r.shape[:-2], 4)


def matrices(q: Arr) -> Arr:
    """Rotation matrices (..., 3, 3) of unit quaternions (..., 4) as (x, y, z, w)."""
    x, y, z, w = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )
