"""ORCA on the avoidance scenarios (issue 18), for comparison only: not shipped, not used by the walk.

Optimal Reciprocal Collision Avoidance (van den Berg, Guy, Lin & Manocha 2011), as the RVO2 library
computes it (``Agent::computeNewVelocity``, ``linearProgram1-3``), for ideal disc agents: each
frame an agent takes the velocity nearest its preferred one (toward its goal at its own speed) that
the ORCA half-planes of its :data:`MAX_NEIGHBOURS` nearest neighbours within :data:`NEIGHBOUR_DISTANCE`
allow, and moves at it at once (no feet, no turning rate). The corridor's walls are the half-planes of
two infinite lines. Agents are discs of radius :data:`RADIUS` (hip centres 0.55 m apart at contact,
the walkers' contact distance); a shared goal settles as the walkers' does (an agent stops where one
already standing at the goal is in its way). :func:`run_orca` returns a
:class:`benchmarks.crowd_scenarios.ScenarioRun` that :func:`benchmarks.crowd_scenarios.measure`
scores like the walkers' (no feet: the slip is 0 by construction).
"""

from __future__ import annotations

import math
import time

import numba
import numpy as np

from benchmarks.crowd_scenarios import CORRIDOR_HALF, DT, Scenario, ScenarioRun
from gait_systems.kernels.neighbours import nearest_neighbours

Array = np.ndarray

RADIUS = 0.275
MAX_NEIGHBOURS = 10
NEIGHBOUR_DISTANCE = 6.0
TIME_HORIZON = 3.0
TIME_HORIZON_OBSTACLE = 1.5
SPEED = 1.3
"""Preferred speed (m/s, the walkers' own is 1.25-1.35) and the most an agent may go."""
EPS = 1e-5


@numba.njit(cache=False)
def _det(ax: float, ay: float, bx: float, by: float) -> float:
    return ax * by - ay * bx


@numba.njit(cache=False)
def _lp1(lines: Array, no: int, radius: float, opt: Array, direction_opt: bool, result: Array) -> bool:
    px, py, dx, dy = lines[no, 0], lines[no, 1], lines[no, 2], lines[no, 3]
    dot = px * dx + py * dy
    disc = dot * dot + radius * radius - (px * px + py * py)
    if disc < 0.0:
        return False
    sq = math.sqrt(disc)
    t_left, t_right = -dot - sq, -dot + sq
    for i in range(no):
        denom = _det(dx, dy, lines[i, 2], lines[i, 3])
        numer = _det(lines[i, 2], lines[i, 3], px - lines[i, 0], py - lines[i, 1])
        if abs(denom) <= EPS:
            if numer < 0.0:
                return False
            continue
        t = numer / denom
        if denom >= 0.0:
            t_right = min(t_right, t)
        else:
            t_left = max(t_left, t)
        if t_left > t_right:
            return False
    if direction_opt:
        t = t_right if opt[0] * dx + opt[1] * dy > 0.0 else t_left
    else:
        t = min(max(dx * (opt[0] - px) + dy * (opt[1] - py), t_left), t_right)
    result[0], result[1] = px + t * dx, py + t * dy
    return True


@numba.njit(cache=False)
def _lp2(lines: Array, count: int, radius: float, opt: Array, direction_opt: bool, result: Array) -> int:
    speed2 = opt[0] * opt[0] + opt[1] * opt[1]
    if direction_opt:
        result[0], result[1] = opt[0] * radius, opt[1] * radius
    elif speed2 > radius * radius:
        s = radius / math.sqrt(speed2)
        result[0], result[1] = opt[0] * s, opt[1] * s
    else:
        result[0], result[1] = opt[0], opt[1]
    keep = np.empty(2)
    for i in range(count):
        if _det(lines[i, 2], lines[i, 3], lines[i, 0] - result[0], lines[i, 1] - result[1]) > 0.0:
            keep[0], keep[1] = result[0], result[1]
            if not _lp1(lines, i, radius, opt, direction_opt, result):
                result[0], result[1] = keep[0], keep[1]
                return i
    return count


@numba.njit(cache=False)
def _lp3(lines: Array, count: int, obstacles: int, begin: int, radius: float, result: Array) -> None:
    distance = 0.0
    proj = np.empty_like(lines)
    keep, opt = np.empty(2), np.empty(2)
    for i in range(begin, count):
        if _det(lines[i, 2], lines[i, 3], lines[i, 0] - result[0], lines[i, 1] - result[1]) > distance:
            m = obstacles
            proj[:obstacles] = lines[:obstacles]
            for j in range(obstacles, i):
                d = _det(lines[i, 2], lines[i, 3], lines[j, 2], lines[j, 3])
                if abs(d) <= EPS:
                    if lines[i, 2] * lines[j, 2] + lines[i, 3] * lines[j, 3] > 0.0:
                        continue
                    proj[m, 0] = 0.5 * (lines[i, 0] + lines[j, 0])
                    proj[m, 1] = 0.5 * (lines[i, 1] + lines[j, 1])
                else:
                    t = _det(lines[j, 2], lines[j, 3], lines[i, 0] - lines[j, 0],
                             lines[i, 1] - lines[j, 1]) / d
                    proj[m, 0] = lines[i, 0] + t * lines[i, 2]
                    proj[m, 1] = lines[i, 1] + t * lines[i, 3]
                ux, uy = lines[j, 2] - lines[i, 2], lines[j, 3] - lines[i, 3]
                n = math.hypot(ux, uy)
                proj[m, 2], proj[m, 3] = ux / n, uy / n
                m += 1
            keep[0], keep[1] = result[0], result[1]
            opt[0], opt[1] = -lines[i, 3], lines[i, 2]
            if _lp2(proj, m, radius, opt, True, result) < m:
                result[0], result[1] = keep[0], keep[1]
            distance = _det(lines[i, 2], lines[i, 3], lines[i, 0] - result[0], lines[i, 1] - result[1])


@numba.njit(cache=False)
def _orca_step(pos: Array, vel: Array, pref: Array, idx: Array, walls: bool, out: Array) -> None:
    """New velocities ``out`` ``(N, 2)`` of every agent (RVO2's ``computeNewVelocity``)."""
    n, k = pos.shape[0], idx.shape[1]
    lines = np.empty((k + 2, 4))
    result, opt = np.empty(2), np.empty(2)
    combined = 2.0 * RADIUS
    for i in range(n):
        m = 0
        if walls:  # the corridor's two walls: v_z <= (wall - r - z) / tau, and the mirror one
            lines[0, 0], lines[0, 1] = 0.0, (CORRIDOR_HALF - RADIUS - pos[i, 1]) / TIME_HORIZON_OBSTACLE
            lines[0, 2], lines[0, 3] = -1.0, 0.0
            lines[1, 0], lines[1, 1] = 0.0, (-CORRIDOR_HALF + RADIUS - pos[i, 1]) / TIME_HORIZON_OBSTACLE
            lines[1, 2], lines[1, 3] = 1.0, 0.0
            m = 2
        obstacles = m
        for q in range(k):
            j = idx[i, q]
            if j < 0:
                break
            rpx, rpy = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1]
            rvx, rvy = vel[i, 0] - vel[j, 0], vel[i, 1] - vel[j, 1]
            dist2 = rpx * rpx + rpy * rpy
            if dist2 > combined * combined:
                inv = 1.0 / TIME_HORIZON
                wx, wy = rvx - inv * rpx, rvy - inv * rpy
                w2 = wx * wx + wy * wy
                dot1 = wx * rpx + wy * rpy
                if dot1 < 0.0 and dot1 * dot1 > combined * combined * w2:
                    wl = math.sqrt(w2)
                    ux, uy = wx / wl, wy / wl
                    dx, dy = uy, -ux
                    cx, cy = (combined * inv - wl) * ux, (combined * inv - wl) * uy
                else:
                    leg = math.sqrt(dist2 - combined * combined)
                    if _det(rpx, rpy, wx, wy) > 0.0:
                        dx, dy = (rpx * leg - rpy * combined) / dist2, (rpx * combined + rpy * leg) / dist2
                    else:
                        dx, dy = -(rpx * leg + rpy * combined) / dist2, -(-rpx * combined + rpy * leg) / dist2
                    dot2 = rvx * dx + rvy * dy
                    cx, cy = dot2 * dx - rvx, dot2 * dy - rvy
            else:
                inv = 1.0 / DT
                wx, wy = rvx - inv * rpx, rvy - inv * rpy
                wl = math.sqrt(wx * wx + wy * wy)
                ux, uy = wx / wl, wy / wl
                dx, dy = uy, -ux
                cx, cy = (combined * inv - wl) * ux, (combined * inv - wl) * uy
            lines[m, 0], lines[m, 1] = vel[i, 0] + 0.5 * cx, vel[i, 1] + 0.5 * cy
            lines[m, 2], lines[m, 3] = dx, dy
            m += 1
        opt[0], opt[1] = pref[i, 0], pref[i, 1]
        fail = _lp2(lines, m, SPEED, opt, False, result)
        if fail < m:
            _lp3(lines, m, obstacles, fail, SPEED, result)
        out[i, 0], out[i, 1] = result[0], result[1]


def run_orca(scenario: Scenario) -> ScenarioRun:
    """ORCA's disc agents on ``scenario`` (see the module docstring), recorded as the walkers are."""
    pos = scenario.start.astype(float).copy()
    n = pos.shape[0]
    vel = np.zeros((n, 2))
    frames = int(round(scenario.seconds / DT))
    hips, heading = np.empty((frames, n, 2)), np.empty((frames, n))
    arrived = np.zeros((frames, n), dtype=bool)
    standing = np.zeros(n, dtype=bool)
    walls = scenario.name == "corridor"
    last = scenario.heading.astype(float).copy()
    cpu = 0.0
    for f in range(frames):
        c0 = time.process_time()
        to_goal = scenario.goal - pos
        dist = np.hypot(*to_goal.T)
        idx, _ = nearest_neighbours(pos, np.arange(n), NEIGHBOUR_DISTANCE, MAX_NEIGHBOURS)
        if scenario.shared_goal:
            standing |= _blocked_by_standing(pos, scenario.goal, standing, idx)
        speed = np.where(standing, 0.0, np.minimum(SPEED, dist / DT))
        pref = to_goal / np.maximum(dist, 1e-9)[:, None] * speed[:, None]
        new = np.empty_like(vel)
        _orca_step(pos, vel, pref, idx, walls, new)
        vel = new
        pos = pos + vel * DT
        cpu += time.process_time() - c0
        moving = np.hypot(*vel.T) > 1e-3
        last = np.where(moving, np.arctan2(-vel[:, 1], vel[:, 0]), last)  # the walkers' heading convention
        hips[f], heading[f] = pos, last
        arrived[f] = (np.hypot(*(scenario.goal - pos).T) < 0.35) | standing
    zeros = np.zeros((frames, n, 2, 2))
    return ScenarioRun(scenario, hips, heading, arrived, np.full(n, SPEED), zeros, zeros, zeros,
                       np.zeros((frames, n, 2), dtype=np.int8), cpu)


def _blocked_by_standing(pos: Array, goal: Array, standing: Array, idx: Array) -> Array:
    """Agents with a standing agent within contact (plus 10 %) toward their goal: they stand too."""
    out = np.zeros(pos.shape[0], dtype=bool)
    to_goal = goal - pos
    at = np.hypot(*to_goal.T) < 0.05
    for i in range(pos.shape[0]):
        for j in idx[i]:
            if j < 0:
                break
            d = pos[j] - pos[i]
            ahead = d @ to_goal[i] > 0.5 * np.hypot(*d) * np.hypot(*to_goal[i])
            if np.hypot(*d) < 2.2 * RADIUS and standing[j] and ahead:
                out[i] = True
    return out | at
