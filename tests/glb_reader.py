"""A small glTF 2.0 reader written from the specification alone (numpy, no glTF library),
to read back what the exporter wrote: nodes, meshes, the animation at its key times."""

from __future__ import annotations

import base64
import json
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

_COMPONENTS = {5126: np.float32, 5123: np.uint16, 5125: np.uint32, 5121: np.uint8}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


@dataclass
class Gltf:
    doc: dict[str, Any]
    blob: bytes

    @classmethod
    def read(cls, path: Path) -> Gltf:
        data = path.read_bytes()
        if data[:4] == b"glTF":
            _magic, version, length = struct.unpack_from("<4sII", data, 0)
            assert version == 2 and length == len(data)
            offset, doc, blob = 12, None, b""
            while offset < length:
                size, kind = struct.unpack_from("<II", data, offset)
                chunk = data[offset + 8 : offset + 8 + size]
                if kind == 0x4E4F534A:
                    doc = json.loads(chunk)
                elif kind == 0x004E4942:
                    blob = chunk
                offset += 8 + size
            assert doc is not None
            return cls(doc, blob)
        doc = json.loads(data)
        uri = doc["buffers"][0]["uri"]
        return cls(doc, base64.b64decode(uri.split(",", 1)[1]))

    def accessor(self, i: int) -> np.ndarray:  # type: ignore[type-arg]
        a = self.doc["accessors"][i]
        view = self.doc["bufferViews"][a["bufferView"]]
        dtype = _COMPONENTS[a["componentType"]]
        width = _WIDTH[a["type"]]
        start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        out = np.frombuffer(self.blob, dtype=dtype, count=a["count"] * width, offset=start)
        return out.reshape(a["count"], width) if width > 1 else out

    def node_index(self, name: str) -> int:
        return next(i for i, n in enumerate(self.doc["nodes"]) if n.get("name") == name)

    def local_matrices(self, key: int | None) -> list[np.ndarray]:  # type: ignore[type-arg]
        """Every node's local 4x4 at key frame ``key`` of the first animation (None: the
        nodes' own TRS)."""
        trs = [
            {
                "translation": np.array(n.get("translation", [0, 0, 0]), dtype=float),
                "rotation": np.array(n.get("rotation", [0, 0, 0, 1]), dtype=float),
                "scale": np.array(n.get("scale", [1, 1, 1]), dtype=float),
            }
            for n in self.doc["nodes"]
        ]
        if key is not None:
            anim = self.doc["animations"][0]
            for channel in anim["channels"]:
                sampler = anim["samplers"][channel["sampler"]]
                values = self.accessor(sampler["output"])
                target = channel["target"]
                trs[target["node"]][target["path"]] = values[key].astype(float)
        return [_matrix(x["translation"], x["rotation"], x["scale"]) for x in trs]

    def world_matrices(self, key: int | None) -> list[np.ndarray]:  # type: ignore[type-arg]
        local = self.local_matrices(key)
        world: list[Any] = [None] * len(local)
        scene = self.doc["scenes"][self.doc.get("scene", 0)]
        stack = [(i, np.eye(4)) for i in scene["nodes"]]
        while stack:
            i, parent = stack.pop()
            world[i] = parent @ local[i]
            stack += [(c, world[i]) for c in self.doc["nodes"][i].get("children", [])]
        return world

    def times(self) -> np.ndarray:  # type: ignore[type-arg]
        anim = self.doc["animations"][0]
        return self.accessor(anim["samplers"][0]["input"])

    def mesh_vertices(self, key: int | None) -> np.ndarray:  # type: ignore[type-arg]
        """Every mesh node's vertices in the world, node after node."""
        world = self.world_matrices(key)
        out = []
        for i, node in enumerate(self.doc["nodes"]):
            if "mesh" not in node:
                continue
            for prim in self.doc["meshes"][node["mesh"]]["primitives"]:
                v = self.accessor(prim["attributes"]["POSITION"]).astype(float)
                out.append(v @ world[i][:3, :3].T + world[i][:3, 3])
        return np.concatenate(out)


def _matrix(t: Any, q: Any, s: Any) -> np.ndarray:  # type: ignore[type-arg]
    x, y, z, w = q / np.linalg.norm(q)
    r = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    m = np.eye(4)
    m[:3, :3] = r * s
    m[:3, 3] = t
    return m
