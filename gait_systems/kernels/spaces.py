"""The spaces a pool column can be in, as the frame turn (:func:`gait_systems.kernels.steering.reanchor`)
sees them; :data:`gait_systems.pool.SCHEMA` declares each column's."""

NO_SPACE = "none"
"""World values, or values a turn of the walker frame leaves as they are (heights, pitches, times)."""

FRAME = "frame"
"""The walker frame itself: its world origin and heading."""

WF_POINT = "wf_point"
"""Walker-frame points (last axis x, y, z)."""

WF_X = "wf_x"
"""Walker-frame x coordinates of points that lie at their leg's foothold's z (``foothold_wf``)."""

WF_YAW = "wf_yaw"
"""Yaws about +Y relative to the walker frame."""

WF_ROTATION = "wf_rotation"
"""Walker-frame rotations (``(..., 3, 3)``)."""

TURNED = (WF_POINT, WF_X, WF_YAW, WF_ROTATION)
"""The spaces whose columns a frame turn transforms."""
