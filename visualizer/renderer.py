"""Offscreen frames of the character through open3d's legacy Visualizer (EGL when headless).

Measured at 640x480 on this kind of machine (Mesa llvmpipe, no GPU): the legacy
Visualizer with EGL draws about 50 frames/s of a 90-part scene, the Filament
OffscreenRenderer about 7, so this one is used. Opening a renderer is slow and may leak,
so one per process is kept (`shared_renderer`) and only its geometry is updated.
"""

from __future__ import annotations

import contextlib
import os
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .camera import Camera
from .character import PosedMesh

Arr = NDArray[np.float64]
Image = NDArray[np.uint8]
BACKGROUND = (0.96, 0.96, 0.94)


def _open3d() -> Any:
    os.environ.setdefault("XDG_RUNTIME_DIR", "/tmp")
    import open3d as o3d

    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    return o3d


class Renderer:
    """A window (hidden when offscreen) holding the character mesh and line overlays."""

    def __init__(self, width: int, height: int, visible: bool = False, title: str = "") -> None:
        if not (16 <= width <= 4096 and 16 <= height <= 4096):
            raise ValueError(f"image size {width}x{height} is outside 16 to 4096 pixels")
        self.o3d = o3d = _open3d()
        self.width, self.height = width, height
        self.vis = o3d.visualization.Visualizer()
        if not self.vis.create_window(title or "reactive-gest", width, height, visible=visible):
            raise RuntimeError("open3d could not open a rendering context (EGL or a display)")
        opt = self.vis.get_render_option()
        opt.background_color = np.array(BACKGROUND)
        opt.mesh_show_back_face = False
        opt.mesh_shade_option = o3d.visualization.MeshShadeOption.Color
        opt.line_width = 3.0
        self.mesh = o3d.geometry.TriangleMesh()
        self.lines = o3d.geometry.LineSet()
        self._has_mesh = self._has_lines = False
        self._triangles: NDArray[np.int32] | None = None
        self._camera: Camera | None = None

    def set_mesh(self, posed: PosedMesh, triangles: NDArray[Any], colors: Arr) -> None:
        """Show a posed mesh; topology and colours are uploaded again only when they change."""
        v3 = self.o3d.utility.Vector3dVector
        self.mesh.vertices = v3(posed.vertices)
        self.mesh.vertex_normals = v3(posed.normals)
        if self._triangles is None or self._triangles.shape != triangles.shape:
            self.mesh.triangles = self.o3d.utility.Vector3iVector(triangles.astype(np.int32))
            self._triangles = triangles
        if len(self.mesh.vertex_colors) != len(colors):
            self.mesh.vertex_colors = v3(colors)
        # the legacy shaders light a mesh only when it also has triangle normals
        self.mesh.compute_triangle_normals(normalized=True)
        if not self._has_mesh:
            self.vis.add_geometry(self.mesh, reset_bounding_box=True)
            self._has_mesh = True
            if self._camera is not None:  # adding the first geometry resets the view
                self.set_camera(self._camera)
        else:
            self.vis.update_geometry(self.mesh)

    def set_lines(self, points: Arr, segments: NDArray[Any], colors: Arr) -> None:
        """Polylines (a hand's trail): points (K, 3), segments (S, 2) indices, colours (S, 3)."""
        v3 = self.o3d.utility.Vector3dVector
        self.lines.points = v3(points if len(points) else np.zeros((0, 3)))
        self.lines.lines = self.o3d.utility.Vector2iVector(segments.astype(np.int32))
        self.lines.colors = v3(colors)
        if not self._has_lines:
            self.vis.add_geometry(self.lines, reset_bounding_box=False)
            self._has_lines = True
        else:
            self.vis.update_geometry(self.lines)

    def set_camera(self, camera: Camera) -> None:
        """Look through ``camera`` (kept, and applied again if the view is reset)."""
        self._camera = camera
        o3d = self.o3d
        params = o3d.camera.PinholeCameraParameters()
        f = camera.focal(self.height)
        params.intrinsic = o3d.camera.PinholeCameraIntrinsic(
            self.width, self.height, f, f, self.width / 2 - 0.5, self.height / 2 - 0.5
        )
        params.extrinsic = camera.extrinsic()
        ctr = self.vis.get_view_control()
        ctr.convert_from_pinhole_camera_parameters(params, allow_arbitrary=True)
        ctr.set_constant_z_near(0.05)
        ctr.set_constant_z_far(20.0)

    def capture(self) -> Image:
        """The current frame as (H, W, 3) uint8.

        One draw per frame: the read-back draws (do_render=True). Polling events and
        update_renderer first would draw a second time; update_renderer alone, with a
        read-back that does not draw, sometimes returns the previous frame.
        """
        buf = np.asarray(self.vis.capture_screen_float_buffer(do_render=True))
        return (buf * 255.0 + 0.5).astype(np.uint8)

    def poll(self) -> bool:
        """Process window events; False once a visible window was closed."""
        return bool(self.vis.poll_events())

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.vis.destroy_window()


_SHARED: dict[str, Renderer] = {}


def shared_renderer(width: int, height: int) -> Renderer:
    """The process's one offscreen renderer, reopened only if the size changes."""
    current = _SHARED.get("offscreen")
    if current is not None and (current.width, current.height) == (width, height):
        return current
    if current is not None:
        current.close()
    _SHARED["offscreen"] = renderer = Renderer(width, height)
    return renderer
