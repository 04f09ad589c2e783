"""1-D terrain profiles: heights along world x, constant along z (the method's test terrains).

A profile is piecewise linear between sample points ``(x_i, h_i)`` (strictly
increasing x); outside the samples the end heights continue flat. It
implements :class:`engine.terrain.base.Terrain` (``height``, ``normal``) and
adds ``slope``. Builders:

* :func:`flat_profile` - level ground at one height;
* :func:`stairs_profile` - treads of ``step_depth`` rising ``step_height`` each;
* :func:`midpoint_displacement_profile` - the source's random terrain: 1-D
  midpoint displacement whose random range shrinks by ``2^-H`` per level;
* :func:`profile_from_samples` - any game- or test-supplied samples.
"""

from __future__ import annotations

import numpy as np

Array = np.ndarray


class HeightProfile:
    """Piecewise linear height along world x (metres), extruded along z.

    Attributes:
        x: sample abscissae ``(N,)``, strictly increasing, world x in metres.
        heights: ground heights ``(N,)`` at ``x``, metres.
    """

    def __init__(self, x: Array, heights: Array) -> None:
        self.x = np.asarray(x, dtype=float)
        self.heights = np.asarray(heights, dtype=float)
        self._slopes = np.diff(self.heights) / np.diff(self.x)
        for arr in (self.x, self.heights, self._slopes):
            arr.setflags(write=False)

    def height(self, x: Array, z: Array | None = None) -> Array:
        """Ground height ``(S)`` at world ``x`` ``(S)``; ``z`` only sets the broadcast shape."""
        x = np.asarray(x, dtype=float)
        if z is not None:
            x = np.broadcast_to(x, np.broadcast_shapes(x.shape, np.shape(z)))
        return np.interp(x, self.x, self.heights)

    def slope(self, x: Array) -> Array:
        """dh/dx ``(S)`` at world ``x`` (0 outside the samples; right-hand value at sample points)."""
        x = np.asarray(x, dtype=float)
        seg = np.searchsorted(self.x, x, side="right") - 1
        inside = (seg >= 0) & (seg < len(self._slopes))
        return np.where(inside, self._slopes[np.clip(seg, 0, len(self._slopes) - 1)], 0.0)

    def normal(self, x: Array, z: Array | None = None) -> Array:
        """Unit upward normals ``(S, 3)``: ``(-dh/dx, 1, 0)`` normalised."""
        s = self.slope(x)
        if z is not None:
            s = np.broadcast_to(s, np.broadcast_shapes(s.shape, np.shape(z)))
        inv = 1.0 / np.sqrt(1.0 + s * s)
        return np.stack([-s * inv, inv, np.zeros_like(s)], axis=-1)


def profile_from_samples(x: Array, heights: Array) -> HeightProfile:
    """A piecewise linear profile through the points ``(x_i, heights_i)``.

    Args:
        x: ``(N,)`` world x of the samples, metres, strictly increasing, N >= 2.
        heights: ``(N,)`` ground heights, metres.

    Raises:
        ValueError: wrong shapes, fewer than 2 samples, non-finite values or x
            not strictly increasing (naming the first offending index).
    """
    x = np.asarray(x, dtype=float)
    heights = np.asarray(heights, dtype=float)
    if x.ndim != 1 or heights.ndim != 1:
        raise ValueError(f"profile_from_samples: x and heights must be 1-D, got shapes {x.shape} "
                         f"and {heights.shape}")
    if x.shape != heights.shape:
        raise ValueError(f"profile_from_samples: x has {x.size} samples but heights has {heights.size}")
    if x.size < 2:
        raise ValueError(f"profile_from_samples: need at least 2 samples, got {x.size}")
    for name, arr in (("x", x), ("heights", heights)):
        bad = np.nonzero(~np.isfinite(arr))[0]
        if bad.size:
            raise ValueError(f"profile_from_samples: {name}[{bad[0]}] is {arr[bad[0]]} (must be finite)")
    steps = np.diff(x)
    bad = np.nonzero(steps <= 0)[0]
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"profile_from_samples: x must be strictly increasing, but x[{i + 1}] = "
                         f"{x[i + 1]} <= x[{i}] = {x[i]}")
    return HeightProfile(x, heights)


def flat_profile(height: float = 0.0, start: float = -1000.0, end: float = 1000.0) -> HeightProfile:
    """Level ground at ``height`` metres (flat beyond ``start``/``end`` too)."""
    return profile_from_samples(np.array([start, end]), np.array([height, height]))


def stairs_profile(step_height: float, step_depth: float, start: float = 2.0, count: int = 20,
                   riser_run: float = 0.01) -> HeightProfile:
    """A flight of ``count`` stairs starting at world x = ``start``.

    Args:
        step_height: rise per step, metres (negative for a descending flight).
        step_depth: tread depth, metres, > ``riser_run``.
        start: x of the first riser, metres.
        count: number of steps, >= 1.
        riser_run: horizontal run of each riser, metres (> 0 keeps the profile a function).

    Raises:
        ValueError: non-finite or out-of-range arguments.
    """
    for name, value in (("step_height", step_height), ("step_depth", step_depth), ("start", start),
                        ("riser_run", riser_run)):
        if not np.isfinite(value):
            raise ValueError(f"stairs_profile: {name} = {value} must be finite")
    if riser_run <= 0:
        raise ValueError(f"stairs_profile: riser_run = {riser_run} must be > 0")
    if step_depth <= riser_run:
        raise ValueError(f"stairs_profile: step_depth = {step_depth} must exceed riser_run = {riser_run}")
    if int(count) < 1:
        raise ValueError(f"stairs_profile: count = {count} must be >= 1")
    k = np.arange(int(count))
    riser_x = start + k * step_depth
    xs = np.stack([riser_x, riser_x + riser_run], axis=1).ravel()
    hs = np.stack([k * step_height, (k + 1) * step_height], axis=1).ravel()
    return profile_from_samples(np.concatenate([[start - 1000.0], xs, [xs[-1] + 1000.0]]),
                                np.concatenate([[0.0], hs, [hs[-1]]]))


def stair_flights_profile(step_height: float, step_depth: float, flight: int = 10, landing: float = 2.0,
                          length: float = 130.0, start: float = 2.0,
                          riser_run: float = 0.01) -> HeightProfile:
    """Flights of ``flight`` stairs up, a ``landing`` metres long, as many down, a landing, repeated from
    world x = ``start`` to past ``length``: a building's stairs to walk up and down along x.

    Raises:
        ValueError: non-finite or out-of-range arguments (the message names the argument).
    """
    for name, value in (("step_height", step_height), ("step_depth", step_depth), ("landing", landing),
                        ("length", length), ("start", start), ("riser_run", riser_run)):
        if not np.isfinite(value):
            raise ValueError(f"stair_flights_profile: {name} = {value} must be finite")
    if not 0 < riser_run < step_depth:
        raise ValueError(f"stair_flights_profile: riser_run = {riser_run} must be > 0 and below step_depth "
                         f"= {step_depth}")
    if int(flight) < 1 or landing <= 0 or length <= start:
        raise ValueError(f"stair_flights_profile: flight = {flight} must be >= 1, landing = {landing} > 0 "
                         f"and length = {length} > start = {start}")
    xs, ys, x, y = [start - 7.0, start], [0.0, 0.0], start, 0.0
    while x < length:
        for sign in (1.0, -1.0):
            for _ in range(int(flight)):
                y += sign * step_height
                xs += [x + riser_run, x + step_depth]
                ys += [y, y]
                x += step_depth
            xs.append(x + landing)
            ys.append(y)
            x += landing
    return profile_from_samples(np.array(xs), np.array(ys))


def midpoint_displacement_profile(roughness_h: float, seed: int, length: float = 100.0,
                                  amplitude: float = 0.3, spacing: float = 0.5,
                                  start: float = -5.0) -> HeightProfile:
    """Random terrain by 1-D midpoint displacement, rougher for smaller ``roughness_h``.

    Starts from one level segment over ``[start, start + length]``; each level
    displaces every segment's midpoint by a uniform value in
    ``[-range/2, range/2]`` and multiplies ``range`` (initially ``amplitude``) by
    ``2^-roughness_h``, until segments are no longer than ``spacing``. The first
    metres stay near the start height so walkers spawn on level-ish ground only
    by chance; heights are shifted so the profile starts at 0.

    Args:
        roughness_h: H in [0, 1]; large is smooth, small is rough.
        seed: random seed (same seed, same terrain).
        length: metres covered; flat beyond.
        amplitude: initial random range, metres, >= 0.
        spacing: target sample spacing, metres, > 0.
        start: world x of the first sample.

    Raises:
        ValueError: H outside [0, 1] or non-positive length/spacing, negative amplitude.
    """
    if not (0.0 <= roughness_h <= 1.0):
        raise ValueError(f"midpoint_displacement_profile: roughness_h = {roughness_h} must be in [0, 1]")
    if not (length > 0 and spacing > 0 and np.isfinite(length) and np.isfinite(spacing)):
        raise ValueError(f"midpoint_displacement_profile: length = {length} and spacing = {spacing} "
                         "must be finite and > 0")
    if not (amplitude >= 0 and np.isfinite(amplitude)):
        raise ValueError(f"midpoint_displacement_profile: amplitude = {amplitude} must be finite and >= 0")
    rng = np.random.default_rng(seed)
    heights = np.zeros(2)
    spread = float(amplitude)
    levels = max(1, int(np.ceil(np.log2(length / spacing))))
    for _ in range(levels):
        mids = 0.5 * (heights[:-1] + heights[1:]) + rng.uniform(-0.5, 0.5, heights.size - 1) * spread
        out = np.empty(2 * heights.size - 1)
        out[0::2], out[1::2] = heights, mids
        heights = out
        spread *= 2.0 ** -roughness_h
    xs = start + np.linspace(0.0, length, heights.size)
    return profile_from_samples(xs, heights - heights[0])
