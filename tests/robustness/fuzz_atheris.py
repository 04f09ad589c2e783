"""Coverage-guided fuzzing (atheris, libFuzzer) of the model loaders and the scene and preset readers.

One target per reader: ``dae``, ``zae``, ``gltf``, ``glb`` (:func:`engine.assets.load_model`),
``scene`` (:func:`gait_systems.scene.load_scene`) and ``presets``
(:func:`gait_systems.params.load_presets`). Each input is written to a file and read; the rules
checked per input:

* the loaders end in a :class:`~engine.assets.ModelLoadError` naming the file, or in a model that
  keeps the data contract (:func:`tests.robustness.verdict.contract_breaches`); the scene and
  preset readers end in a ``ValueError`` naming the file, or in data;
* no input takes more than :data:`CPU_LIMIT_S` of the process's CPU time (CPU, not wall time: the
  fuzzers run at low priority on a shared machine); libFuzzer's ``-timeout`` catches hangs;
* memory stays bounded: libFuzzer's ``-rss_limit_mb`` (:data:`RSS_LIMIT_MB`).

Anything else raises, and libFuzzer writes the input under the artifact folder (a crash to turn into
a test). Seeds: the small valid files of :mod:`tests.robustness.model_files`, the corpus of real
exporters under ``tests/data/`` and, where present, the shared test models.

Run one target (libFuzzer flags pass through)::

    python -m tests.robustness.fuzz_atheris dae --seconds 3600 --work out/fuzz

``--seconds`` is libFuzzer's ``-max_total_time``; the run prints libFuzzer's own statistics
(``#N`` inputs executed, ``cov``, ``corp``; at the end ``stat::number_of_executed_units``) and
keeps the slowest input's CPU time in ``WORK/TARGET/slowest.txt``.
"""

from __future__ import annotations

import argparse
import functools
import io
import json
import shutil
import sys
import tempfile
import time
import zipfile
from collections.abc import Callable, Iterator
from pathlib import Path

import atheris

# Plain, before the instrumented imports: numba cannot compile kernels whose bytecode carries coverage calls.
from engine.maths.triangulate import compile_kernels

with atheris.instrument_imports(include=["engine.assets"]):
    import engine.assets.collada  # noqa: F401  (load_model imports its readers lazily: instrument them now)
    import engine.assets.gltf  # noqa: F401
    from engine.assets import ModelLoadError, load_model

from tests.robustness import model_files
from tests.robustness.verdict import contract_breaches

CPU_LIMIT_S = 2.0
"""Most CPU time one input may take to be read or refused."""

RSS_LIMIT_MB = 2048
"""libFuzzer's resident-memory bound for the fuzzing process."""

MAX_SEED_BYTES = 64_000
"""Seeds larger than this are left out (each execution would be slow); twice this is libFuzzer's
``-max_len``."""

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "tests" / "data"
SHARED_MODELS = REPO.parent / "shared" / "models"

TARGETS = ("dae", "zae", "gltf", "glb", "scene", "presets")


class FuzzFinding(AssertionError):
    """An input broke a rule (not a refusal the rules allow)."""


class _Reader:
    """Writes each input into one scratch folder and reads it with the target's reader."""

    def __init__(self, target: str, folder: Path, report: Path) -> None:
        self.target = target
        self.folder = folder
        self.report = report
        self.slowest = 0.0

    def __call__(self, data: bytes) -> None:
        start = time.process_time()
        try:
            self._read(data)
        finally:
            spent = time.process_time() - start
            if spent > self.slowest:  # libFuzzer ends the process with exit(): keep the figure on disk
                self.slowest = spent
                self.report.write_text(f"slowest input: {spent:.3f} s CPU, {len(data)} bytes\n")
        if spent > CPU_LIMIT_S:
            raise FuzzFinding(f"{self.target}: an input took {spent:.2f} s of CPU (limit {CPU_LIMIT_S} s)")

    def _read(self, data: bytes) -> None:
        if self.target in ("scene", "presets"):
            self._read_settings(data)
            return
        path = self.folder / f"model.{self.target}"
        path.write_bytes(_zae_bytes(data) if self.target == "zae" else data)
        try:
            model = load_model(path)
        except ModelLoadError as exc:
            if str(path) not in str(exc):
                raise FuzzFinding(f"the refusal does not name the file: {exc}") from exc
            return
        problems = contract_breaches(model)
        if problems:
            raise FuzzFinding(f"a loaded model breaks the data contract: {problems}")

    def _read_settings(self, data: bytes) -> None:
        load_scene, load_presets = _settings_readers()
        if self.target == "scene":
            path = self.folder / "scene.json"
            read: Callable[[], object] = lambda: load_scene(path)  # noqa: E731
        else:
            path = self.folder / "presets" / "custom.json"
            path.parent.mkdir(exist_ok=True)
            read = lambda: load_presets(path.parent)  # noqa: E731
        path.write_bytes(data)
        try:
            read()
        except ValueError as exc:
            if str(path) not in str(exc):
                raise FuzzFinding(f"the refusal does not name the file: {exc}") from exc


@functools.cache
def _settings_readers() -> tuple[Callable, Callable]:
    """``load_scene`` and ``load_presets``, their two modules instrumented. The rest of ``gait_systems``
    is imported first, uninstrumented: numba cannot compile kernels whose bytecode carries atheris's
    coverage calls."""
    import gait_systems  # noqa: F401  (every kernel module, plain)

    for name in ("gait_systems.params", "gait_systems.scene"):
        sys.modules.pop(name, None)
    with atheris.instrument_imports(include=["gait_systems.params", "gait_systems.scene"]):
        from gait_systems.params import load_presets
        from gait_systems.scene import load_scene
    return load_scene, load_presets


def _zae_bytes(data: bytes) -> bytes:
    """The bytes of a ``.zae`` input: half the inputs are the archive itself; where the first byte is odd
    the rest is one COLLADA document, zipped here with a manifest (mutating stored archives mostly breaks
    their CRC, so the documents inside would otherwise stay out of reach)."""
    if not data or data[0] % 2 == 0:
        return data
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_STORED) as z:
        z.writestr("manifest.xml", "<dae_root>model.dae</dae_root>")
        z.writestr("model.dae", data[1:])
    return out.getvalue()


def seeds(target: str) -> Iterator[bytes]:
    """The seed inputs of ``target``: small valid files and the corpus files of its format."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        if target == "dae":
            yield model_files.collada_text().encode()
        elif target == "zae":
            yield b"\x01" + model_files.collada_text().encode()
            stored = model_files.write_zae(folder, model_files.zae_entries(), compression=zipfile.ZIP_STORED)
            yield stored.read_bytes()
        elif target in ("gltf", "glb"):
            doc, blob = model_files.gltf_document(animated=True)
            container = "glb" if target == "glb" else "embedded"
            yield model_files.write_gltf(folder, doc, blob, container).read_bytes()
        elif target == "scene":
            import gait_systems
            from gait_systems.scene import Scene, WalkerSpec, scene_to_json

            walkers = (WalkerSpec("adult", (1.0, -2.0), 0.5, gait_systems.presets["brisk"], "brisk"),
                       WalkerSpec("child", (0.0, 3.0), -1.0, gait_systems.GaitParams(step_width=0.2), None))
            scene = Scene({"kind": "hills", "seed": 3, "roughness": 0.5}, walkers)
            yield json.dumps(scene_to_json(scene), indent=2).encode()
        else:
            for preset in sorted((REPO / "gait_systems" / "presets").glob("*.json")):
                yield preset.read_bytes()
    if target in ("scene", "presets"):
        return
    suffixes = {"dae": (".dae",), "zae": (".zae",), "gltf": (".gltf",), "glb": (".glb",)}[target]
    for root in (DATA, SHARED_MODELS):
        for path in sorted(root.rglob("*")) if root.is_dir() else ():
            if path.suffix.lower() in suffixes and path.stat().st_size <= MAX_SEED_BYTES:
                yield path.read_bytes()


def companions(target: str) -> list[Path]:
    """The buffers and images beside the corpus's ``.gltf`` seeds: copied into the scratch folder, so
    that mutations of those documents reach past their external references."""
    if target != "gltf":
        return []
    found = []
    for root in (DATA, SHARED_MODELS):
        for seed in sorted(root.rglob("*.gltf")) if root.is_dir() else ():
            if seed.stat().st_size <= MAX_SEED_BYTES:
                found += [p for p in seed.parent.iterdir() if p.suffix.lower() in (".bin", ".png", ".jpg")]
    return found


def main(argv: list[str] | None = None) -> int:
    """Fuzz one target; returns libFuzzer's exit status (0: nothing found in the time given)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("target", choices=TARGETS)
    parser.add_argument("--seconds", type=int, default=60, help="total fuzzing time (-max_total_time)")
    parser.add_argument("--work", type=Path, default=REPO / "out" / "fuzz",
                        help="folder for the grown corpus and crash artifacts (per target)")
    args, libfuzzer = parser.parse_known_args(argv)
    work = args.work / args.target
    corpus, artifacts = work / "corpus", work / "artifacts"
    corpus.mkdir(parents=True, exist_ok=True)
    artifacts.mkdir(parents=True, exist_ok=True)
    for k, seed in enumerate(seeds(args.target)):
        (corpus / f"seed-{k:03d}").write_bytes(seed)
    flags = [f"-max_total_time={args.seconds}", "-timeout=20", f"-rss_limit_mb={RSS_LIMIT_MB}",
             f"-max_len={2 * MAX_SEED_BYTES}", f"-artifact_prefix={artifacts}/", "-print_final_stats=1"]
    if args.target in ("scene", "presets"):
        _settings_readers()  # import before the first input, so its time is not counted as the input's
    else:
        compile_kernels()  # compiling the ear clipper on the first concave input would count as its CPU
    scratch = work / "scratch"  # a fixed name, not a random one: the paths in refusals feed the fuzzer too
    shutil.rmtree(scratch, ignore_errors=True)
    scratch.mkdir()
    for side_file in companions(args.target):
        shutil.copyfile(side_file, scratch / side_file.name)
    atheris.Setup([sys.argv[0], *flags, *libfuzzer, str(corpus)],
                  _Reader(args.target, scratch, work / "slowest.txt"))
    atheris.Fuzz()  # libFuzzer exits the process: its final statistics are the report
    return 0


if __name__ == "__main__":
    sys.exit(main())
