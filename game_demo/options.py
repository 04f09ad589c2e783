"""Command-line options of ``python -m game_demo``; a bad option is one clear line, never a traceback."""

from __future__ import annotations

import argparse
import os
from dataclasses import dataclass

from engine.render.modes import DISPLAY_MODES
from engine.render.palette import SKINNING_MODES
from game_demo.cameras import CAMERA_MODES
from game_demo.game import KEYS_HELP
from game_demo.terrains import TERRAIN_KINDS

MSAA_MODES = ("auto", "on", "off")
"""``--msaa`` choices: auto draws anti-aliasing unless the OpenGL renderer is a software rasteriser."""


def msaa_samples(mode: str, software: bool, samples: int) -> int:
    """Samples per pixel the demo asks the renderer for: ``samples`` when ``mode`` is on, or auto on a
    GPU (``software`` False), else 0."""
    return samples if mode == "on" or (mode == "auto" and not software) else 0


class OptionError(ValueError):
    """A command-line option the demo cannot use (the message is shown as is)."""


@dataclass(frozen=True)
class DemoOptions:
    """What the command line asked for (see :func:`parse_options`)."""

    frames: int | None
    screenshot: str | None
    record: str | None
    walkers: int
    terrain: str
    seed: int
    roughness: float
    model: str
    display: str
    skinning: str
    camera: str
    width: int
    height: int
    panel: bool
    stats: bool = False
    play: bool = False
    msaa: str = "auto"
    select: int | None = None
    cruise: bool = False
    preset: str | None = None


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse would print usage and exit 2 itself
        raise OptionError(message)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m game_demo", description="Procedural walkers on terrain (pyglet-gait demo).",
                epilog=f"Playing: {KEYS_HELP}")
    p.add_argument("--frames", type=int, help="run this many frames (1/60 s each), then exit")
    p.add_argument("--screenshot", metavar="PNG", help="save the last frame to this PNG file")
    p.add_argument("--record", metavar="DIR", help="save every frame as DIR/frame_00000.png ...")
    p.add_argument("--walkers", type=int, default=5, help="walkers to spawn (default 5)")
    p.add_argument("--terrain", choices=TERRAIN_KINDS,
                   help="ground to walk on (default: course when playing, else flat)")
    p.add_argument("--seed", type=int, default=1, help="seed of the random terrain")
    p.add_argument("--roughness", type=float, default=0.5, help="H of the random terrain, 0 (rough) .. 1")
    p.add_argument("--model", default="adult", help="a shipped character name or a model file path")
    p.add_argument("--display", choices=DISPLAY_MODES, default="skin")
    p.add_argument("--skinning", choices=SKINNING_MODES, default="lbs")
    p.add_argument("--camera", choices=CAMERA_MODES, help="default: chase when playing, else follow")
    p.add_argument("--size", default="1280x720", help="window size WIDTHxHEIGHT")
    p.add_argument("--no-panel", action="store_true", help="hide the ImGui panel")
    p.add_argument("--msaa", choices=MSAA_MODES, default="auto",
                   help="multisampled anti-aliasing: auto (the default) draws it on a GPU and not on a "
                        "software rasteriser such as Mesa's llvmpipe, where it made frames 3 times slower")
    p.add_argument("--no-msaa", action="store_const", const="off", dest="msaa", help="the same as --msaa off")
    p.add_argument("--stats", action="store_true", help="print mean frame, draw and simulation times at exit")
    p.add_argument("--select", type=int, metavar="N",
                   help="select walker N (1: the first) at start, as a click would (default: none)")
    p.add_argument("--preset", default=None,
                   help="give every walker this preset at the start: a walk's or a run's (jog, run, sprint)")
    p.add_argument("--cruise", action="store_true",
                   help="cruise control: up/down set a speed that is kept (default: walk while up is held)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--play", action="store_true",
                      help="play the beacon game (the default without --frames): steer the first walker")
    mode.add_argument("--watch", action="store_true",
                      help="only watch the walkers (the default with --frames)")
    return p


def parse_options(argv: list[str] | None) -> DemoOptions:
    """Parse and check ``argv`` (without the program name); makes the ``--record`` folder.

    Raises:
        OptionError: an unknown option or a value out of range.
    """
    a = _parser().parse_args(argv)
    if a.frames is not None and a.frames < 1:
        raise OptionError(f"--frames must be >= 1, got {a.frames}")
    if (a.screenshot or a.record) and a.frames is None:
        raise OptionError("--screenshot and --record need --frames N")
    if not 0 <= a.walkers <= 5000:
        raise OptionError(f"--walkers must be in 0..5000, got {a.walkers}")
    if not 0.0 <= a.roughness <= 1.0:
        raise OptionError(f"--roughness must be in [0, 1], got {a.roughness}")
    try:
        width, height = (int(v) for v in a.size.lower().split("x"))
    except ValueError:
        raise OptionError(f"--size must look like 1280x720, got {a.size!r}") from None
    if not (64 <= width <= 8192 and 64 <= height <= 8192):
        raise OptionError(f"--size must be between 64x64 and 8192x8192, got {a.size!r}")
    if a.screenshot and not a.screenshot.lower().endswith(".png"):
        raise OptionError(f"--screenshot must name a .png file, got {a.screenshot!r}")
    if a.screenshot and not os.path.isdir(os.path.dirname(os.path.abspath(a.screenshot))):
        raise OptionError(f"--screenshot {a.screenshot!r}: its folder does not exist")
    if a.record:
        try:
            os.makedirs(a.record, exist_ok=True)
        except OSError as exc:
            raise OptionError(f"--record {a.record!r}: cannot make the folder ({exc.strerror})") from None
    play = a.play or (a.frames is None and not a.watch)
    if play and a.walkers < 1:
        raise OptionError("--play needs --walkers >= 1 (the first walker is the player)")
    terrain = a.terrain or ("course" if play else "flat")
    camera = a.camera or ("chase" if play else "follow")
    if a.select is not None and not 1 <= a.select <= a.walkers:
        raise OptionError(f"--select {a.select}: there are walkers 1 to {a.walkers}")
    return DemoOptions(a.frames, a.screenshot, a.record, a.walkers, terrain, a.seed, a.roughness, a.model,
                       a.display, a.skinning, camera, width, height, not a.no_panel, a.stats, play,
                       a.msaa, a.select, a.cruise, a.preset)
