"""Unit template meshes (numpy only) that the character places with one affine map each.

Templates are small so that a whole character is about 10k vertices: cheap to move every
frame, detailed enough to read fingers in a 480-pixel frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Arr = NDArray[np.float64]
Tri = NDArray[np.int32]


@dataclass(frozen=True)
class Template:
    """A mesh in its own unit frame: vertices, outward normals, triangles."""

    vertices: Arr
    normals: Arr
    triangles: Tri


def sphere(rings: int = 8, segments: int = 12) -> Template:
    """Unit sphere (radius 1) as a UV mesh."""
    theta = np.linspace(0.0, np.pi, rings + 1)
    phi = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    st, ct = np.sin(theta)[:, None], np.cos(theta)[:, None]
    z = np.broadcast_to(ct, (rings + 1, segments))
    v = np.stack([st * np.cos(phi), st * np.sin(phi), z], axis=-1).reshape(-1, 3)
    tris = []
    for r in range(rings):
        for s in range(segments):
            a, b = r * segments + s, r * segments + (s + 1) % segments
            c, d = a + segments, b + segments
            if r > 0:
                tris.append((a, c, b))
            if r < rings - 1:
                tris.append((b, c, d))
    return Template(v, v.copy(), np.array(tris, dtype=np.int32))


def cylinder(segments: int = 12) -> Template:
    """Side of a unit cylinder: radius 1, axis z, from z = -0.5 to z = 0.5 (no caps)."""
    phi = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    ring = np.stack([np.cos(phi), np.sin(phi), np.zeros_like(phi)], axis=-1)
    half = np.array([0.0, 0.0, 0.5])
    v = np.concatenate([ring - half, ring + half])
    n = np.concatenate([ring, ring])
    tris = []
    for s in range(segments):
        a, b = s, (s + 1) % segments
        tris += [(a, b, a + segments), (b, b + segments, a + segments)]
    return Template(v, n, np.array(tris, dtype=np.int32))


def prism(outline: Arr) -> Template:
    """A flat prism: the convex polygon ``outline`` (K, 2) in x-y, z from -1 to 1.

    Every face has its own vertices so the slab is shaded flat, like a palm seen edge on.
    """
    k = len(outline)
    top = np.column_stack([outline, np.ones(k)])
    bottom = np.column_stack([outline, -np.ones(k)])
    verts, norms, tris = [top, bottom], [np.tile([0.0, 0.0, 1.0], (k, 1))], []
    norms.append(np.tile([0.0, 0.0, -1.0], (k, 1)))
    tris += [(0, i, i + 1) for i in range(1, k - 1)]
    tris += [(k, k + i + 1, k + i) for i in range(1, k - 1)]
    base = 2 * k
    for i in range(k):
        j = (i + 1) % k
        quad = np.array([bottom[i], bottom[j], top[j], top[i]])
        edge = outline[j] - outline[i]
        normal = np.array([edge[1], -edge[0], 0.0]) / np.hypot(*edge)
        verts.append(quad)
        norms.append(np.tile(normal, (4, 1)))
        tris += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
        base += 4
    return Template(np.concatenate(verts), np.concatenate(norms), np.array(tris, dtype=np.int32))
