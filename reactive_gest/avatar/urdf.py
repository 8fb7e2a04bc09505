"""Reading and writing the URDF subset the avatar uses: links, fixed and revolute joints.

The parser keeps only what kinematics needs (origins, axes, limits, mimic couplings,
box sizes for the palm) and checks it, so that a bad file fails here with the file and
the element named, never later inside the kinematics.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .errors import AvatarError

Vec = NDArray[np.float64]
Mat = NDArray[np.float64]

MAX_ELEMENTS = 10_000  # a description larger than this is refused, not processed


@dataclass(frozen=True)
class Mimic:
    """``q[joint] = multiplier * q[source] + offset`` (URDF ``<mimic>``)."""

    source: str
    multiplier: float
    offset: float


@dataclass(frozen=True)
class JointSpec:
    """One ``<joint>``: its fixed origin (parent link -> joint frame), axis and limits."""

    name: str
    kind: str  # "fixed" | "revolute"
    parent: str
    child: str
    rotation: Mat
    translation: Vec
    axis: Vec
    lower: float
    upper: float
    mimic: Mimic | None


@dataclass(frozen=True)
class UrdfModel:
    """A parsed description: link names, joints, and the collision boxes (sizes) and
    spheres (radii) links carry, centred on their link."""

    source: str
    name: str
    links: tuple[str, ...]
    joints: tuple[JointSpec, ...]
    boxes: dict[str, Vec]
    spheres: dict[str, float] = field(default_factory=dict)


def rpy_matrix(roll: float, pitch: float, yaw: float) -> Mat:
    """URDF's fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def _floats(text: str | None, count: int, where: str, default: str) -> list[float]:
    raw = (text if text is not None else default).split()
    try:
        values = [float(v) for v in raw]
    except ValueError:
        raise AvatarError(f"{where}: {text!r} is not {count} numbers") from None
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise AvatarError(f"{where}: {text!r} is not {count} finite numbers")
    return values


def _joint(el: ET.Element, source: str) -> JointSpec:
    name = el.get("name")
    if not name:
        raise AvatarError(f"{source}: a <joint> has no name")
    where = f"{source}: joint {name!r}"
    kind = el.get("type", "")
    if kind not in ("fixed", "revolute"):
        raise AvatarError(f"{where}: type {kind!r} is not supported (fixed or revolute)")
    parent, child = el.find("parent"), el.find("child")
    if parent is None or child is None or not parent.get("link") or not child.get("link"):
        raise AvatarError(f"{where}: needs <parent link=...> and <child link=...>")
    origin = el.find("origin")
    xyz = _floats(origin.get("xyz") if origin is not None else None, 3, where, "0 0 0")
    rpy = _floats(origin.get("rpy") if origin is not None else None, 3, where, "0 0 0")
    axis_el = el.find("axis")
    axis = np.array(_floats(axis_el.get("xyz") if axis_el is not None else None, 3, where, "1 0 0"))
    lower = upper = 0.0
    mimic = None
    if kind == "revolute":
        norm = float(np.linalg.norm(axis))
        if norm < 1e-9:
            raise AvatarError(f"{where}: <axis> is zero")
        axis = axis / norm
        limit = el.find("limit")
        if limit is None:
            raise AvatarError(f"{where}: a revolute joint needs <limit lower= upper=>")
        lower = _floats(limit.get("lower"), 1, f"{where} <limit lower>", "0")[0]
        upper = _floats(limit.get("upper"), 1, f"{where} <limit upper>", "0")[0]
        if lower > upper:
            raise AvatarError(f"{where}: <limit> has lower {lower} > upper {upper}")
        mim = el.find("mimic")
        if mim is not None:
            if not mim.get("joint"):
                raise AvatarError(f"{where}: <mimic> needs joint=")
            mult = _floats(mim.get("multiplier"), 1, f"{where} <mimic>", "1")[0]
            off = _floats(mim.get("offset"), 1, f"{where} <mimic>", "0")[0]
            mimic = Mimic(str(mim.get("joint")), mult, off)
    return JointSpec(
        name, kind, str(parent.get("link")), str(child.get("link")), rpy_matrix(*rpy),
        np.array(xyz), axis, lower, upper, mimic,
    )  # fmt: skip


def parse_urdf(text: str, source: str) -> UrdfModel:
    """Parse and check URDF text; ``source`` names the file in error messages."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise AvatarError(f"{source}: not well-formed XML ({exc})") from None
    if root.tag != "robot":
        raise AvatarError(f"{source}: the root element is <{root.tag}>, expected <robot>")
    if len(root) > MAX_ELEMENTS:
        raise AvatarError(f"{source}: more than {MAX_ELEMENTS} elements")
    links: list[str] = []
    boxes: dict[str, Vec] = {}
    spheres: dict[str, float] = {}
    for el in root.findall("link"):
        name = el.get("name")
        if not name:
            raise AvatarError(f"{source}: a <link> has no name")
        if name in links:
            raise AvatarError(f"{source}: link {name!r} is defined twice")
        links.append(name)
        box = el.find("collision/geometry/box")
        if box is not None:
            boxes[name] = np.array(_floats(box.get("size"), 3, f"{source}: link {name!r}", ""))
        sphere = el.find("collision/geometry/sphere")
        if sphere is not None:
            (spheres[name],) = _floats(sphere.get("radius"), 1, f"{source}: link {name!r}", "")
    joints = tuple(_joint(el, source) for el in root.findall("joint"))
    _check_tree(source, links, joints)
    return UrdfModel(source, root.get("name", ""), tuple(links), joints, boxes, spheres)


def _check_tree(source: str, links: list[str], joints: tuple[JointSpec, ...]) -> None:
    known = set(links)
    names: set[str] = set()
    children: set[str] = set()
    for j in joints:
        where = f"{source}: joint {j.name!r}"
        if j.name in names:
            raise AvatarError(f"{where}: defined twice")
        names.add(j.name)
        for role, link in (("parent", j.parent), ("child", j.child)):
            if link not in known:
                raise AvatarError(f"{where}: {role} link {link!r} is not defined")
        if j.child in children:
            raise AvatarError(f"{where}: link {j.child!r} already has a parent")
        children.add(j.child)
    roots = [link for link in links if link not in children]
    if len(roots) != 1:
        raise AvatarError(f"{source}: expected one root link, found {roots or 'none (a loop)'}")
    by_name = {j.name: j for j in joints}
    for j in joints:
        if j.mimic is not None:
            src = by_name.get(j.mimic.source)
            if src is None or src.kind != "revolute" or src.mimic is not None:
                raise AvatarError(
                    f"{source}: joint {j.name!r}: <mimic joint={j.mimic.source!r}> "
                    "must name a revolute joint that is not itself a mimic"
                )


def read_urdf(path: Path) -> UrdfModel:
    """Read a URDF file; a missing or unreadable file is an AvatarError naming it."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise AvatarError(f"{path}: cannot read the avatar file ({exc})") from None
    return parse_urdf(text, str(path))


_LENGTH_ATTRS = {"origin": ("xyz",), "box": ("size",), "sphere": ("radius",),
                 "cylinder": ("radius", "length")}  # fmt: skip


def scaled_urdf(text: str, factor: float, name: str | None = None) -> str:
    """The same URDF with every length multiplied by ``factor`` (angles untouched)."""
    root = ET.fromstring(text)
    for el in root.iter():
        for attr in _LENGTH_ATTRS.get(el.tag, ()):
            value = el.get(attr)
            if value is not None:
                el.set(attr, " ".join(repr(float(v) * factor) for v in value.split()))
    if name is not None:
        root.set("name", name)
    ET.indent(root, "  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
