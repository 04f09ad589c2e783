"""A scratch copy of esper's current gait world, to simulate ahead without touching the game.

:func:`scratch_copy` copies the walker pool, the gait stages' state, the level of
detail and the walkers' gait components (:data:`gait_systems.components.WALKER_COMPONENTS`)
into an esper world of its own, with the same entity ids and the same terrain,
rigs and models (shared, not copied: they are never written). Inside the
``with`` block that world is current, so ``esper.process`` runs the walk
there only: the game's own processors, components and footstep queues are not
run, read or fed, and the game world is exactly as it was afterwards.
:func:`gait_systems.export_motion` bakes its clips in one.
"""

from __future__ import annotations

import copy
import itertools
from collections.abc import Iterator
from contextlib import contextmanager

import esper

from gait_systems.components import WALKER_COMPONENTS, WalkerModel
from gait_systems.footsteps import FootstepHub
from gait_systems.frame import GAIT_PRIORITY, GaitSystem
from gait_systems.state import _WORLDS, GaitWorld, gait_world

_SCRATCH_IDS = itertools.count()


@contextmanager
def scratch_copy() -> Iterator[GaitWorld]:
    """Make a copy of the current world's walkers current for the ``with`` block (see the module
    docstring); yields the copy's :class:`GaitWorld`. The original world is current again afterwards,
    also after an exception, and the copy is deleted."""
    source = gait_world()
    source_name = esper.current_world
    entities = [int(e) for e in source.pool.view("entity")]
    components = {e: [c for kind in WALKER_COMPONENTS if (c := esper.try_component(e, kind)) is not None]
                  for e in entities}
    shared = [source.terrain, *source.pool.rigs, *(rig.model for rig in source.pool.rigs),
              *(esper.component_for_entity(e, WalkerModel).model for e in entities)]
    memo = {id(obj): obj for obj in shared}  # deepcopy keeps these as they are
    gait, components = copy.deepcopy((source, components), memo)
    gait.footsteps = FootstepHub()  # the game's queues are not fed
    name = f"__gait_scratch_{next(_SCRATCH_IDS)}"
    esper.switch_world(name)
    try:
        esper.add_processor(GaitSystem(gait), priority=GAIT_PRIORITY)
        for entity in sorted(entities):
            while (made := esper.create_entity()) < entity:  # the same id: skip the ids below it
                pass
            if made != entity:
                raise RuntimeError(f"scratch_copy: cannot recreate walker entity {entity} (got {made})")
            for component in components[entity]:
                esper.add_component(entity, component)
        _WORLDS[name] = gait
        yield gait
    finally:
        _WORLDS.pop(name, None)
        esper.switch_world(source_name)
        esper.delete_world(name)
