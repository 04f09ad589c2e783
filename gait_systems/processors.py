"""The gait stages: thin glue between the pool and the kernels.

Each stage receives the world's :class:`gait_systems.state.GaitWorld` in ``__init__`` and runs its
kernel on the pool's live rows in ``step()``; its docstring says what it reads and writes. Their order
is declared once, in :data:`GAIT_PIPELINE`, and :class:`gait_systems.frame.GaitSystem` (the one esper
processor of the walk) runs them in it for each sub-step of a frame.

Stages touch only the pool's live rows, through their stage view (``pool.stage_view(stage)``: the
columns the stage owns or declares it reads, :data:`gait_systems.pool.STAGE_READS`; any other raises
a KeyError naming the stage and column), and use ``pool.step_dt`` (per row) for time: level of
detail may narrow the pool to the walkers simulated this frame
(:meth:`gait_systems.lod.LodState.begin_frame`), giving far ones longer steps, and restores it before
posing. A component's ``Walker.slot`` is a row of the full pool: map it with ``lod.row_of_slot``
(:class:`gait_systems.steering_wishes.ComponentRows`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from engine.terrain.base import foot_ground_angle
from gait_systems.canonical import CANONICAL_INDEX as CJ
from gait_systems.gait_stage import GaitStage
from gait_systems.kernels import (
    clock,
    foot_turn,
    gait_switch,
    heel_off,
    legs,
    pelvis,
    planning,
    pose,
    reach,
    run_planning,
    stance_limits,
    step_share,
    travel,
    upper_body,
)
from gait_systems.kernels.frames import yaw_roll_pitch_matrix
from gait_systems.kernels.gaits import (
    AIRBORNE,
    HEEL_PIVOT,
    TABLES,
    TOE_PIVOT,
    entered,
    foot_modes,
)
from gait_systems.pool import PERIODIC_OFFSETS, SCHEMA, TURNED_COLUMNS, FootstepEvent, StageView
from gait_systems.state import GaitWorld
from gait_systems.steering_stage import SteeringProcessor

Array = np.ndarray

CYCLE_RATE = 0.4
"""Largest change of the cycle duration per second of walking (s/s)."""

PARAM_RATE = np.radians(40.0)
"""Largest change per second of the directly used angles (lean, spread, elbow), rad/s."""

PLANNED_COLUMNS = tuple(name for name, col in SCHEMA.items() if col.owner == "planning")
"""The columns the step planner writes (:func:`travel.plan_along_travel` writes them back)."""

class GaitClockProcessor(GaitStage):
    """Advances time. Reads ``params``, ``time_scale``, ``gait_wanted``; writes ``cycle_s`` (moving toward the
    cycle duration at :data:`CYCLE_RATE`, so a new tempo does not jerk), ``tau``, ``t``, ``phase``, the
    crossing masks the legs use and the row's ``gait`` (``gait_from``: the gait it left this sub-step,
    :mod:`gait_systems.kernels.gait_switch`). A steered walker's cycle duration is scaled by its
    ``steer_tempo`` (the steering's speed wish)."""

    stage = "clock"

    def step(self) -> None:
        """Advance every walker's cycle time by ``sub_dt / cycle_duration``."""
        p = self.pool
        s = p.stage_view(self.stage)
        gait = s["gait"]  # the cycle within the gait's envelope (kernels/gaits.py)
        wanted = np.clip(s["params"][:, self.gait.param_col["cycle_duration"]], TABLES.shortest_cycle[gait],
                         TABLES.longest_cycle[gait]) * s["time_scale"]
        tempo = np.where(s["steer_steered"], s["steer_tempo"], 1.0)  # a speed wish
        wanted = wanted * tempo
        cycle = s["cycle_s"]
        cycle += np.clip(wanted - cycle, -CYCLE_RATE * p.step_dt, CYCLE_RATE * p.step_dt)
        wish = s["gait_wanted"]  # the wished gait's envelope, widened as far as the speed wish takes it
        in_envelope = (cycle >= TABLES.shortest_cycle[wish] * s["time_scale"] * np.minimum(tempo, 1.0)) \
            & (cycle <= TABLES.longest_cycle[wish] * s["time_scale"] * np.maximum(tempo, 1.0))
        s["tau_old"][:] = s["tau"]
        step_cycles = p.step_dt / cycle
        hold = s["steer_hold"]
        if np.any(hold):  # a stopping walker's clock halts with its feet side by side
            step_cycles = np.where(hold, np.clip(s["steer_hold_tau"] - s["tau"], 0.0, step_cycles),
                                   step_cycles)
        tau_new, _, t_new, phase_new, crossed = clock.advance_phase(s["tau"], step_cycles,
                                                                    s["gait"])
        # a wished gait is taken when every foot does the same in it (kernels/gait_switch.py)
        gait, phase_new, gait_from = gait_switch.switch_gaits(t_new, phase_new, s["gait"], wish,
                                                              s["plan_gait"], in_envelope)
        s["tau"][:] = tau_new
        s["t"][:] = t_new
        s["gait"][:], s["gait_from"][:] = gait, gait_from
        s["phase"][:] = phase_new
        s["crossed"][:] = crossed
        p.time += p.sub_dt


class TerrainQueryProcessor(GaitStage):
    """Samples the terrain under every foot. Reads ``heel_wf``, ``toe_wf`` (last pose) and
    ``foothold_wf``/``heel_anchor_wf``; writes ``ground_heel_y``, ``ground_toe_y``,
    ``foot_terrain_angle`` (under the foot as it is) and ``ground_pitch`` (the slope under the
    planted foot: from its heel point to where its toe lies when flat)."""

    stage = "terrain"

    def step(self) -> None:
        """One batched terrain query for all feet of all walkers."""
        p = self.pool
        s = p.stage_view(self.stage)
        pts_wf, run = legs.terrain_sample_points(s["phase"], s["gait"], *(s[k] for k in (
            "foothold_wf", "heel_anchor_wf", "foothold_yaw", "foot_yaw", "heel_off_ms", "toe_off_ms",
            "heel_wf", "toe_wf")))
        # One terrain query for heel, toe, planted heel and flat toe of every foot.
        pts = self.gait.to_world(pts_wf)
        g = self.gait.ground.height(pts[..., 0], pts[..., 2])  # the game's terrain, its result checked
        s["ground_heel_y"][:], s["ground_toe_y"][:] = g[..., 0], g[..., 1]
        s["foot_terrain_angle"][:] = foot_ground_angle(pts[..., 0, :], pts[..., 1, :],
                                                            g[..., 0], g[..., 1])
        s["ground_pitch"][:] = np.arctan2(g[..., 3] - g[..., 2], run)


class StepPlanningProcessor(GaitStage):
    """Plans the next step of legs whose planning moment came. Reads leg and pelvis state, the
    steering's step share, target and replanning marks, and the terrain; writes ``foothold_*``, pelvis
    ``keys``, ``plan_stage``, ``steer_closing`` (a closing step), the swing's curves ``swing_height``,
    ``swing_height_raw``, ``swing_rotation`` (moved to start from the foot once the legs began the swing:
    ``swings_started``) and its pace ``swing_timing``, and the least heel rise ``ho_base`` of a planned
    leg's next heel-off and of each heel-off beginning."""

    stage = "planning"

    def __init__(self, gait: GaitWorld) -> None:
        super().__init__(gait)
        self.turn = 0
        """Sub-steps run so far: the pelvis stage plans on even ones, the swing stage on odd ones."""

    def _steered_params(self, a: StageView, walkers: Array, leg: Array) -> dict[str, Array]:
        """Effective parameters with the steering's step length (:func:`step_share.steered_step`;
        a closing step recorded for the stop hold in ``a``, the stage's view)."""
        eff = self.gait.effective_params(walkers)
        eff["step"], a["steer_closing"][walkers, leg] = step_share.steered_step(
            eff["step"], a["steer_scale"][walkers], a["steer_has_target"][walkers],
            a["steer_target"][walkers], a["origin_ws"][walkers][:, ::2], a["heading"][walkers],
            a["foothold_wf"][walkers, 1 - leg, 0])
        last = a["foothold_wf"][walkers, 1 - leg, 0] - a["foothold_wf"][walkers, leg, 0]
        eff["step"] = gait_switch.switching_step(eff["step"], a["gait"][walkers], a["gait_wanted"][walkers],
                                                 last)
        return eff

    def _plan_step(self, s: dict[str, Array], walkers: Array, leg: Array, body_yaw: Array | None,
                   ground: planning.Ground) -> None:
        """:func:`planning.plan_steps` of legs ``leg`` of rows ``walkers`` of ``s`` (the stage's view, or its
        rows turned into their travel frame: :func:`travel.plan_along_travel`)."""
        eff = self._steered_params(s, walkers, leg)
        turned = np.zeros(walkers.size, dtype=bool) if body_yaw is None else foot_turn.wants_turn(body_yaw)
        # a foot changes model only as its swing starts (legs.enter_phases): a step replanned in the air (a
        # frame turned mid-swing) lands on the foot the leg has, or its target yaw would be pi off
        airborne = TABLES.foot[s["gait"][walkers], s["phase"][walkers, leg]] == AIRBORNE
        turned = np.where(airborne, s["foot_turned"][walkers, leg] != 0.0, turned)
        eff["turn_next"] = turned.astype(float)
        eff["heel_off"], eff["toe_off"], eff["toe_len"] = foot_turn.foot_geometry(
            s["heel_rest_ms"][walkers, leg], s["toe_rest_ms"][walkers, leg], s["toe_len_rest"][walkers, leg],
            turned)
        if body_yaw is not None:
            eff["step"] = travel.side_step_length(eff["step"], body_yaw,
                                                  s["thigh_len"][walkers, leg] + s["shin_len"][walkers, leg])
            eff["width"] = travel.side_step_width(eff["width"], eff["step"], body_yaw,
                                                  travel.SIDE_STEP_GAP + travel.TURNED_GAP * turned)
            crouch = travel.SIDE_CROUCH * np.abs(np.sin(body_yaw)) * s["len_scale"][walkers]
            eff["height"] = eff["height"] - crouch
        planning.plan_steps(s, walkers, leg, eff, ground, body_yaw)

    def step(self) -> None:
        """Start the swings begun from the feet as they were (:func:`planning.start_swings_from_feet`), plan
        every leg due (:meth:`_plan`), then set the least heel rise of the heel-offs beginning."""
        p = self.pool
        if np.any(p.view("swings") != p.view("swings_started")):
            planning.start_swings_from_feet(p.stage_view(self.stage))
        modes = foot_modes(p.view("phase"), p.view("gait"))  # what each foot does (the plans keep phases)
        self._plan(modes)
        self._heel_off_bases(p.view("crossed") & (modes == TOE_PIVOT))

    def _heel_off_bases(self, rising: Array) -> None:
        """``ho_base`` of the legs ``rising`` ``(W, 2)``, which entered heel-off this sub-step: the least heel
        rise (:func:`heel_off.heel_off_base`) of the walker's step (:func:`travel.heel_off_step`), after the
        plans, which read a beginning heel-off's as it was; and its ``ho_level`` no more than the walker's
        steps now are the walk's own (:func:`reach.own_steps`: a stop decided after the plan took the level
        walk's heel-off, which held the heel down as the hips fell and then straightened the knee 11 deg a
        frame as they went on over the foot)."""
        w = np.nonzero(np.any(rising, axis=1))[0]
        if not w.size:
            return
        s = self.pool.stage_view(self.stage)
        step = travel.heel_off_step(s["params"][w, self.gait.param_col["step_length"]] * s["len_scale"][w],
                                    s["steer_scale"][w], s["travel_yaw"][w], s["foothold_wf"][w])
        base = heel_off.heel_off_base(step, s["thigh_len"][w].mean(axis=1) + s["shin_len"][w].mean(axis=1),
                                      np.linalg.norm(s["toe_off_ms"][w], axis=-1).mean(axis=1))
        s["ho_base"][w] = np.where(rising[w], base[:, None], s["ho_base"][w])
        own = reach.own_steps(s["steer_scale"][w])[:, None]
        s["ho_level"][w] = np.where(rising[w], np.minimum(s["ho_level"][w], own), s["ho_level"][w])

    def _plan(self, modes: Array) -> None:
        """Plan (batched) every leg due: the pelvis stage in heel-off past its walker's offset, the
        swing stage a little later; both at once for a leg already entering swing. The two stages
        take turns by sub-step (each waits at most one for its turn), so a frame pays the fixed cost
        of one planning call, not two (about 2.5 ms of numpy's per-call cost). ``modes``: each foot's
        behaviour (:func:`foot_modes`)."""
        p = self.pool
        gait = p.view("gait")
        window = TABLES.plan_window[gait]
        start = window[:, 0:1] + (window[:, 1:2] - window[:, 0:1]) * p.view("plan_offset")[:, None]
        t, stage = p.view("t"), p.view("plan_stage")
        landed = p.view("crossed") & (modes == HEEL_PIVOT)
        stage[landed | p.view("steer_replan")] = planning.PELVIS_DUE  # a landing; a frame turned since
        switched = np.nonzero(p.view("gait_from") != gait_switch.NO_SWITCH)[0]
        if switched.size:  # a new gait joins the old (its keys, the swing in flight, the next step)
            gait_switch.plan_switch(p.stage_view(self.stage), switched, self.gait.effective_params(switched),
                                    self.gait.ground_wf(switched))
        swinging = modes == AIRBORNE
        rolling = modes == TOE_PIVOT
        pelvis_turn = np.bool_(self.turn % 2 == 0)
        self.turn += 1
        first = (stage == planning.PELVIS_DUE) & ((rolling & (t >= start) & pelvis_turn) | swinging)
        later = rolling & (t >= start + planning.SWING_PLAN_DELAY) & ~first & ~pelvis_turn
        second_due = (stage == planning.SWING_DUE) & (later | swinging)
        if not (np.any(first) or np.any(second_due)):
            return
        s = p.stage_view(self.stage)  # one view for both planners
        planner = TABLES.planner[gait]
        for kind, (steps, swings) in enumerate(PLANNERS):
            mine = (planner == kind)[:, None]
            if np.any(first & mine):
                walkers, leg = np.nonzero(first & mine)
                if steps is planning.plan_steps:  # the walk plans along each row's travel direction
                    travel.plan_along_travel(s, walkers, leg, self._plan_step, self.gait.ground_wf,
                                             self.gait.ground.height, TURNED_COLUMNS, PLANNED_COLUMNS)
                else:
                    eff = self._steered_params(s, walkers, leg)
                    steps(s, walkers, leg, eff, self.gait.ground_wf(walkers))
            second = (stage == planning.SWING_DUE) & (later | swinging) & mine
            if np.any(second):
                self._plan_swings(s, swings, *np.nonzero(second))

    def _plan_swings(self, s: StageView, swings: Callable[..., None], walkers: Array, leg: Array) -> None:
        """The swing planning ``swings`` of legs ``leg`` of ``walkers``, with fewer samples for far walkers
        (level of detail)."""
        lod = self.gait.lod
        cheap = lod is not None and lod.settings.far_swing_samples != planning.SAMPLES
        far = lod.far(self.gait, walkers) if cheap else np.zeros(walkers.size, dtype=bool)
        for rows, samples in ((~far, planning.SAMPLES),
                              (far, lod.settings.far_swing_samples if cheap else planning.SAMPLES)):
            if np.any(rows):
                w, lg = walkers[rows], leg[rows]
                swings(s, w, lg, self.gait.effective_params(w), self.gait.ground_wf(w), samples)


PLANNERS: tuple[tuple[Callable[..., None], Callable[..., None]], ...] = (
    (planning.plan_steps, planning.plan_swings),
    (run_planning.plan_run_steps, run_planning.plan_run_swings),
)
"""The step planners (first and second stage) in :data:`gait_systems.kernels.gaits.PLANNERS` order: a row
plans with the one its gait table names."""


class PelvisProcessor(GaitStage):
    """Moves the pelvis. Reads ``tau``, ``keys`` (at its ``gait``'s key times), ``curves``; writes
    ``pelvis_wf``, ``pelvis_rot_wf`` (the hips, which the legs pose), ``pelvis_angles`` and swaps in changed
    curves when their cycle wraps."""

    stage = "pelvis"

    def step(self) -> None:
        """Evaluate the keyed translation and the rotation curves."""
        p = self.pool
        s = p.stage_view(self.stage)
        tau = s["tau"]
        x_new = pelvis.periodic_x(tau, PERIODIC_OFFSETS)
        x_old = pelvis.periodic_x(s["tau_old"], PERIODIC_OFFSETS)
        pelvis.advance_periodic_curves(s["curves"], s["curves_target"], x_old, x_new)
        values = pelvis.evaluate_periodic(s["curves"], x_new)
        travel.facing_swings(values, s["swing_back"])  # walking backward, reversed (kernels/travel.py)
        s["curve_values"][:] = values
        angles = values[:, :3]
        s["pelvis_angles"][:] = angles
        # the keys' frame: the body's, turned to the travel direction (kernels/travel.py)
        pos = pelvis.pelvis_position(tau, s["keys"], s["steer_yaw_offset"] + s["travel_yaw"], gait=s["gait"])
        s["pelvis_wf"][:] = pos
        s["pelvis_rot_wf"][:] = yaw_roll_pitch_matrix(angles[:, 0] + s["steer_yaw_offset"], angles[:, 1],
                                                      -angles[:, 2])


class LegsProcessor(GaitStage):
    """Leg phases and IK. Reads the clock's crossings, terrain samples, plans and the pelvis; writes foot
    state, ``ankle_target_wf``, ``heel_wf``/``toe_wf``, the pose's hips (the pelvis's, lowered where it
    would over-stretch a planted leg) and leg joints, and footstep events."""

    stage = "legs"

    def step(self) -> None:
        """Phase entries at their boundaries, then every foot at its new time, then IK."""
        p = self.pool
        s = p.stage_view(self.stage)
        crossed = s["crossed"]
        phase, t = s["phase"], s["t"]
        pos, rot = s["joint_pos_wf"], s["joint_rot_wf"]
        hips = CJ["hips"]
        pos[:, hips], rot[:, hips] = s["pelvis_wf"], s["pelvis_rot_wf"]
        hip_rel = s["rest_rel_ms"][:, [CJ["thigh.L"], CJ["thigh.R"]]]
        hip_wf = pos[:, hips, None] + np.einsum("wij,wkj->wki", rot[:, hips], hip_rel)
        rate = travel.lift_share(s["travel_yaw"])
        legs.enter_phases(s, phase, crossed, hip_wf, self.pool.step_dt, lift_share=rate)
        self._record_events(s, crossed, phase)
        legs.evaluate_feet(s, t, phase, hip_wf, self.pool.step_dt, lift_share=rate)
        s["toe_bend"][:] = foot_turn.toes_on_ground(s["toe_bend"], s["foot_pitch"], s["ground_pitch"],
                                                    s["foot_turned"],
                                                    lambda: foot_turn.toes_down(s["gait"], phase, t))
        stance_limits.limit_dorsiflexion(s, t, phase, hip_wf, self.pool.step_dt)
        stance_limits.keep_stance_in_reach(s, phase, pos, hip_wf, self.pool.step_dt)
        knee, ankle, hinge, heel, toe = legs.leg_chains(
            hip_wf, s["ankle_target_wf"], s["foot_yaw"], s["foot_pitch"], s["thigh_len"], s["shin_len"],
            s["heel_off_ms"], s["toe_off_ms"], s["knee_flex"], s["foot_turned"])
        pose.pose_legs(pos, rot, knee, ankle, hinge, *foot_turn.real_foot_angles(
            s["foot_yaw"], s["foot_pitch"], s["toe_bend"], s["foot_turned"]), s["rest_rel_ms"],
            s["rest_bone_frames_ms"])
        s["heel_wf"][:], s["toe_wf"][:] = heel, toe
        stance_limits.roll_feet(s, pos, rot, self.gait.ground_wf(np.arange(self.pool.count)),
                                self.pool.step_dt)

    def _record_events(self, s: dict[str, Array], crossed: Array, phase: Array) -> None:
        strike = entered(crossed, phase, s["gait"], HEEL_PIVOT)
        lift = entered(crossed, phase, s["gait"], AIRBORNE)
        if not (np.any(strike) or np.any(lift)):
            return
        for mask, kind, where in ((strike, "heel_strike", "heel_anchor_wf"),
                                  (lift, "toe_off", "toe_anchor_wf")):
            w, leg = np.nonzero(mask)
            if w.size == 0:
                continue
            pts = self.gait.to_world(s[where][w, leg], rows=w)
            events = [FootstepEvent(int(s["entity"][w[i]]), "LR"[leg[i]], kind, self.pool.time, pts[i])
                      for i in range(w.size)]
            self.pool.events.extend(events)
            self.gait.footsteps.publish(events)  # every subscribed queue keeps them until read


class UpperBodyProcessor(GaitStage):
    """Trunk, head and arms. Reads pelvis angles, arm curve values, smoothed lean/spread/elbow;
    writes the trunk, head and arm rows of the pose."""

    stage = "upper_body"

    def step(self) -> None:
        """Move the directly used angles toward their parameters, then pose the upper body."""
        p = self.pool
        s = p.stage_view(self.stage)
        col = self.gait.param_col
        params = s["params"]
        limit = PARAM_RATE * p.step_dt
        for name, field in (("lean", "trunk_lean"), ("spread", "arm_spread"),
                            ("elbow_min", "max_elbow_extension")):
            cur = s[name]
            cur += np.clip(np.radians(params[:, col[field]]) - cur, -limit, limit)
        values = s["curve_values"]
        arm_len = np.stack([s["upper_arm_len"], s["forearm_len"]], axis=-1)
        upper_body.pose_upper_body(
            s["joint_pos_wf"], s["joint_rot_wf"], s["pelvis_angles"], s["lean"],
            s["spread"], s["elbow_min"], values[:, 3:5], values[:, 5:7], s["rest_rel_ms"],
            s["trunk_lengths"], s["arm_hang_ms"], s["arm_hinge_ms"], s["arm_flexion"],
            arm_len, s["rest_bone_frames_ms"], s["steer_yaw_offset"])


class PoseProcessor(GaitStage):
    """World matrices of every model joint, once a frame after its sub-steps. Reads the posed
    canonical joints; writes the per-model :class:`gait_systems.world.PoseBatch` list
    :func:`gait_systems.walker_poses` returns."""

    stage = "pose"
    once_per_frame = True

    def step(self) -> None:
        """Retarget the canonical pose onto each model's skeleton."""
        self.gait.write_poses()


GAIT_PIPELINE: tuple[type[GaitStage], ...] = (
    GaitClockProcessor,
    SteeringProcessor,
    TerrainQueryProcessor,
    StepPlanningProcessor,
    PelvisProcessor,
    LegsProcessor,
    UpperBodyProcessor,
    PoseProcessor,
)
"""The gait stages in run order, declared once (:class:`gait_systems.frame.GaitSystem` runs them)."""
