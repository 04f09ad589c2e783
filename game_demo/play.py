"""The game on the demo's walkers: the player's keys become a ``WalkIntent``, the others wander on paths.

:func:`start_game` turns a demo state's walkers into a game (the first walker is the player);
:func:`game_step` runs once per simulation step after ``esper.process``. The rules themselves live
in :mod:`game_demo.game`, the playing area in :mod:`game_demo.arena`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import esper
import numpy as np

import gait_systems
from engine.render.highlight import Highlight
from engine.render.marker_shapes import Markers
from engine.terrain.base import Terrain
from gait_systems.components import GaitParamsComponent
from gait_systems.params import GaitParams
from game_demo.arena import Arena
from game_demo.game import (
    LOOK_CHANCE,
    REACH_RADIUS,
    START_TIME_S,
    BeaconRun,
    CourseSpots,
    LookAround,
    MouseFacing,
    PlayerSteering,
    SteerKeys,
    StuckWatch,
)
from game_demo.terrains import CourseLayout

WANDER_LEGS = 3
"""Waypoints per wanderer path; a new path is given when one is done."""

JOG_SHARE = 0.25
"""Share of the wanderers' paths jogged (the ``jog`` running preset) rather than walked."""

BEACON_COLOR = (1.0, 0.62, 0.1, 0.8)
UPCOMING_COLOR = (0.25, 0.55, 1.0, 0.45)
PLAYER_COLOR = (0.2, 0.85, 1.0)
"""The player's dashed ring on the ground (the selection's is solid orange); the HUD's arrow has it too."""
_MARKER_SINK = 0.15
"""Markers start this far below the ground so that slopes show no gap under them, metres."""


@dataclass
class Game:
    """The running game.

    Attributes:
        player: the walker the keys steer.
        keys: the steering keys held now (the window writes them).
        steering: the player's desired speed and aim.
        run: beacons, clock and score.
        spots: random places on the arena (beacons, wanderer waypoints).
        seed: the seed of this run's beacons and paths (play again takes the next one).
        arena: where the game is played (the player is fenced in, spots are on reachable ground).
        stuck: watches the wanderers for ones that make no headway (they get a new path).
        started: the player has taken a first step: the clock runs from then on.
        mouse: the second control mode, facing the mouse cursor (M).
        walk_params: entity -> the parameters a jogging wanderer walks with again.
        jogs: the random draws of which wanderer paths are jogged (:data:`JOG_SHARE`).
        looking: wanderers standing to look around (entity -> what they look at next), between paths.
    """

    player: int
    keys: SteerKeys
    steering: PlayerSteering
    run: BeaconRun
    spots: CourseSpots
    seed: int
    arena: Arena
    stuck: StuckWatch = field(default_factory=StuckWatch)
    started: bool = False
    mouse: MouseFacing = field(default_factory=MouseFacing)
    walk_params: dict[int, GaitParams] = field(default_factory=dict)
    jogs: np.random.Generator = field(default_factory=lambda: np.random.default_rng(7))
    looking: dict[int, LookAround] = field(default_factory=dict)


def set_running(game: Game, entity: int, run: GaitParams | None) -> None:
    """Give walker ``entity`` the running parameters ``run`` (it runs within a stride), or, with None,
    the walking ones it had before (it walks again); nothing when it is already so."""
    params = esper.component_for_entity(entity, GaitParamsComponent).params
    if run is not None and entity not in game.walk_params:
        game.walk_params[entity] = params
        gait_systems.set_params(entity, run)
    elif run is None and entity in game.walk_params:
        gait_systems.set_params(entity, game.walk_params.pop(entity))


def _xz(entity: int) -> tuple[float, float]:
    root = gait_systems.probe(entity).root_ws
    return float(root[0]), float(root[2])


def player_xz(game: Game) -> tuple[float, float]:
    """World ``(x, z)`` of the player's hips."""
    return _xz(game.player)


def wanderer_positions(game: Game) -> dict[int, tuple[float, float]]:
    """Entity -> world ``(x, z)`` of every walker but the player, from the gait's latest poses."""
    out = {}
    for batch in gait_systems.walker_poses():
        roots = np.asarray(batch.joint_ws[:, 0, :3, 3], dtype=float)
        for entity, (x, _, z) in zip(np.asarray(batch.entities).tolist(), roots.tolist(), strict=True):
            if entity != game.player:
                out[entity] = (x, z)
    return out


def start_game(walkers: list[int], arena: Arena, seed: int = 1, layout: CourseLayout | None = None,
               cruise_control: bool = False, start_time: float = START_TIME_S) -> Game:
    """A new game: ``walkers[0]`` (standing, facing its heading) is the player, the others wander.

    Args:
        walkers: the walkers, the player first.
        arena: the playing area of the terrain they walk on.
        seed: seed of the beacons and wanderer paths.
        layout: the course's layout when playing on it (beacons on the stair hill and ramp tops).
        cruise_control: the up/down keys set a speed that is kept (default: walk while held).
        start_time: the clock at the start, seconds.

    Raises:
        ValueError: no walkers.
    """
    if not walkers:
        raise ValueError("start_game: need at least one walker (the player)")
    player = walkers[0]
    heading = float(gait_systems.probe(player).heading)
    steering = PlayerSteering(heading, cruise_control=cruise_control)
    esper.add_component(player, gait_systems.WalkIntent(speed=0.0, heading=heading))
    if esper.has_component(player, gait_systems.PathFollower):
        esper.remove_component(player, gait_systems.PathFollower)
    spots = CourseSpots(arena, np.random.default_rng(seed), layout)
    run = BeaconRun(spots.beacons(), _xz(player), time_left=float(start_time))
    game = Game(player, SteerKeys(), steering, run, spots, seed, arena)
    give_paths(game, walkers)
    return game


def give_paths(game: Game, walkers: list[int]) -> list[int]:
    """Give every wanderer without a path, or whose path is done, a new one (one in
    :data:`game_demo.game.LOOK_CHANCE` whose path is done first stands and looks around); returns those
    given one."""
    given = []
    for entity in walkers:
        if entity == game.player or entity in game.looking:
            continue
        follower = (esper.component_for_entity(entity, gait_systems.PathFollower)
                    if esper.has_component(entity, gait_systems.PathFollower) else None)
        if follower is not None and not follower.done:
            continue
        if follower is not None and game.spots.rng.random() < LOOK_CHANCE:
            look = game.looking[entity] = LookAround.from_heading(float(gait_systems.probe(entity).heading))
            esper.remove_component(entity, gait_systems.PathFollower)
            set_running(game, entity, None)  # (a runner ignores a facing)
            esper.add_component(entity, gait_systems.WalkIntent(speed=0.0, facing=look.facings[0]))
            continue
        if esper.has_component(entity, gait_systems.WalkIntent):  # (done looking around)
            esper.remove_component(entity, gait_systems.WalkIntent)
        path = game.spots.wander_path(_xz(entity), WANDER_LEGS)
        set_running(game, entity, gait_systems.run_presets["jog"] if game.jogs.random() < JOG_SHARE else None)
        speed = float(esper.component_for_entity(entity, GaitParamsComponent).params.speed)
        esper.add_component(entity, gait_systems.PathFollower(waypoints=path, speed=speed))
        given.append(entity)
    return given


def game_step(game: Game, walkers: list[int], dt: float) -> bool:
    """One step of ``dt`` seconds: steer the player from the held keys (fenced in at the ground's edge),
    renew paths, run the clock (from the player's first step on).

    Returns:
        True when the player reached a beacon this step.
    """
    probe = gait_systems.probe(game.player)
    intent = esper.component_for_entity(game.player, gait_systems.WalkIntent)
    x, z = float(probe.root_ws[0]), float(probe.root_ws[2])
    move = game.mouse.move(game.keys) if game.mouse.on else None
    if game.run.over:
        intent.speed = 0.0
    elif game.mouse.on:  # facing the cursor, the keys moving the walker across the screen
        heading, speed = move if move is not None else (intent.heading, 0.0)
        heading, share = game.arena.fence(x, z, heading)
        intent.speed, intent.heading = speed * share, heading
        intent.look_at = game.mouse.look_at
        intent.facing = float(probe.heading) if game.mouse.look_at is None else None
    else:
        game.steering.update(game.keys, dt, float(probe.heading))
        heading, share = game.arena.fence(x, z, game.steering.heading)
        intent.speed, intent.heading = game.steering.speed(game.keys) * share, heading
        intent.facing = intent.look_at = None
    # (Shift asks game.RUN_SPEED: past the walker's run speed it runs, gait_systems.intent_gaits)
    for entity in game.stuck.update(wanderer_positions(game), dt):
        if esper.has_component(entity, gait_systems.PathFollower):
            esper.component_for_entity(entity, gait_systems.PathFollower).done = True
    look_around(game, dt)
    give_paths(game, walkers)
    walks = game.keys.forward or game.steering.speed(game.keys) > 0.0 or move is not None
    game.started = game.started or walks
    return game.run.update((x, z), dt) if game.started else False


def look_around(game: Game, dt: float) -> None:
    """Turn the wanderers looking around to their next facing; those done are left for a new path."""
    for entity, look in list(game.looking.items()):
        facing = look.step(dt) if esper.entity_exists(entity) else None
        if facing is None:
            del game.looking[entity]
        else:
            esper.component_for_entity(entity, gait_systems.WalkIntent).facing = facing


def beacon_markers(game: Game, terrain: Terrain) -> Markers:
    """What to draw for the beacons: the lit one as a tall pillar in a reach ring, the next one faint;
    nothing once the run is over."""
    if game.run.over:
        return Markers.concatenate([])
    (bx, bz), (ux, uz) = game.run.beacon, game.run.upcoming
    x, z = np.array([bx, bx, ux]), np.array([bz, bz, uz])
    base = np.stack([x, np.asarray(terrain.height(x, z), dtype=float) - _MARKER_SINK, z], axis=-1)
    return Markers(base, radius=[0.3, REACH_RADIUS, 0.18], height=[6.0, 0.45, 3.5],
                   color=[BEACON_COLOR, BEACON_COLOR[:3] + (0.55,), UPCOMING_COLOR])


def player_highlight(game: Game, batches: list) -> Highlight | None:
    """The player's ring (dashed, :data:`PLAYER_COLOR`) in the drawn ``batches``, or None when not drawn."""
    for i, batch in enumerate(batches):
        rows = np.nonzero(np.asarray(batch.entities) == game.player)[0]
        if rows.size:
            return Highlight(i, int(rows[0]), color=PLAYER_COLOR, dashed=True)
    return None
