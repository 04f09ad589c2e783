"""The steering stage: :class:`WalkIntent` / :class:`PathFollower` components turned into walking (glue
between the components, the pool and :mod:`gait_systems.kernels.steering`, ``obstacles`` and ``travel``)."""

from __future__ import annotations

import numpy as np

from gait_systems.gait_stage import GaitStage
from gait_systems.kernels import avoid_query, clock, foot_turn, obstacles, steer_holds, steering, travel
from gait_systems.kernels.gaits import HEEL_PIVOT, TABLES, WALK_PLANNER, entered
from gait_systems.pool import TURNED_COLUMNS
from gait_systems.state import GaitWorld
from gait_systems.steering_wishes import WishGatherer

Array = np.ndarray


class SteeringProcessor(GaitStage):
    """Turns :class:`WalkIntent` / :class:`PathFollower` components into walking. Reads the
    components, ``pelvis_wf``, the clock's crossings and the terrain ahead; writes ``steer_*``
    (speed, the tempo the clock follows and the step share, body yaw offset, clock hold) and
    ``ahead_*`` (walls and ledges, :mod:`gait_systems.kernels.obstacles`) and, when a foot of a
    steered walker lands, turns its walker frame toward the wished heading
    (:func:`steering.reanchor`). A PathFollower takes precedence over a WalkIntent; walkers with
    neither keep walking straight at their parameters' speed, and stop at a wall or ledge."""

    stage = "steering"

    def __init__(self, gait: GaitWorld) -> None:
        super().__init__(gait)
        self.wishes = WishGatherer()
        """The components' wishes as arrays (:mod:`gait_systems.steering_wishes`)."""
        self.avoid_pools = avoid_query.NeighbourPools()
        """Each walker's nearest as the avoidance's neighbour search last found them (:meth:`_avoid`)."""

    def step(self) -> None:
        """Wishes, avoidance, speed, frame turns at landings, body-yaw blend and stop holds."""
        p = self.pool
        col = self.gait.param_col
        heading, cycle = p.view("heading"), p.view("cycle_s")
        cycle_ref = p.view("params")[:, col["cycle_duration"]]
        step_len = 2.0 * p.view("params")[:, col["step_length"]] * p.view("len_scale")
        nominal = step_len / cycle  # the parameters' steps at the present cadence
        own = step_len / (cycle_ref * p.view("time_scale"))  # the parameters' own speed
        fresh = ~p.view("steer_ready")
        if np.any(fresh):  # (the step share and tempo start at their declared default, 1)
            p.view("steer_ready")[fresh] = True
            p.view("steer_speed")[fresh] = own[fresh]
            p.view("steer_heading")[fresh] = heading[fresh]  # walking ahead, as spawned
        p.view("steer_replan")[:] = False
        pos, aim = steering.walker_points(p.view("origin_ws"), heading, p.view("pelvis_wf"),
                                          p.view("foothold_wf"))
        across = p.view("travel_yaw") != 0.0  # (as the last sub-step found them)
        if np.any(across):
            aim[across] = travel.travel_aim(pos[across], p.view("origin_ws")[across], heading[across],
                                            p.view("foothold_wf")[across], p.view("steer_heading")[across])
        steered, wish_h, wish_v, target, has_target, radius, facing, by_intent, to_waypoint = \
            self.wishes.gather(self.gait, pos, aim, heading, own)
        p.view("steer_wish")[:] = wish_v  # (a wish past the run speed runs: gait_systems/intent_gaits.py)
        # facing apart from the walking heading (issue 23), walking gaits only (a runner runs where it heads)
        walks = TABLES.planner[p.view("gait")] == WALK_PLANNER
        faced = steered & ~np.isnan(facing) & walks
        walking = np.where(faced, p.view("steer_heading"), heading) if np.any(faced) else heading
        h, v = steering.desired_motion(pos, aim, walking, wish_h, wish_v, target, has_target, radius)
        wish = h
        landing = np.any(entered(p.view("crossed"), p.view("phase"), p.view("gait"), HEEL_PIVOT), axis=1)
        free_v = v
        h, v = self._avoid(steering.avoidance_points(pos, aim), h, v, steered, target, has_target, walking,
                           landing, fresh)
        v = np.where(steered, v, own)
        h, v, blocked = self._ahead(aim, wish, h, v, steered, step_len, landing)
        steered = steered | blocked
        target = np.where(blocked[:, None], p.view("ahead_stop"), target)
        has_target = has_target | blocked
        if np.any(faced):
            body = heading + p.view("steer_yaw_offset")
            limit = np.where(v < free_v, steering.BRAKE, steering.ACCEL) * p.step_dt
            fv, fh = travel.blend_velocity(p.view("steer_speed"), walking, h, v, body, limit,
                                           travel.TRAVEL_TURN_RATE * p.step_dt)
            h, v = np.where(faced, fh, h), np.where(faced, fv, v)
            wish_v = np.where(faced, travel.cadence_speed(wish_v, own, h - body), wish_v)
        # a sharp turn asked while walking: stop (braking, free_v kept), then turn on the spot, then walk out
        spot = p.view("steer_spot")
        # (walking a WalkIntent's heading, neither faced nor aimed, not asked to stop)
        walking_on = walks & ~faced & (wish_v >= steering.STOP_SPEED)
        headed = by_intent & walking_on & ~has_target
        # (or a path's corner, its next waypoint a stride or more away: travel.path_corner)
        free = headed | (walking_on & travel.path_corner(to_waypoint, step_len))
        pivot = travel.pivoting(steering.wrap_angle(wish - heading), steering.wrap_angle(h - heading), spot,
                                free, self._square(spot))
        v = np.where(pivot, 0.0, v)
        err = steering.pace(h, v, free_v, blocked, steered, wish_v, own, cycle_ref, nominal, p.step_dt,
                            {k: p.view(k) for k in steering.PACE_COLUMNS})
        if np.any(faced):  # the frame turns toward the facing
            err = np.where(faced, steering.wrap_angle(facing - heading), err)
        p.view("steer_steered")[:] = steered
        p.view("steer_target")[:], p.view("steer_has_target")[:] = target, has_target
        was_spot = spot.copy()
        turning, squaring = steer_holds.turning(steered, landing, faced, pivot, has_target, err,
                                                {k: p.view(k) for k in steer_holds.TURN_COLUMNS})
        # a pivot step's walker, its feet set the new way, walks out quicker than it sets off from standing
        p.view("steer_accel")[was_spot & ~spot & ~faced] = steering.WALK_OUT_ACCEL
        if np.any(turning):
            most = np.where(spot, travel.standing_turn(cycle), steering.MAX_TURN)
            foot = p.view("toe_off_ms")[:, 0, 0] - p.view("heel_off_ms")[:, 0, 0]  # heel to ball
            # (a WalkIntent's heading or a path: a path's 90-degree corner brought the planted toes 3.2 cm
            # from the landing foot, turned about the heel)
            ahead_walk = (headed | (walking_on & ~np.isnan(to_waypoint))) & (p.view("travel_yaw") == 0.0)
            ahead = np.where(ahead_walk, travel.walk_pivot(err, p.view("t"), foot), 0.0)
            if np.any(spot):
                toe, heel = p.view("toe_rest_ms")[:, 0, 0], p.view("heel_rest_ms")[:, 0, 0]
                foot = toe - heel + p.view("toe_len_rest")[:, 0]  # heel to toe tip
                ahead = np.where(spot, travel.spot_pivot(err, p.view("t"), foot, p.view("len_scale")), ahead)
            self._turn(np.nonzero(turning)[0], err, most, ahead, spot)
        # a walker turning where it stands (to a facing, or to a heading with no target to walk to) stands
        # again once both feet point along its frame; walkers arriving at targets keep their last step as
        # it landed (asked to square, the corridor crowd's walkers arrived later)
        square = ~squaring | self._square(squaring)
        steer_holds.hold(steered, err, pivot, square, p.step_dt,
                         {k: p.view(k) for k in steer_holds.HOLD_COLUMNS})
        if np.any(faced) or np.any(p.view("travel_yaw") != 0.0):
            # (a walker turning on the spot travels nowhere: its steps are planned in its frame)
            p.view("travel_yaw")[:] = np.where(faced & ~spot, steering.wrap_angle(
                p.view("steer_heading") - heading - p.view("steer_yaw_offset")), 0.0)
        back = p.view("swing_back")
        if np.any(back != 0.0) or np.any(p.view("travel_yaw") != 0.0):
            back[:] = travel.swing_back_toward(back, p.view("travel_yaw"), p.step_dt)

    def _square(self, rows: Array) -> Array:
        """Whether both feet of the walkers ``rows`` ``(N,)`` (bool) point along their frames
        (:func:`travel.feet_square`); False for the others."""
        p = self.pool
        if not np.any(rows):
            return rows.copy()
        fpa = np.radians(p.view("params")[:, self.gait.param_col["foot_progression_angle"]])
        real_yaw, _, _ = foot_turn.real_foot_angles(p.view("foot_yaw"), 0.0, 0.0, p.view("foot_turned"))
        return rows & travel.feet_square(real_yaw, fpa)

    def _ahead(self, aim: Array, wish: Array, h: Array, v: Array, steered: Array,
               stride: Array, landed: Array) -> tuple[Array, Array, Array]:
        """Walls and ledges ahead of the foremost footholds ``aim`` ``(N, 2)``: checked where a foot
        ``landed``, for a new walker, a wished heading ``wish`` ``(N,)`` moved by :data:`obstacles.RECHECK`
        and, for a stopped walker, every :data:`obstacles.RECHECK_S` (:func:`obstacles.clear_distances`),
        along the heading ``h`` ``(N,)`` the avoidance chose (a detour walked unchecked took walkers to a
        wall's foot, where every heading looked blocked and they stood for good); then ``h`` and the
        speed ``v`` ``(N,)`` bent along a wall met at a slant, and the walkers to stop short of the edge
        (``ahead_stop``). (``ahead_heading`` minus ``ahead_wish`` is the bend the check found.)"""
        p = self.pool
        ready, blocked = p.view("ahead_ready"), p.view("ahead_blocked")
        due = steering.ahead_due(wish, landed, p.step_dt, {k: p.view(k) for k in steering.AHEAD_COLUMNS})
        if due.size:
            leg = p.view("thigh_len")[due, 0] + p.view("shin_len")[due, 0]
            step = 0.5 * stride[due] * np.maximum(p.view("steer_scale")[due], 1.0)
            foot = p.view("toe_off_ms")[due, 0, 0] - p.view("heel_off_ms")[due, 0, 0]
            free, pick, stop = obstacles.look_ahead(aim[due], h[due], leg, step, foot, self.gait.ground)
            stop |= ~steered[due] & (pick != 0)  # walkers nobody steers stop rather than turn
            p.view("ahead_wish")[due] = wish[due]
            p.view("ahead_heading")[due] = wish[due] + obstacles.FAN[pick]
            short = np.maximum(free - foot - obstacles.STOP_MARGIN, 0.0)
            p.view("ahead_stop")[due] = aim[due] + short[:, None] * np.stack(
                [np.cos(h[due]), -np.sin(h[due])], axis=1)
            # (the tracks start at the foremost foothold, planned or planted: a step already planned
            # ends short of the stop point, the planner having refused an edge crossing)
            blocked[due], ready[due] = stop, True
        h, v = steering.ahead_bend(aim, h, v, steered, {k: p.view(k) for k in steering.AHEAD_COLUMNS})
        return h, v, blocked.copy()

    def _avoid(self, pos: Array, h: Array, v: Array, steered: Array, target: Array,
               has_target: Array, heading: Array, landed: Array, fresh: Array) -> tuple[Array, Array]:
        """The wished heading and speed ``h``, ``v`` ``(N,)`` bent by :func:`avoid_query.avoid_neighbours`
        among the walkers simulated now and, with level of detail narrowing the pool, the others as
        obstacles at their last place and motion (``heading`` ``(N,)``: where each walks now). The
        avoidance answers the walkers a foot of which ``landed`` (the frame turns), the ``fresh`` ones and
        those it last answered :data:`avoid_query.AVOID_REFRESH` ago and those whose last answer no longer
        passes its velocity tests against their nearest (:func:`avoid_query.held_clear`, of the pool
        :class:`avoid_query.NeighbourPools` keeps; an asking walker's is searched anew); the others
        keep it as a bend of their wished heading and a share of their wished speed (``avoid_bend``,
        ``avoid_share``)."""
        p = self.pool
        n = h.size
        age = p.view("avoid_age")
        due = avoid_query.avoid_due(landed | fresh, p.step_dt, age) & steered
        # (a new walker's next ask is a third, two or three of the interval on: a crowd spawned at once
        # asks in thirds)
        age[fresh] = avoid_query.AVOID_REFRESH * (p.view("entity")[fresh] % 3) / 3.0
        bend, share = p.view("avoid_bend"), p.view("avoid_share")
        held_h, held_v = h + bend, v * share
        if not np.any(steered):
            return h, v
        join = self._with_others
        pos, now_h, now_v, clearance = join(pos, 0), join(heading, 1), join(p.view("steer_speed"), 2), \
            join(p.view("clearance"), 3)
        wish_h, wish_v = join(h, 1), join(v, 2)
        pools, reach = self.avoid_pools, avoid_query.reach(clearance)
        near = pools.update(pos, due, steered, p.view("entity"), p.step_dt, reach)
        held = np.nonzero(steered & ~due)[0]
        if held.size:
            again = held[~avoid_query.held_clear(pos, held, join(held_h, 1), join(held_v, 2), wish_h, wish_v,
                                                 clearance, now_h, now_v, near)]
            due[again], age[again] = True, 0.0
            pools.search(pos, again, reach)
        if np.any(due):
            new_h, new_v = avoid_query.avoid_neighbours(
                pos, wish_h, wish_v, join(due), clearance, now_heading=now_h, now_speed=now_v,
                target_xz=join(target), has_target=join(has_target), pool=near)
            new_h, new_v = new_h[:n], new_v[:n]
            bend[due] = steering.wrap_angle(new_h - h)[due]
            share[due] = avoid_query.speed_share(new_v, v)[due]
            held_h, held_v = np.where(due, new_h, held_h), np.where(due, new_v, held_v)
        return np.where(steered, held_h, h), np.where(steered, held_v, v)

    def _with_others(self, mine: Array, part: int | None = None) -> Array:
        """``mine`` ``(N, ...)`` with, under level of detail, the walkers outside the narrowed pool after
        it: their ``obstacles[part]`` (place, heading, speed, clearance), or zeros (``part`` None)."""
        others = self.gait.lod.obstacles if self.gait.lod is not None else None
        if others is None:
            return mine
        theirs = np.zeros((others[1].size, *mine.shape[1:]), mine.dtype) if part is None else others[part]
        return np.concatenate([mine, theirs])

    def _turn(self, rows: Array, err: Array, most: Array, ahead: Array, spot: Array) -> None:
        """Turn the frames of walkers ``rows`` (a foot just landed, or both stand) by their heading error,
        at most ``most`` ``(N,)`` (:data:`steering.MAX_TURN`, or :data:`travel.STANDING_TURN` for a walker
        turning on the spot to a facing, ``spot``), about the foremost foothold's point of the walking
        line moved ``ahead`` ``(N,)`` along it (:func:`travel.spot_pivot`)."""
        a = self.pool.a
        turn = np.clip(err[rows], -most[rows], most[rows])
        pivot = np.max(a["foothold_wf"][rows, :, 0], axis=1) + ahead[rows]
        steering.reanchor(a, rows, turn, pivot, TURNED_COLUMNS)
        a["steer_turn"][rows] = turn
        cycles = np.where(spot[rows], travel.SPOT_BLEND_CYCLES, steering.BLEND_CYCLES)
        blend_s = cycles * a["cycle_s"][rows]  # the body follows from this landing on
        a["steer_yaw_rate"][rows] = np.abs(a["steer_yaw_offset"][rows]) / blend_s
        # A step planned in the old frame but not yet begun is planned again along the new heading.
        replan = (a["phase"][rows] == clock.HEEL_OFF) & (np.abs(turn) > 1e-3)[:, None]
        r, leg = np.nonzero(replan)
        a["steer_replan"][rows[r], leg] = True
