"""Issue 9 on real files: the shared models, cut in half or with corrupted data, load safely or fail cleanly.

The synthetic corpus probes each check on a tiny seed; these cases put the same
rules to the real exports in ``../shared/models`` (copied to ``tmp_path`` first,
never into the repository): a file cut in half must be refused; 16 corrupted
numbers (digits in COLLADA text, bits in glTF / GLB binary buffers) must be
refused or give a model that keeps the data contract.
"""

import shutil
import struct
from pathlib import Path

import numpy as np
import pytest

from tests.robustness.loader_corpus import EITHER, REFUSE, CorpusCase
from tests.robustness.loader_limits import run_loader
from tests.robustness.model_files import write_secret
from tests.robustness.verdict import case_problems
from tests.shared_models import SHARED_MODELS as SHARED
from tests.shared_models import needs_shared_models

pytestmark = needs_shared_models

MODELS = sorted(p for ext in ("dae", "zae", "gltf", "glb") for p in SHARED.glob(f"*/*.{ext}"))
CORRUPTIBLE = [p for p in MODELS if p.suffix != ".zae"]  # an archive's data is covered by its CRC
FLIPS = 16


def copy_model(source: Path, root: Path) -> Path:
    """Copy the model's folder to ``root/model`` (secret beside it); return the copied main file."""
    folder = root / "model"
    shutil.copytree(source.parent, folder)
    write_secret(folder)
    return folder / source.name


def corrupt_data(model: Path, seed: int) -> None:
    """Corrupt :data:`FLIPS` numbers: digits of a COLLADA document, bits of a glTF buffer or GLB BIN chunk."""
    rng = np.random.default_rng(seed)
    if model.suffix == ".dae":
        data = bytearray(model.read_bytes())
        digits = np.flatnonzero(np.isin(np.frombuffer(bytes(data), np.uint8), list(b"0123456789")))
        for at in rng.choice(digits, FLIPS):
            data[at] = b"0123456789-e"[int(rng.integers(0, 12))]
        model.write_bytes(bytes(data))
        return
    if model.suffix == ".glb":
        targets = [(model, 28 + struct.unpack_from("<I", model.read_bytes(), 12)[0])]  # after the JSON chunk
    else:
        targets = [(b, 0) for b in model.parent.glob("*.bin")]
    for path, start in targets:
        data = bytearray(path.read_bytes())
        for at in rng.integers(start, len(data), FLIPS):
            data[at] ^= 1 << int(rng.integers(0, 8))
        path.write_bytes(bytes(data))


def test_the_shared_models_are_there():
    assert len(MODELS) >= 15, f"expected the shared models in {SHARED.resolve()}"


@pytest.mark.parametrize("source", MODELS, ids=[p.name for p in MODELS])
def test_real_model_cut_in_half_is_refused(source: Path, tmp_path: Path):
    model = copy_model(source, tmp_path)
    model.write_bytes(model.read_bytes()[: model.stat().st_size // 2])
    case = CorpusCase(f"{source.name}-half", "truncated", "cut in half", lambda root: model, REFUSE)
    assert case_problems(case, model, run_loader(model)) == []


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("source", CORRUPTIBLE, ids=[p.name for p in CORRUPTIBLE])
def test_real_model_with_corrupted_numbers_loads_safely_or_is_refused(
    source: Path, seed: int, tmp_path: Path
):
    model = copy_model(source, tmp_path)
    corrupt_data(model, seed)
    case = CorpusCase(f"{source.name}-corrupt-{seed}", "nan", "corrupted numbers", lambda root: model, EITHER)
    assert case_problems(case, model, run_loader(model)) == []
