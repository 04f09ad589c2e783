"""Issue 9: the bombs in the corpus stay bounded in *resident* memory, not only in traced memory.

:mod:`tracemalloc` sees Python objects and numpy arrays but not the C libraries'
own buffers (libxml2 expanding entities, zlib inflating members), so the cases
most likely to exhaust memory are loaded again in a fresh process whose peak
resident set is measured.
"""

from pathlib import Path

import pytest

from tests.robustness.loader_corpus import CASES
from tests.robustness.loader_limits import MEMORY_LIMIT_BYTES, resident_peak_growth

BOMBS = [
    "dae-billion-laughs",
    "dae-quadratic-blowup",
    "dae-huge-float-count",
    "zae-zip-bomb-16mib",
    "zae-zip-bomb-600mib",
    "zae-declared-size-lie",
    "gltf-huge-accessor-count",
    "glb-json-chunk-huge",
    "gltf-json-nested-200k",
]


@pytest.mark.parametrize("name", BOMBS)
def test_bomb_stays_bounded_in_resident_memory(name: str, tmp_path: Path):
    case = next(c for c in CASES if c.name == name)
    growth = resident_peak_growth(case.build(tmp_path))
    assert growth < MEMORY_LIMIT_BYTES, f"{name}: peak resident memory grew by {growth / 2**20:.1f} MiB"


def test_the_probe_sees_native_allocations(tmp_path: Path):
    # A legal document whose text is 40 MiB of spaces: libxml2 holds it (untraced by tracemalloc),
    # and the probe must see the growth, or the bound above proves nothing.
    from tests.robustness.model_files import collada_text, write_collada

    head, tail = collada_text().split("<asset>", 1)
    path = write_collada(tmp_path, head + " " * (40 << 20) + "<asset>" + tail)
    assert resident_peak_growth(path) > 40 * 2**20
