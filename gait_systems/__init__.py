"""Procedural walking as esper systems (GAIT_SPEC §5-§12).

Does not import pyglet's GL or window modules: it runs and is tested without a display.
"""
