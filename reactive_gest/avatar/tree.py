"""Forward kinematics of every frame of the avatar, vectorised over many poses.

The tree is flattened at load time into links in parent-before-child order, each with
its fixed origin and, for a revolute joint, its axis and its index in ``q``; a pose
is then a plain loop over links with numpy doing all poses at once.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from .urdf import JointSpec, UrdfModel

Arr = NDArray[np.float64]
Index = NDArray[np.intp]
#: Poses per pass of `points`: a chunk's intermediate rotations stay in the cache.
POSE_CHUNK = 256
#: A level of `points`: the level's links, their parents and translations, then the
#: links whose rotation is needed (those with children, and those asked for), with
#: their parents, fixed rotations, turn terms and angle indices.
_PrunedLevel = tuple[Index, Index, Arr, Index, Index, Arr, Arr, Arr, Index]
#: A level of `poses`: its links, their parents, fixed rotations, translations, turn
#: terms and angle indices.
_Level = tuple[Index, Index, Arr, Arr, Arr, Arr, Index]


@dataclass(frozen=True)
class TreeLink:
    """One link: where its frame sits on its parent's, and what moves it."""

    name: str
    parent: int  # index into the flattened links, -1 for the root
    rotation: Arr  # fixed part of the joint that carries this link
    translation: Arr
    axis: Arr
    q_index: int  # index into q of the joint carrying this link, -1 if fixed


def _skew(axis: Arr) -> Arr:
    """The cross-product matrix of ``axis``: rotations about it are I + sin K + (1-cos) K^2."""
    x, y, z = axis
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


class KinematicTree:
    """The avatar's links as a flat parent-before-child list, and their world poses."""

    def __init__(self, model: UrdfModel, scale: float) -> None:
        self.joints: tuple[JointSpec, ...] = tuple(j for j in model.joints if j.kind != "fixed")
        self.joint_names = tuple(j.name for j in self.joints)
        q_index = {name: i for i, name in enumerate(self.joint_names)}
        by_child = {j.child: j for j in model.joints}
        children: dict[str, list[str]] = {}
        for j in model.joints:
            children.setdefault(j.parent, []).append(j.child)
        root = next(link for link in model.links if link not in by_child)
        order = [root]
        for name in order:  # breadth first: parents before children
            order.extend(children.get(name, ()))
        index = {name: i for i, name in enumerate(order)}
        links = [TreeLink(root, -1, np.eye(3), np.zeros(3), np.zeros(3), -1)]
        for name in order[1:]:
            j = by_child[name]
            links.append(
                TreeLink(
                    name,
                    index[j.parent],
                    j.rotation,
                    j.translation * scale,
                    j.axis,
                    q_index.get(j.name, -1),
                )
            )
        self.links = tuple(links)
        self.index = index
        self.joint_by_name = {j.name: j for j in self.joints}
        self._stacked = self._levels()
        self._pruned: dict[tuple[int, ...], list[_PrunedLevel]] = {}
        self._below_cache: dict[
            tuple[int, tuple[int, ...]], tuple[list[tuple[Index, Index, Index, Arr]], int, Index]
        ] = {}
        #: (L, J) 0/1: whether joint j is on link l's path from the root (moves it).
        self._moved_by = np.zeros((len(self.links), len(self.joints)), dtype=np.int64)
        for i, link in enumerate(self.links[1:], start=1):
            self._moved_by[i] = self._moved_by[link.parent]
            if link.q_index >= 0:
                self._moved_by[i, link.q_index] = 1

    def chain(self, link: str) -> list[TreeLink]:
        """The links from the root's first child down to ``link``, in order."""
        out: list[TreeLink] = []
        i = self.index[link]
        while i > 0:
            out.append(self.links[i])
            i = self.links[i].parent
        return out[::-1]

    def _levels(self) -> list[_Level]:
        """Links grouped by depth, with their fixed parts stacked, for poses()."""
        depth = [0] * len(self.links)
        for i, link in enumerate(self.links[1:], start=1):
            depth[i] = depth[link.parent] + 1
        levels: list[_Level] = []
        fixed_q = len(self.joints)  # fixed links read an extra, always-zero angle
        for d in range(1, max(depth) + 1):
            idx = [i for i in range(len(self.links)) if depth[i] == d]
            links = [self.links[i] for i in idx]
            k = np.array([_skew(link.axis) for link in links])
            fixed = np.array([link.rotation for link in links])
            levels.append(
                (
                    np.array(idx, dtype=np.intp),
                    np.array([link.parent for link in links], dtype=np.intp),
                    fixed,
                    np.array([link.translation for link in links]),
                    fixed @ k,  # the joint's turn folded into the fixed rotation:
                    fixed @ (k @ k),  # fixed @ (I + s K + (1 - c) K^2), no product per pose
                    np.array(
                        [link.q_index if link.q_index >= 0 else fixed_q for link in links],
                        dtype=np.intp,
                    ),
                )
            )
        return levels

    def poses(self, q: Arr) -> tuple[Arr, Arr]:
        """World rotations (N, P, 3, 3) and positions (N, P, 3) of every link for q (N, J).

        Links of one depth are done together, so the cost is per tree level, not per link.
        """
        n = q.shape[0]
        qx = np.concatenate([q, np.zeros((n, 1))], axis=1)
        rot = np.empty((n, len(self.links), 3, 3))
        pos = np.empty((n, len(self.links), 3))
        rot[:, 0] = np.eye(3)
        pos[:, 0] = 0.0
        for idx, parents, fixed, trans, fk, fk2, q_idx in self._stacked:
            angles = qx[:, q_idx][:, :, None, None]
            local = fixed + np.sin(angles) * fk + (1.0 - np.cos(angles)) * fk2
            r_parent = rot[:, parents]
            pos[:, idx] = pos[:, parents] + np.einsum("nlij,lj->nli", r_parent, trans)
            rot[:, idx] = r_parent @ local
        return rot, pos

    def local_rotations(self, q: Arr) -> Arr:
        """Each link's rotation in its parent's frame (N, P, 3, 3) for q (N, J): the fixed
        part of its joint turned by the joint's angle (the root's is the identity)."""
        idx, fixed, fk, fk2, q_idx = self._every_link
        qx = np.concatenate([q, np.zeros((q.shape[0], 1))], axis=1)
        angles = qx[:, q_idx][:, :, None, None]
        out = np.empty((q.shape[0], len(self.links), 3, 3))
        out[:, 0] = np.eye(3)
        out[:, idx] = fixed + np.sin(angles) * fk + (1.0 - np.cos(angles)) * fk2
        return out

    @cached_property
    def _every_link(self) -> tuple[Index, Arr, Arr, Arr, Index]:
        """The levels' stacked joints as one stack (every link but the root)."""
        levels = self._stacked
        return (
            np.concatenate([lv[0] for lv in levels]),
            np.concatenate([lv[2] for lv in levels]),
            np.concatenate([lv[4] for lv in levels]),
            np.concatenate([lv[5] for lv in levels]),
            np.concatenate([lv[6] for lv in levels]),
        )

    def relative_points(
        self, q: Arr, base: int, links: Sequence[int], local: Arr | None = None
    ) -> Arr:
        """Positions (N, K, 3) of ``links`` in the frame of ``base`` (their ancestor, or
        one of them), for q (N, J): the joints between them only, not the whole tree.
        ``local``: `local_rotations(q)`, when the caller has it already."""
        local = self.local_rotations(q) if local is None else local
        n = q.shape[0]
        steps, slots, at = self._below(base, tuple(links))
        pos = np.zeros((n, slots, 3))
        rot = np.empty((n, slots, 3, 3))
        rot[:, 0] = np.eye(3)
        for here, parents, idx, trans in steps:  # a level of the links below base at a time
            turn = rot[:, parents]
            pos[:, here] = pos[:, parents] + np.einsum("nlij,lj->nli", turn, trans)
            rot[:, here] = turn @ local[:, idx]
        return pos[:, at]

    def _below(
        self, base: int, links: tuple[int, ...]
    ) -> tuple[list[tuple[Index, Index, Index, Arr]], int, Index]:
        """The links between ``base`` and ``links`` by their depth below base, each level
        as (its slots, its parents' slots, its link indices, its translations); the number
        of slots (base is slot 0); and each of ``links``' slot. Kept per question."""
        key = (base, links)
        if key not in self._below_cache:
            slot = {base: 0}
            levels: dict[int, list[int]] = {}
            for link in links:
                for depth, i in enumerate(self._path_below(base, link)):
                    if i not in slot:
                        slot[i] = len(slot)
                        levels.setdefault(depth, []).append(i)
            steps = [
                (
                    np.array([slot[i] for i in level]),
                    np.array([slot[self.links[i].parent] for i in level]),
                    np.array(level),
                    np.array([self.links[i].translation for i in level]),
                )
                for _, level in sorted(levels.items())
            ]
            self._below_cache[key] = (steps, len(slot), np.array([slot[i] for i in links]))
        return self._below_cache[key]

    def _path_below(self, base: int, link: int) -> list[int]:
        """The links from just below ``base`` down to ``link``; raises if ``base`` is not
        ``link`` or an ancestor of it."""
        path: list[int] = []
        while link != base:
            if link <= 0:
                raise ValueError(f"link {base} is not an ancestor of the link asked for")
            path.append(link)
            link = self.links[link].parent
        return path[::-1]

    def points(self, q: Arr, rotations_of: Sequence[int] = ()) -> tuple[Arr, Arr]:
        """World positions (N, P, 3) of every link, and world rotations (N, K, 3, 3) of the
        links ``rotations_of``, for q (N, J): what `poses` gives, bit for bit, for any N
        and at a fraction of its cost. The poses go in chunks (a chunk's rotations stay in
        the cache), a leaf's rotation is computed only where asked, and a link that no
        joint of the N poses moves (its own and its ancestors' angles the same in every
        pose: the resting arm of a one-handed sign, the head) only once.
        """
        n, links = q.shape[0], len(self.links)
        keep = tuple(rotations_of)
        levels = self._levels_for(keep)
        pos = np.empty((n, links, 3))
        out = np.empty((n, len(keep), 3, 3))
        if n == 0:
            return pos, out
        varies = np.any(q != q[0], axis=0)
        moves: NDArray[np.bool_] = (self._moved_by @ varies) > 0
        if moves.all():
            still_rot = still_pos = None
        else:  # every link once, at the first pose: the still links' poses for all
            still_rot, still_pos = np.empty((1, links, 3, 3)), np.empty((1, links, 3))
            still_rot[:, 0], still_pos[:, 0] = np.eye(3), 0.0
            self._chunk_points(q[:1], levels, still_rot, still_pos)
            levels = [_moving(level, moves) for level in levels]
        scratch = np.empty((min(n, POSE_CHUNK), links, 3, 3))
        for start in range(0, n, POSE_CHUNK):
            end = min(start + POSE_CHUNK, n)
            rot, p = scratch[: end - start], pos[start:end]
            if still_rot is None or still_pos is None:
                rot[:, 0] = np.eye(3)
                p[:, 0] = 0.0
            else:
                rot[:] = still_rot
                p[:] = still_pos
            self._chunk_points(q[start:end], levels, rot, p)
            out[start:end] = rot[:, keep]
        return pos, out

    @staticmethod
    def _chunk_points(q: Arr, levels: list[_PrunedLevel], rot: Arr, pos: Arr) -> None:
        """Fill the links of ``levels`` into ``rot`` (n, L, 3, 3) and ``pos`` (n, L, 3)
        for q (n, J), their parents' poses already there."""
        qx = np.concatenate([q, np.zeros((q.shape[0], 1))], axis=1)
        for idx, parents, trans, turned, above, fixed, fk, fk2, q_idx in levels:
            if len(idx):
                pos[:, idx] = pos[:, parents] + np.einsum("nlij,lj->nli", rot[:, parents], trans)
            if len(turned):
                angles = qx[:, q_idx][:, :, None, None]
                local = fixed + np.sin(angles) * fk + (1.0 - np.cos(angles)) * fk2
                rot[:, turned] = rot[:, above] @ local

    def _levels_for(self, keep: tuple[int, ...]) -> list[_PrunedLevel]:
        cached = self._pruned.get(keep)
        if cached is None:
            needed = set(keep) | {link.parent for link in self.links[1:]}
            cached = []
            for idx, parents, fixed, trans, fk, fk2, q_idx in self._stacked:
                sel = np.array([i in needed for i in idx.tolist()], dtype=bool)
                cached.append(
                    (
                        idx,
                        parents,
                        trans,
                        idx[sel],
                        parents[sel],
                        fixed[sel],
                        fk[sel],
                        fk2[sel],
                        q_idx[sel],
                    )
                )
            if len(self._pruned) < 16:
                self._pruned[keep] = cached
        return cached


def _moving(level: _PrunedLevel, moves: NDArray[np.bool_]) -> _PrunedLevel:
    """The part of a level that some pose moves."""
    idx, parents, trans, turned, above, fixed, fk, fk2, q_idx = level
    p, r = moves[idx], moves[turned]
    return (idx[p], parents[p], trans[p], turned[r], above[r], fixed[r], fk[r], fk2[r], q_idx[r])
