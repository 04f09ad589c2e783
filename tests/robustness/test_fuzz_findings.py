"""Every input the coverage-guided fuzzers (tests/robustness/fuzz_atheris.py) found breaking a rule.

Each was written by libFuzzer as a crash artifact; it is kept here, base64, with what escaped, so that
it stays fixed: the reader must end in a ModelLoadError / ValueError naming the file.
"""

from __future__ import annotations

import base64
from pathlib import Path

import pytest

from engine.assets import ModelLoadError, load_model

FINDINGS = [
    # zipfile raised NotImplementedError ("zip file version 14.8") from a central directory whose
    # "version needed" byte was mutated; it escaped load_model (atheris, zae target, 38k inputs).
    ("zae-zip-version", ".zae",
     "UEsAAAAHAK8CvyvXx+IAAAAASUVOvlG9n4JQSwECFAMUAAEAAAC7dJdddSN99EYAAABGAAAADAAAAAAAAAAAAAAAgAEAAAAAbWFuaWZlc3Qu"
     "eG1sUEsBAhQDFAAAAAAAu3SXXQ9FEcP1EwAA9RMAAAkAAAAAAAAAAAAAAIABcAAAAG1vZGVsLmRhZVBLAQIUA5QAAAAAALt0l11PrOrdRgAA"
     "AEYAAAAIAAAAAAAAAAAAAACAAYwWcwAAa2luLnBuZ1BLBQYAAAAAAwADAKcAAAD4FAAAAAD//////////////////////////////w=="),
]


@pytest.mark.parametrize(("name", "suffix", "data"), FINDINGS, ids=[f[0] for f in FINDINGS])
def test_a_fuzzer_finding_is_refused_naming_the_file(tmp_path: Path, name: str, suffix: str,
                                                     data: str) -> None:
    path = tmp_path / f"{name}{suffix}"
    path.write_bytes(base64.b64decode(data))
    with pytest.raises(ModelLoadError) as refused:
        load_model(path)
    assert str(path) in str(refused.value)
