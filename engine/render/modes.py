"""Names of the renderer's display modes (no GL, so command lines and panels can list them)."""

DISPLAY_MODES = ("skin", "skeleton", "both")
"""Draw the skinned mesh, the skeleton's bones, or the bones over the skin (GAIT_SPEC §4)."""
