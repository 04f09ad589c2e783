"""Compile the walking's numba kernels ahead of the first game: :func:`warm_up` with the game's model.

A first start of a new version otherwise compiles every kernel as it is first used (about a minute
and a half on two cores) before the first frame. :func:`warm_up` walks a few walkers for a few seconds
on the terrain kinds a game uses (a 1-D profile, rough ground, a 2-D height field), steered and not,
running and walking sideways, with and without level of detail, so that every kernel is compiled with
the argument types a game passes and written to the cache (:func:`engine.maths.compiled.cache_dir`);
later starts load them.
It runs in an esper world of its own, deleted afterwards, so a game's world is left as it was.

The demo's ``python -m game_demo.warmup`` (run by ``scripts/setup.sh``) does it on the shipped adult
with a progress bar; a game of its own calls :func:`warm_up` (or :func:`warm_up_in_background` behind a
loading screen) with one of its own models.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

import esper

import gait_systems
from engine.assets import Model
from engine.maths import triangulate
from engine.terrain import flat_profile, hills_heightfield, midpoint_displacement_profile

WORLD = "gait_systems_warmup"
"""The esper world the warm-up walks in."""


def _terrains() -> list:
    return [flat_profile(), midpoint_displacement_profile(0.3, seed=2, length=60.0, start=-10.0),
            hills_heightfield((40.0, 12.0), 0.5, roughness=0.6, seed=3, origin=(-10.0, -6.0))]


def warm_up(model: Model, seconds: float = 2.0) -> None:
    """Walk the workload once with walkers of ``model`` (any humanoid :func:`gait_systems.spawn_walker`
    takes): every kernel is compiled or loaded from the cache on the way."""
    before = esper.current_world
    names = sorted(gait_systems.presets)
    triangulate.compile_kernels()  # the model loaders' one kernel pair: model files differ in what they need
    try:
        for t, terrain in enumerate(_terrains()):
            esper.switch_world(WORLD)
            gait_systems.install_gait_systems(terrain)
            walkers = [gait_systems.spawn_walker(model, gait_systems.presets[names[k % len(names)]],
                                                 position=(0.5 * k, 1.5 * k - 1.5), heading=0.1 * k)
                       for k in range(3)]
            esper.add_component(walkers[1], gait_systems.WalkIntent(speed=1.6, heading=0.4))
            esper.add_component(walkers[2], gait_systems.PathFollower(waypoints=[(4.0, 2.0), (8.0, -1.0)]))
            runner = gait_systems.spawn_walker(model, gait_systems.run_presets["jog"], position=(-2.0, 3.0))
            sideways = gait_systems.spawn_walker(model, gait_systems.presets[names[0]], position=(-2.0, -3.0))
            esper.add_component(runner, gait_systems.WalkIntent(heading=0.2))
            esper.add_component(sideways, gait_systems.WalkIntent(speed=0.5, heading=1.2, facing=-0.3))
            if t == len(_terrains()) - 1:
                gait_systems.set_lod(gait_systems.LodSettings(near_distance=1.0), listener=(0.0, 0.0))
            for _ in range(int(seconds * 60)):
                esper.process(1.0 / 60.0)
                gait_systems.walker_poses()
            gait_systems.probe(walkers[0])
            gait_systems.footstep_events()
            gait_systems.walker_transforms()
            esper.switch_world(before)
            esper.delete_world(WORLD)
    finally:
        if esper.current_world != before:
            esper.switch_world(before)


def warm_up_in_background(model: Model, done: Callable[[BaseException | None], None]) -> threading.Thread:
    """Run :func:`warm_up` of ``model`` in a daemon thread and call ``done(error or None)`` at its end
    (for a loading screen that keeps drawing meanwhile; :func:`engine.maths.compiled.compiled_kernels`
    is the progress)."""

    def work() -> None:
        try:
            warm_up(model)
        except BaseException as exc:  # handed to the caller, who decides
            done(exc)
        else:
            done(None)

    thread = threading.Thread(target=work, name="gait-warmup", daemon=True)
    thread.start()
    return thread
