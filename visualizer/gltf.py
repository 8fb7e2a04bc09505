"""A motion as glTF 2.0 (.glb, or .gltf with its buffer inline), written with pygltflib.

The file holds the character of `rig.py`: a node per avatar frame, named as the frame,
under its parent frame; a node per part of the mesh (joint balls, limb and finger
segments, palms, head, torso) under the frame it hangs on, with one of a few shared
meshes (a unit sphere, cylinder side or palm slab, in its colour) scaled by the node.
It is rigid parts, not a skinned mesh: any glTF reader shows it, and the
frames' world positions are the motion file's points.

The root node ``signer`` turns the avatar's axes (z up, the signer facing +y) into
glTF's (y up, facing +z): (x, y, z) -> (-x, z, y), a rotation. One animation,
``performance``, samples every moving value at each tick of the motion (its own rate,
linear between ticks); its ``extras`` hold the rate, the captions as timed markers and
the named parts (the signs) as spans.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pygltflib as gl
from numpy.typing import NDArray

from ..motion import Motion
from .captions import caption_at, named_spans
from .frames import avatar_for
from .rig import WIDTH, Rig

#: The root's rotation, (x, y, z, w): 180 degrees about (0, 1, 1) / sqrt 2.
TO_GLTF = (0.0, float(np.sqrt(0.5)), float(np.sqrt(0.5)), 0.0)
#: The largest file written: a bound checked before anything is allocated.
MAX_BYTES = 1 << 30
_FLOAT, _USHORT, _UINT = 5126, 5123, 5125
_ARRAY, _ELEMENTS = 34962, 34963


class GltfTooLarge(ValueError):
    """The motion would make a file over MAX_BYTES."""


@dataclass
class _Builder:
    """Buffer views and accessors, packed into one binary blob."""

    doc: gl.GLTF2
    blob: bytearray

    def add(self, data: NDArray[Any], kind: str, target: int | None = None,
            bounds: bool = False) -> int:  # fmt: skip
        """An accessor over ``data`` (float32 or an integer type); its index."""
        while len(self.blob) % 4:
            self.blob.append(0)
        raw = np.ascontiguousarray(data).tobytes()
        self.doc.bufferViews.append(
            gl.BufferView(buffer=0, byteOffset=len(self.blob), byteLength=len(raw), target=target)
        )
        self.blob += raw
        component = {np.float32: _FLOAT, np.uint16: _USHORT, np.uint32: _UINT}[data.dtype.type]
        rows = data.reshape(len(data), -1)
        accessor = gl.Accessor(
            bufferView=len(self.doc.bufferViews) - 1,
            componentType=component,
            count=len(data),
            type=kind,
        )
        if bounds:
            accessor.min = [float(x) for x in rows.min(axis=0)]
            accessor.max = [float(x) for x in rows.max(axis=0)]
        self.doc.accessors.append(accessor)
        return len(self.doc.accessors) - 1


def estimated_bytes(frames: int, rig: Rig) -> int:
    """About how large the file of a motion of ``frames`` ticks is."""
    return frames * (rig.stream_width + 1) * 4 + len(rig.character.colors) * 24 + (1 << 20)


def motion_gltf(motion: Motion, rig: Rig | None = None) -> gl.GLTF2:
    """The glTF document of ``motion`` (its buffer held as binary data)."""
    rig = rig or Rig(avatar_for(motion))
    if estimated_bytes(motion.frames, rig) > MAX_BYTES:
        raise GltfTooLarge(
            f"{motion.source}: {motion.frames} ticks make a glTF file over "
            f"{MAX_BYTES >> 20} MiB; cut the motion shorter"
        )
    doc, build = _character(rig)
    values = rig.values(motion.q)
    for i, node in enumerate(doc.nodes[1:]):
        _set_static(node, values, i)  # the first tick's, for what is not animated
    times = (motion.t - motion.t[0]).astype(np.float32)
    time_accessor = build.add(times, "SCALAR", bounds=True)
    animation = gl.Animation(name="performance", samplers=[], channels=[])
    for channel in rig.channels:
        out = build.add(values.of(channel).astype(np.float32), _kind(channel.path))
        animation.samplers.append(
            gl.AnimationSampler(input=time_accessor, output=out, interpolation="LINEAR")
        )
        animation.channels.append(
            gl.AnimationChannel(
                sampler=len(animation.samplers) - 1,
                target=gl.AnimationChannelTarget(node=channel.node + 1, path=channel.path),
            )
        )
    animation.extras = _markers(motion)
    if animation.channels:
        doc.animations.append(animation)
    doc.scenes[0].extras = {"height": motion.height, "dominant": motion.dominant}
    return _finish(doc, build)


def character_gltf(rig: Rig) -> gl.GLTF2:
    """The character alone at rest (what the web viewer loads and then poses)."""
    doc, build = _character(rig)
    rest = rig.rest()
    for i, node in enumerate(doc.nodes[1:]):
        _set_static(node, rest, i)
    doc.scenes[0].extras = {
        "stream": [{"node": c.node + 1, "path": c.path} for c in rig.channels],
        "height": rig.avatar.height,
    }
    return _finish(doc, build)


def write_gltf(path: Path, motion: Motion) -> None:
    """``motion`` to ``path``: .glb binary, or .gltf with the buffer inline (a data URI)."""
    doc = motion_gltf(motion)
    if path.suffix.lower() == ".gltf":
        doc.convert_buffers(gl.BufferFormat.DATAURI)
        doc.save_json(str(path))
    else:
        doc.save_binary(str(path))


def glb_bytes(doc: gl.GLTF2) -> bytes:
    """A document as the bytes of a .glb file."""
    return b"".join(doc.save_to_bytes())


def _character(rig: Rig) -> tuple[gl.GLTF2, _Builder]:
    ch = rig.character
    doc = gl.GLTF2(asset=gl.Asset(version="2.0", generator="reactive-gest"))
    build = _Builder(doc, bytearray())
    colours: dict[tuple[float, float, float], int] = {}
    meshes: dict[tuple[int, tuple[float, float, float]], int] = {}
    geometry: dict[int, tuple[int, int, int]] = {}
    signer = gl.Node(name="signer", rotation=list(TO_GLTF), children=[1])
    # for a reader comparing with the motion file: its points p are this node's
    # frame, p -> (-x, z, y) in the scene; metres
    signer.extras = {"avatar_to_gltf": [[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]}
    doc.nodes.append(signer)
    for i, name in enumerate(rig.names):
        doc.nodes.append(gl.Node(name=name, children=[]))
        parent = int(rig.parents[i])
        if parent >= 0:
            doc.nodes[parent + 1].children.append(i + 1)
    for k, (template, colour) in enumerate(ch.part_shapes):
        if id(template) not in geometry:
            geometry[id(template)] = (
                build.add(template.vertices.astype(np.float32), "VEC3", _ARRAY, bounds=True),
                build.add(template.normals.astype(np.float32), "VEC3", _ARRAY),
                build.add(_indices(template.triangles), "SCALAR", _ELEMENTS),
            )
        if colour not in colours:
            colours[colour] = len(doc.materials)
            doc.materials.append(_material(colour))
        key = (id(template), colour)
        if key not in meshes:
            position, normal, index = geometry[id(template)]
            meshes[key] = len(doc.meshes)
            doc.meshes.append(
                gl.Mesh(
                    primitives=[
                        gl.Primitive(
                            attributes=gl.Attributes(POSITION=position, NORMAL=normal),
                            indices=index,
                            material=colours[colour],
                        )
                    ]
                )
            )
        doc.nodes[rig.frames + k + 1].mesh = meshes[key]
    doc.scenes.append(gl.Scene(name="signer", nodes=[0]))
    doc.scene = 0
    return doc, build


def _finish(doc: gl.GLTF2, build: _Builder) -> gl.GLTF2:
    while len(build.blob) % 4:
        build.blob.append(0)
    doc.buffers.append(gl.Buffer(byteLength=len(build.blob)))
    doc.set_binary_blob(bytes(build.blob))
    return doc


def _set_static(node: gl.Node, values: Any, i: int) -> None:
    node.translation = [float(x) for x in values.translation[0, i]]
    node.rotation = [float(x) for x in values.rotation[0, i]]
    scale = values.scale[0, i]
    node.scale = [float(x) for x in scale] if np.abs(scale - 1.0).max() > 0 else None


def _kind(path: str) -> str:
    return {3: "VEC3", 4: "VEC4"}[WIDTH[path]]  # type: ignore[index]


def _indices(triangles: NDArray[np.int32]) -> NDArray[Any]:
    flat = triangles.reshape(-1)
    return flat.astype(np.uint16 if flat.max() < 65535 else np.uint32)


def _material(colour: tuple[float, float, float]) -> gl.Material:
    """A matte material of ``colour`` (sRGB, as the renderer's), made linear as glTF wants."""
    c = np.asarray(colour)
    linear = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return gl.Material(
        pbrMetallicRoughness=gl.PbrMetallicRoughness(
            baseColorFactor=[*(float(x) for x in linear), 1.0],
            metallicFactor=0.0,
            roughnessFactor=0.8,
        ),
        doubleSided=True,
    )


def _markers(motion: Motion) -> dict[str, Any]:
    """The rate, each change of caption as a marker, each named part as a span (s from
    the animation's start)."""
    t0, end = float(motion.t[0]), float(motion.t[-1])
    changes = sorted({e.t for e in motion.events if e.kind in ("started", "ended")})
    markers: list[dict[str, Any]] = []
    for t in [t0, *changes]:
        if not t0 <= t <= end:
            continue
        text = caption_at(motion.events, t)
        if not markers or markers[-1]["caption"] != text:
            markers.append({"time": round(t - t0, 6), "caption": text})
    signs = [
        {"name": name, "start": round(a - t0, 6), "end": round(b - t0, 6), "depth": depth}
        for name, a, b, depth in named_spans(motion.events, end)
    ]
    return {"fps": motion.rate, "markers": markers, "signs": signs}
