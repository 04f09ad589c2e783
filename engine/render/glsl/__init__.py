"""GLSL sources of the renderer (a package only so that packaging ships them)."""
