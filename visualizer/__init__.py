"""What a person looks at: the signer drawn offscreen or live, plots, BVH, motion files.

Public entry points (import them from their modules, so that reading a motion file does
not load open3d or matplotlib):

- ``reactive_gest.motion``: ``Motion``, ``MotionEvent``, ``read_motion``, ``write_motion``
- ``render``: ``render_motion(motion, out, FrameOptions(...), fps)``
- ``frames``: ``FrameOptions``, ``TargetSphere``, ``Scene``, ``motion_frames``
- ``targets``: ``motion_targets(motion)``
- ``plots``: ``plot_motion(motion, out)``; ``bvh``: ``write_bvh(path, motion)``
- ``viewer``: ``LatestPose``, ``PoseViewer``, ``ViewPose``
"""
