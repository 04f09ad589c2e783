"""A small game built on pyglet-gait's public API: what docs/YOUR_OWN_GAME.md describes, in one file.

Its own terrain (a meadow of sine hills), its own components and processors (wandering,
a population that comes and goes, footstep sounds as events, moods that change the
walk), 20 walkers of the three shipped characters, a camera on one walker's head
(over its shoulder) and, at the end, that walker's next seconds exported as a glTF clip.

Run ``python examples/own_game.py`` for a window, or off-screen with a frame limit:
``python examples/own_game.py --frames 600 --screenshot own_game.png --export walk.glb``.
"""

from __future__ import annotations

import argparse
import math
import os
from dataclasses import dataclass

import pyglet

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--frames", type=int, help="run this many frames (1/60 s each), then exit")
parser.add_argument("--screenshot", help="save the last frame as this PNG")
parser.add_argument("--export", help="at the end, bake the hero's next 2 s into this .glb/.gltf/.bvh")
parser.add_argument("--walkers", type=int, default=20, help="population kept alive (default 20)")
parser.add_argument("--seed", type=int, default=7)
args = parser.parse_args()
if not os.environ.get("DISPLAY"):  # no screen: draw off-screen; must precede engine.render / engine.app
    pyglet.options["headless"] = True

import esper  # noqa: E402
import numpy as np  # noqa: E402

import gait_systems  # noqa: E402
from assets import character_path  # noqa: E402
from engine.app import FixedStepClock, run  # noqa: E402
from engine.assets import load_model  # noqa: E402
from engine.render.camera import OrbitCamera  # noqa: E402
from engine.render.scene import SceneRenderer  # noqa: E402

STEP_S = 1.0 / 60.0
WALK = gait_systems.GAIT_PRIORITY  # the walk's esper priority: the game's processors go above or below it
rng = np.random.default_rng(args.seed)


class Meadow:
    """The game's own terrain: gentle hills, y = 0.25 sin(x / 4) + 0.15 sin(z / 3 + x / 7) metres."""

    def height(self, x, z):
        x, z = np.asarray(x, dtype=float), np.asarray(z, dtype=float)
        return 0.25 * np.sin(x / 4.0) + 0.15 * np.sin(z / 3.0 + x / 7.0)

    def normal(self, x, z):  # for the renderer's ground mesh only: the walk reads heights
        x, z = np.asarray(x, dtype=float), np.asarray(z, dtype=float)
        dx = 0.25 / 4.0 * np.cos(x / 4.0) + 0.15 / 7.0 * np.cos(z / 3.0 + x / 7.0)
        dz = 0.15 / 3.0 * np.cos(z / 3.0 + x / 7.0)
        n = np.stack([-dx, np.ones_like(dx), -dz], axis=-1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)


# -- the game's own components (plain data) ---------------------------------------------------------
@dataclass
class Wanderer:
    """Walks to random points within ``radius`` of ``home``."""

    home: tuple[float, float]
    radius: float = 6.0


@dataclass
class Lifetime:
    """Seconds left before the walker leaves the meadow."""

    seconds: float


@dataclass
class Mood:
    """The preset the walker walks with now, and when it changes."""

    preset: str
    change_in: float


@dataclass
class Kind:
    """Which shipped character the walker is."""

    name: str


# -- the game's own processors ----------------------------------------------------------------------
class Population(esper.Processor):
    """Keeps ``count`` walkers alive: despawns those whose lifetime ran out, spawns new ones. Runs
    before the walk (priority above GAIT_PRIORITY), like anything that spawns or despawns."""

    def __init__(self, models: dict[str, object], count: int) -> None:
        self.models, self.count = models, count
        self.spawned = self.despawned = 0

    def process(self, dt: float) -> None:
        for entity, life in esper.get_component(Lifetime):
            life.seconds -= dt
            if life.seconds <= 0.0:
                gait_systems.despawn_walker(entity)
                self.despawned += 1
        while len(esper.get_component(Wanderer)) < self.count:
            self.spawn()

    def spawn(self, lifetime: float | None = None) -> int:
        kind = str(rng.choice(list(self.models)))
        preset = str(rng.choice(["normal", "stroll", "brisk", "elderly", "confident", "weary"]))
        home = (float(rng.uniform(-10.0, 10.0)), float(rng.uniform(-10.0, 10.0)))
        walker = gait_systems.spawn_walker(self.models[kind], gait_systems.presets[preset], position=home,
                                           heading=float(rng.uniform(-math.pi, math.pi)))
        esper.add_component(walker, gait_systems.WalkIntent())  # speed None: the preset's own speed
        esper.add_component(walker, Wanderer(home))
        esper.add_component(walker, Kind(kind))
        esper.add_component(walker, Mood(preset, float(rng.uniform(3.0, 8.0))))
        esper.add_component(walker, Lifetime(float(rng.uniform(2.0, 15.0)) if lifetime is None else lifetime))
        self.spawned += 1
        return walker


class Wandering(esper.Processor):
    """Gives each wanderer a new target when it has stopped at the last one (before the gait)."""

    def process(self, dt: float) -> None:
        moving = gait_systems.walker_transforms()  # one call for every walker: cheap
        for entity, (wanderer, intent) in esper.get_components(Wanderer, gait_systems.WalkIntent):
            row = moving.row(entity)
            if intent.target is None or moving.speed[row] < 0.05:  # never aimed, or arrived and stopped
                angle, reach = rng.uniform(-math.pi, math.pi), rng.uniform(2.0, wanderer.radius)
                intent.target = (wanderer.home[0] + reach * math.cos(angle),
                                 wanderer.home[1] + reach * math.sin(angle))


class Moods(esper.Processor):
    """Parameter changes while walking: now and then a walker takes another preset, or leans more
    (a GaitParams field changed with ``replace``); the intent's speed None follows the new speed."""

    def __init__(self) -> None:
        self.changes = 0

    def process(self, dt: float) -> None:
        for entity, mood in esper.get_component(Mood):
            mood.change_in -= dt
            if mood.change_in > 0.0:
                continue
            mood.change_in = float(rng.uniform(4.0, 9.0))
            if mood.preset == "weary":  # tired: lean a little more, walk on
                params = esper.component_for_entity(entity, gait_systems.GaitParamsComponent).params
                gait_systems.set_params(entity, params.replace(trunk_lean=min(params.trunk_lean + 4.0, 20.0)))
            else:
                mood.preset = str(rng.choice(["stroll", "brisk", "weary"]))
                gait_systems.set_params(entity, gait_systems.presets[mood.preset])
            self.changes += 1


class FootstepSounds(esper.Processor):
    """Footstep sounds as events: every heel strike becomes a cue (when, which walker, how loud at the
    listener). Runs after the walk (priority below GAIT_PRIORITY) on a footstep queue of its own."""

    def __init__(self) -> None:
        self.queue = gait_systems.footstep_queue()
        self.listener = np.zeros(3)
        self.cues: list[tuple[float, int, float]] = []

    def process(self, dt: float) -> None:
        for event in self.queue.read():
            if event.kind == "heel_strike":
                loudness = 1.0 / (1.0 + float(np.linalg.norm(event.position_ws - self.listener)))
                self.cues.append((event.time, event.entity, loudness))  # a game would play a sound here


# -- the game ---------------------------------------------------------------------------------------
window = pyglet.window.Window(960, 540, caption="pyglet-gait: your own game", visible=args.frames is None)
terrain = Meadow()
gait_systems.install_gait_systems(terrain)
models = {name: load_model(character_path(name)) for name in ("adult", "child", "tall")}
population = Population(models, args.walkers)
esper.add_processor(population, priority=WALK + 30)
esper.add_processor(Moods(), priority=WALK + 20)
esper.add_processor(Wandering(), priority=WALK + 10)
sounds = FootstepSounds()
esper.add_processor(sounds, priority=WALK - 1)
hero = population.spawn(lifetime=math.inf)  # the walker the camera rides on; it never leaves

renderer = SceneRenderer()
renderer.set_terrain(terrain, x_range=(-20.0, 20.0), z_range=(-20.0, 20.0), spacing=(0.5, 0.5))
camera = OrbitCamera(fov_y=math.radians(60.0))


def draw() -> None:
    """A camera on the hero's head, over its shoulder, looking where it walks."""
    head = gait_systems.probe(hero).joint_ws("head")
    moving = gait_systems.walker_transforms()
    heading = float(moving.heading[moving.row(hero)])
    ahead = np.array([math.cos(heading), 0.0, -math.sin(heading)])  # heading 0 walks toward +X
    camera.target = head + 3.0 * ahead
    camera.yaw, camera.pitch, camera.distance = heading - math.pi / 2, 0.12, 3.6  # eye behind, above the head
    sounds.listener = head
    renderer.draw(gait_systems.walker_poses(), camera, *window.get_framebuffer_size())


def after_frame(frame: int) -> None:
    if args.screenshot and frame == args.frames - 1:
        pyglet.image.get_buffer_manager().get_color_buffer().save(args.screenshot)


run(window, FixedStepClock(step_s=STEP_S), draw, frames=args.frames, after_frame=after_frame)
print(f"walkers {len(esper.get_component(Wanderer))}, spawned {population.spawned}, "
      f"despawned {population.despawned}, footstep sounds {len(sounds.cues)}")
if args.export:
    before = gait_systems.walker_transforms()
    motion = gait_systems.export_motion(hero, args.export, seconds=2.0, fps=30)
    still = np.array_equal(before.root_ws, gait_systems.walker_transforms().root_ws)
    print(f"exported {motion.times.size} keys to {motion.path}; the game world unmoved: {still}")
