"""The open3d viewer process and the offscreen renderer.

Installed as ``reactive_gest.visualizer``; the renderer arrives with the visualizer.
"""
