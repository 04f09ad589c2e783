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
    # numpy's LinAlgError ("Singular matrix") from inverting a skin's inverse bind matrices, mutated to
    # a singular one in a document whose stored pose is not its bind pose; it escaped load_model
    # (atheris, gltf target, 23k inputs).
    ("gltf-singular-inverse-bind", ".gltf",
     "ewogImFzc2V0IjogewogICJ2ZXJzaW9uIjogIjIuMCIsCiAgImdlbmVyYXRvciI6ICJweWdsZXQtZ2FpdCByb2J1c3RuZXNzIGNvcnB1"
     "cyIKIH0sCiAic2NlbmUiOiAwLAogInNjZW5lcyI6IFsKICB7CiAgICJub2RlcyI6IFsKICAgIDAsCiAgICAyCiAgIF0KICB9CiBdLAog"
     "Im5vZGVzIjogWwogIHsKICAgIm5hbWUiOiAiaGlwIiwKICAgImNoaWxkcmVuIjogWwogICAgMQogICBdCiAgfSwKICB7CiAgICJuYW1l"
     "IjogImtuZWUiLAogICAidHJhbnNsYXRpb24iOiBbCiAgICAwLjAsCiAgICAxLjAsCiAgICAwLjAKICAgXQogIH0sCiAgewogICAibmFt"
     "ZSI6ICJib2R5IiwKICAgIm1lc2giOiAwLAogICAic2tpbiI6IDAKICB9CiBdLAogInNraW5zIjogWwogIHsKICAgImpvaW50cyI6IFsK"
     "ICAgIDAsCiAgICAxCiAgIF0sCiAgICJpbnZlcnNlQmluZE1hdHJpY2VzIjogNiwKICAgInNrZWxldG9uIjogMAogIH0KIF0sCiAibWVz"
     "aGVzIjogWwogIHsKICAgIm5hbWUiOiAidHJpYW5nbGUiLAogICAicHJpbWl0aXZlcyI6IFsKICAgIHsKICAgICAiYXR0cmlidXRlcyI6"
     "IHsKICAgICAgIlBPU0lUSU9OIjogMCwKICAgICAgIk5PUk1BTCI6IDEsCiAgICAgICJURVhDT09SRF8wIjogMiwKICAgICAgIkpPSU5U"
     "U18wIjogMywKICAgICAgIldFSUdIVFNfMCI6IDQKICAgICB9LAogICAgICJpbmRpY2VzIjogNSwKICAgICAibWF0ZXJpYWwiOiAwLAog"
     "ICAgICJtb2RlIjogNAogICAgfQogICBdCiAgfQogXSwKICJtYXRlcmlhbHMiOiBbCiAgewogICAibmFtZSI6ICJza2luIiwKICAgInBi"
     "ck1ldGFsbGljUnF1Z2huZXNzIjogewogICAgImJhc2VDb2xvckZhY3RvciI6IFsKICAgICAxLjAsCiAgICAgMC44LAogICAgIDAuNiwK"
     "ICAgICAxLjAKICAgIF0sCiAgICAiYmFzZUNvbG9yVGV4dHVyZSI6IHsKICAgICAiaW5kZXgiOiAwCiAgICB9CiAgIH0KICB9CiBdLAog"
     "InRleHR1cmVzIjogWwogIHsKICAgInNvdXJjZSI6IDAKICB9CiBdLAogImltYWdlcyI6IFsKICB7CiAgICJ1cmkiOiAic2tpbi5wbmci"
     "CiAgfQogXSwKICJidWZmZXJzIjogWwogIHsKICAgImJ5dGVMZW5ndGgiOiAzNTIsCiAgICJ1cmkiOiAiZGF0YTphcHBsaWNhdGlvbi9v"
     "Y3RldC1zdHJlYW07YmFzZTY0LEFBQUFBQUFBQUFBQUFBQUFBQUNBUHdBQUFBQUFBQUFBQUFBQUFBQUFnRDhBQUFBQUFBQUFBQUFBQUFB"
     "QUFJQS9BQUFBQUFBQUFBQUFBSUEvQUFBQUFBQUFBQUFBQUlBL0FBQUFBQUFBQUFBQUFJQS9BQUFBQUFBQUFBQUFBSUEvQUFBQUFBQUFB"
     "QUFBQUFFQUFBQUFBQUVBQUFBQUFBQUFBQUNBUHdBQUFBQUFBQUFBQUFBQUFBQUFBRDhBQUFBL0FBQUFBQUFBQUFBQUFJQS9BQUFBQUFB"
     "QUFBQUFBQUFBQUFBQkFBSUFBQUFBQUlBL0FBQUFBQUFBQUFBQUFBQUFBQUFBQUFBQWdEOEFBQUFBQUFBQUFBQUFBQUFBQUFBQUFBQ0FQ"
     "d0FBQUFBQUFBQUFBQUFBQUFBQUFBQUFBSUEvQUFDQVB3QUFBQUFBQUFBQUFBQUFBQUFBSEhISEhISEhISEhISEhISEhISEhISEhISEhI"
     "SEhISEhISEFBQUFBSUEvQUFBQUFBQUFBQUFBQUFBQUFBQUFBQUFBZ0Q2QUFBQUFBQUFBQUFBQWdMOEFBQUFBQUFDQVB3QUFBQUFBQUFB"
     "L0FBQ0FQd0FBQUFBQUFJQS9BQUFBQU0zTXpEMEFBSUEvQUFBQUFBQUFBQUFBQUlBL0FBQUFBQT09IgogIH0KIF0sCiAiYnVmZmVyVmll"
     "d3MiOiBbCiAgewogICAiYnVmZmVyIjogMCwKICAgImJ5dGVPZmZzZXQiOiAwLAogICAiYnl0ZUxlbmd0aCI6IDM2CiAgfSwKICB7CiAg"
     "ICJidWZmZXIiOiAwLAogICAiYnl0ZU9mZnNldCI6IDM2LAogICAiYnl0ZUxlbmd0aCI6IDM2CiAgfSwKICB7CiAgICJidWZmZXIiOiAw"
     "LAogICAiYnl0ZU9mZnNldCI6IDcyLAogICAiYnl0ZUxlbmd0aCI6IDI0CiAgfSwKICB7CiAgICJidWZmZXIiOiAwLAogICAiYnl0ZU9m"
     "ZnNldCI6IDk2LAogICAiYnl0ZUxlbmd0aCI6IDI0CiAgfSwKICB7CiAgICJidWZmZXIiOiAwLAogICAiYnl0ZU9mZnNldCI6IDEyMCwK"
     "ICAgImJ5dGVMZW5ndGgiOiA0OAogIH0sCiAgewogICAiYnVmZmVyIjogMCwKICAgImJ5dGVPZmZzZXQiOiAxNjgsCiAgICJieXRlTGVu"
     "Z3RoIjogNgogIH0sCiAgewogICAiYnVmZmVyIjogMCwKICAgImJ5dGVPZmZzZXQiOiAxNzYsCiAgICJieXRlTGVuZ3RoIjogMTI4CiAg"
     "fSwKICB7CiAgICJidWZmZXIiOiAwLAogICAiYnl0ZU9mZnNldCI6IDMwNCwKICAgImJ5dGVMZW5ndGgiOiAxMgogIH0sCiAgewogICAi"
     "YnVmZmVyIjogMCwKICAgImJ5dGVPZmZzZXQiOiAzMTYsCiAgICJieXRlTGVuZ3RoIjogMzYKICB9CiBdLAogImFjY2Vzc29ycyI6IFsK"
     "ICB7CiAgICJidWZmZXJWaWV3IjogMCwKICAgImNvbXBvbmVudFR5cGUiOiA1MTI2LAogICAiY291bnQiOiAzLAogICAidHlwZSI6ICJW"
     "RUMzIiwKICAgIm1pbiI6IFsKICAgIDAuMCwKICAgIDAuMCwKICAgIDAuMAogICBdLAogICAibWF4IjogWwogICAgMS4wLAogICAgMS4w"
     "LAogICAgMC4wCiAgIF0KICB9LAogIHsKICAgImJ1ZmZlclZpZXciOiAxLAogICAiY29tcG9uZW50VHlwZSI6IDUxMjYsCiAgICJjb3Vu"
     "dCI6IDMsCiAgICJ0eXBlIjogIlZFQzMiCiAgfSwKICB7CiAgICJidWZmZXJWaWV3IjogMiwKICAgImNvbXBvbmVudFR5cGUiOiA1MTI2"
     "LAogICAiY291bnQiOiAzLAogICAidHlwZSI6ICJWRUMyIgogIH0sCiAgewogICAiYnVmZmVyVmlldyI6IDMsCiAgICJjb21wb25lbnRU"
     "eXBlIjogNTEyMywKICAgImNvdW50IjogMywKICAgInR5cGUiOiAiVkVDNCIKICB9LAogIHsKICAgImJ1ZmZlclZpZXciOiA0LAogICAi"
     "Y29tcG9uZW50VHlwZSI6IDUxMjYsCiAgICJjb3VudCI6IDMsCiAgICJ0eXBlIjogIlZFQzQiCiAgfSwKICB7CiAgICJidWZmZXJWaWV3"
     "IjogNSwKICAgImNvbXBvbmVudFR5cGUiOiA1MTIzLAogICAiY291bnQiOiAzLAogICAidHlwZSI6ICJTQ0FMQVIiCiAgfSwKICB7CiAg"
     "ICJidWZmZXJWaWV3IjogNiwKICAgImNvbXBvbmVudFR5cGUiOiA1MTI2LAogICAiY291bnQiOiAyLAogICAidHlwZSI6ICJNQVQ0Igog"
     "IH0sCiAgewogICAiYnVmZmVyVmlldyI6IDcsCiAgICJjb21wb25lbnRUeXBlIjogNTEyNiwKICAgImNvdW50IjogMywKICAgInR5cGUi"
     "OiAiU0NBTEFSIiwKICAgIm1pbiI6IFsKICAgIDAuMAogICBdLAogICAibWF4IjogWwogICAgMS4wCiAgIF0KICB9LAogIHsKICAgImJ1"
     "ZmZlclZpZXciOiA4LAogICAiY29tcG9uZW50VHlwZSI6IDUxMjYsCiAgICJjb3VudCI6IDMsCiAgICJ0eXBlIjogIlZFQzMiCiAgfQog"
     "XSwKICJhbmltYXRpb25zIjogWwogIHsKICAgIm5hbWUiOiAic3dheSIsCiAgICJzYW1wbGVycyI6IFsKICAgIHsKICAgICAiaW5wdXQi"
     "OiA3LAogICAgICJvdXRwdXQiOiA4LAogICAgICJpbnRlcnBvbGF0aW9uIjogIkxJTkVBUiIKICAgIH0KICAgXSwKICAgImNoYW5uZWxz"
     "IjogWwogICAgewogICAgICJzYW1wbGVyIjogMCwKICAgICAidGFyZ2V0IjogewogICAgICAibm9kZSI6IDEsCiAgICAgICJwYXRoIjog"
     "InRyYW5zbGF0aW9uIgogICAgIH0KICAgIH0KICAgXQogIH0KIF0KfQ=="),
]


@pytest.mark.parametrize(("name", "suffix", "data"), FINDINGS, ids=[f[0] for f in FINDINGS])
def test_a_fuzzer_finding_is_refused_naming_the_file(tmp_path: Path, name: str, suffix: str,
                                                     data: str) -> None:
    path = tmp_path / f"{name}{suffix}"
    path.write_bytes(base64.b64decode(data))
    with pytest.raises(ModelLoadError) as refused:
        load_model(path)
    assert str(path) in str(refused.value)
