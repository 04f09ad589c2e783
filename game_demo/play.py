"""The game on the demo's walkers: the player's keys become a ``WalkIntent``, the others wander on paths.

:func:`start_game` turns a demo state into a game (the first walker is the
player); :func:`game_step` runs once per simulation step after
``esper.process``. The rules themselves live in :mod:`game_demo.game`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import esper
import numpy as np

import gait_systems
from engine.render.marker_shapes import Markers
from engine.terrain.base import Terrain
from gait_systems.components import GaitParamsComponent
from game_demo.game import REACH_RADIUS, BeaconRun, CourseSpots, PlayerSteering, SteerKeys, StuckWatch
from game_demo.terrains import COURSE, CourseLayout

WANDER_LEGS = 3
"""Waypoints per wanderer path; a new path is given when one is done."""

BEACON_COLOR = (1.0, 0.62, 0.1, 0.8)
UPCOMING_COLOR = (0.25, 0.55, 1.0, 0.45)
_MARKER_SINK = 0.15
"""Markers start this far below the ground so that slopes show no gap under them, metres."""


@dataclass
class Game:
    """The running game.

    Attributes:
        player: the walker the keys steer.
        keys: the steering keys held now (the window writes them).
        steering: the player's desired speed and heading.
        run: beacons, clock and score.
        spots: random places on the course (beacons, wanderer waypoints).
        seed: the seed of this run's beacons and paths (R plays again with the next one).
        layout: the course's layout.
        stuck: watches the wanderers for ones that make no headway (they get a new path).
    """

    player: int
    keys: SteerKeys
    steering: PlayerSteering
    run: BeaconRun
    spots: CourseSpots
    seed: int
    layout: CourseLayout = field(default=COURSE)
    stuck: StuckWatch = field(default_factory=StuckWatch)


def _xz(entity: int) -> tuple[float, float]:
    root = gait_systems.probe(entity).root_ws
    return float(root[0]), float(root[2])


def wanderer_positions(game: Game) -> dict[int, tuple[float, float]]:
    """Entity -> world ``(x, z)`` of every walker but the player, from the gait's latest poses."""
    out = {}
    for batch in gait_systems.walker_poses():
        roots = np.asarray(batch.joint_ws[:, 0, :3, 3], dtype=float)
        for entity, (x, _, z) in zip(np.asarray(batch.entities).tolist(), roots.tolist(), strict=True):
            if entity != game.player:
                out[entity] = (x, z)
    return out


def start_game(walkers: list[int], seed: int = 1, layout: CourseLayout = COURSE) -> Game:
    """A new game: ``walkers[0]`` (standing, facing its heading) is the player, the others wander.

    Raises:
        ValueError: no walkers.
    """
    if not walkers:
        raise ValueError("start_game: need at least one walker (the player)")
    player = walkers[0]
    heading = float(gait_systems.probe(player).heading)
    steering = PlayerSteering(0.0, heading)
    esper.add_component(player, gait_systems.WalkIntent(speed=0.0, heading=heading))
    if esper.has_component(player, gait_systems.PathFollower):
        esper.remove_component(player, gait_systems.PathFollower)
    spots = CourseSpots(layout, np.random.default_rng(seed))
    run = BeaconRun(spots.beacons(), _xz(player))
    game = Game(player, SteerKeys(), steering, run, spots, seed, layout)
    give_paths(game, walkers)
    return game


def give_paths(game: Game, walkers: list[int]) -> list[int]:
    """Give every wanderer without a path, or whose path is done, a new one; returns those given one."""
    given = []
    for entity in walkers:
        if entity == game.player:
            continue
        follower = (esper.component_for_entity(entity, gait_systems.PathFollower)
                    if esper.has_component(entity, gait_systems.PathFollower) else None)
        if follower is not None and not follower.done:
            continue
        path = game.spots.wander_path(_xz(entity), WANDER_LEGS)
        speed = float(esper.component_for_entity(entity, GaitParamsComponent).params.speed)
        esper.add_component(entity, gait_systems.PathFollower(waypoints=path, speed=speed))
        given.append(entity)
    return given


def game_step(game: Game, walkers: list[int], dt: float) -> bool:
    """One step of ``dt`` seconds: steer the player from the held keys, renew paths, run the clock.

    Returns:
        True when the player reached a beacon this step.
    """
    probe = gait_systems.probe(game.player)
    intent = esper.component_for_entity(game.player, gait_systems.WalkIntent)
    if game.run.over:
        intent.speed = 0.0
    else:
        game.steering.update(game.keys, dt, float(probe.heading))
        intent.speed, intent.heading = game.steering.speed(game.keys), game.steering.heading
    for entity in game.stuck.update(wanderer_positions(game), dt):
        if esper.has_component(entity, gait_systems.PathFollower):
            esper.component_for_entity(entity, gait_systems.PathFollower).done = True
    give_paths(game, walkers)
    return game.run.update((float(probe.root_ws[0]), float(probe.root_ws[2])), dt)


def beacon_markers(game: Game, terrain: Terrain) -> Markers:
    """What to draw for the beacons: the lit one as a tall pillar in a reach ring, the next one faint.

    Nothing (no markers) once the run is over.
    """
    if game.run.over:
        return Markers.concatenate([])
    (bx, bz), (ux, uz) = game.run.beacon, game.run.upcoming
    ground = np.asarray(terrain.height(np.array([bx, bx, ux]), np.array([bz, bz, uz])), dtype=float)
    base = np.stack([[bx, bx, ux], ground - _MARKER_SINK, [bz, bz, uz]], axis=-1)
    return Markers(base, radius=[0.3, REACH_RADIUS, 0.18], height=[6.0, 0.45, 3.5],
                   color=[BEACON_COLOR, BEACON_COLOR[:3] + (0.55,), UPCOMING_COLOR])
