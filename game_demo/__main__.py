"""``python -m game_demo`` / ``pyglet-gait-demo``: the beacon game, or walkers to watch; windowed or headless.

Headless (no ``DISPLAY``), pyglet and the ImGui backend use off-screen EGL.
A bad option or model exits with status 2 and one line on stderr.
"""

from __future__ import annotations

import sys


def main(argv: list[str] | None = None) -> int:
    """Run the demo with command-line ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    from game_demo.gui_backend import configure_headless
    from game_demo.options import OptionError, parse_options

    try:
        options = parse_options(sys.argv[1:] if argv is None else argv)
    except OptionError as exc:
        print(f"pyglet-gait-demo: error: {exc}", file=sys.stderr)
        return 2
    configure_headless()
    from game_demo.state import DemoError, new_state

    window = None
    if options.frames is None:  # a cold kernel cache compiles behind a loading screen, in the demo window
        try:
            from game_demo.loading import loading_window

            window = loading_window(options)
        except Exception as exc:  # no window (pyglet's platform-specific errors): compile without one
            print(f"pyglet-gait-demo: no loading screen ({exc})", file=sys.stderr)
    try:
        state = new_state(options.model, options.terrain, options.seed, options.roughness, options.walkers)
        if options.preset is not None:
            from game_demo.state import apply_preset

            apply_preset(state, options.preset)
    except DemoError as exc:
        print(f"pyglet-gait-demo: error: {exc}", file=sys.stderr)
        return 2
    state.display, state.skinning, state.camera_mode = options.display, options.skinning, options.camera
    if options.select is not None and options.select <= len(state.walkers):
        from game_demo.state import select_walker

        select_walker(state, state.walkers[options.select - 1])
    if options.play:
        from game_demo.play import start_game

        state.game = start_game(state.walkers, state.arena, options.seed, state.layout,
                                cruise_control=options.cruise)
    try:
        from game_demo.app import DemoApp  # importing pyglet.window opens pyglet's hidden shadow window
    except Exception as exc:  # pyglet raises platform-specific types (xlib, EGL, WGL, Cocoa)
        print(f"pyglet-gait-demo: error: cannot open an OpenGL window: {exc}", file=sys.stderr)
        return 1
    try:
        app = DemoApp(options, state, window)
    except DemoError as exc:
        print(f"pyglet-gait-demo: error: {exc}", file=sys.stderr)
        return 1
    app.run()
    return 0


if __name__ == "__main__":
    sys.exit(main())
