"""Demo tests run in esper worlds of their own; the world current before each test is restored after it."""

from __future__ import annotations

import esper
import pytest


@pytest.fixture(autouse=True)
def _restore_esper_world():
    before = esper.current_world
    yield
    demo_world = esper.current_world
    esper.switch_world(before)
    if demo_world != before and demo_world.startswith("game_demo_"):
        esper.delete_world(demo_world)
