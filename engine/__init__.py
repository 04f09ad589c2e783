"""Reusable engine parts: maths, skeletons, model loading, terrain, skinning, drawing.

The engine knows nothing about walking. One convention holds everywhere:

* right-handed coordinates, **Y up**, metres, seconds, radians;
* column vectors: a point ``p`` is transformed as ``M @ p``; matrices are numpy
  arrays of shape ``(..., 4, 4)`` indexed ``[row, col]`` (transposed once when
  uploaded to OpenGL);
* ``global = parent_global @ local`` for joints;
* quaternions are ``(..., 4)`` arrays laid out ``(x, y, z, w)`` (glTF order);
* characters face **+X** in model space, their left is **-Z**, their right
  **+Z**; a heading ``h`` is a rotation about +Y, so heading 0 walks toward +X
  and a positive heading turns left (counter-clockwise seen from above);
* array names carry their space: ``_ws`` world, ``_ms`` model, ``_ls`` local.

Only :mod:`engine.render` and :mod:`engine.app` import pyglet's GL or window
modules; everything else runs without a display.
"""

FORWARD = (1.0, 0.0, 0.0)
UP = (0.0, 1.0, 0.0)
RIGHT = (0.0, 0.0, 1.0)
