"""Near-misses real COLLADA exporters write, read as Blender reads them (issue 19).

Each test rebuilds, on the small two-joint strip of ``test_collada_synthetic``, one construct found
in a real exporter's file that Blender 4.5 imports and the loader used to refuse (assimp's test
models, ``test/models/Collada``; the files themselves are not part of this repository):

* ``meter="0,010000"`` and ``-7,589569``: Autodesk's FBX COLLADA exporter run in a decimal-comma
  locale (``earthCylindrical.DAE``, ``teapots.DAE``);
* ``<rotate>0 0 0 0</rotate>``: its pivot nodes (``anims_with_full_rotations_between_keys.DAE``);
* one id on several elements: Blender 2.48's Illusoft exporter repeats an ``<image>`` per use
  (``regr01.dae``), ColladaMaya writes an empty ``<light>`` before the full one under the same id
  (``cube_tristrips.dae``);
* an ``<instance_material>`` whose target was never written (``cube_emptyTags.dae``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from engine.assets import Model, ModelLoadError, load_model
from tests.engine.test_collada_synthetic import collada_text, write_collada


def _strip(model: Model):
    return next(m for m in model.meshes if m.name.startswith("strip"))


def _same_geometry(a: Model, b: Model) -> None:
    np.testing.assert_allclose(a.skeleton.rest_global(), b.skeleton.rest_global(), atol=1e-12)
    for ma, mb in zip(a.meshes, b.meshes, strict=True):
        np.testing.assert_allclose(ma.positions, mb.positions, atol=1e-6)


def _text_file(tmp_path: Path, text: str, name: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_numbers_with_a_decimal_comma_read_as_numbers(tmp_path: Path) -> None:
    plain = load_model(write_collada(tmp_path, "plain.dae", unit='<unit meter="0.5"/>',
                                     positions="0 0 0 1 0 0 0 0 1 1 0 1 0 0 2.5 1 0 2.5"))
    comma = load_model(write_collada(tmp_path, "comma.dae", unit='<unit meter="0,500000"/>',
                                     positions="0 0 0 1 0 0 0 0 1 1 0 1 0 0 2,5 1 0 2,500000",
                                     j1="<translate>0 0 1,000000</translate>"))
    _same_geometry(plain, comma)
    assert _strip(comma).positions[:, 1].max() == pytest.approx(1.25)


def test_a_comma_is_still_no_separator(tmp_path: Path) -> None:
    """Only one comma between two runs of digits reads as a decimal comma: ``0,0,1`` stays refused."""
    with pytest.raises(ModelLoadError, match="'0,0,1' is not a number"):
        load_model(write_collada(tmp_path, j1="<translate>0 0 0,0,1</translate>"))


@pytest.mark.parametrize("rotate", ["0 0 0 0", "0 0 0 90"])
def test_a_rotation_about_no_axis_turns_nothing(tmp_path: Path, rotate: str) -> None:
    base = load_model(write_collada(tmp_path, "base.dae"))
    turned = load_model(write_collada(tmp_path, "zero.dae",
                                      j1=f"<translate>0 0 1</translate><rotate>{rotate}</rotate>"))
    _same_geometry(base, turned)


def test_copies_of_one_element_under_one_id_read_as_that_element(tmp_path: Path) -> None:
    material = '<material id="Mat" name="Mat"><instance_effect url="#Mat-fx"/></material>'
    text = collada_text()
    assert text.count(material) == 1
    model = load_model(_text_file(tmp_path, text.replace(material, material * 3), "copies.dae"))
    assert model.materials[_strip(model).material].diffuse_color == pytest.approx((0.2, 0.4, 0.6, 1.0))


def test_a_duplicate_id_nothing_looks_up_does_no_harm(tmp_path: Path) -> None:
    """The mesh node takes the id of a joint (joints are found by sid first, and nothing refers to the
    node by id): the model loads as without the clash."""
    base = load_model(write_collada(tmp_path, "base.dae"))
    text = collada_text()
    clash = load_model(_text_file(tmp_path, text.replace('<node id="Body"', '<node id="J1"', 1), "clash.dae"))
    _same_geometry(base, clash)
    assert clash.skeleton.names == base.skeleton.names


def test_an_instance_material_naming_nothing_gets_the_default_material(tmp_path: Path) -> None:
    text = collada_text().replace('target="#Mat"', 'target="#Blue"', 1)
    model = load_model(_text_file(tmp_path, text, "missing.dae"))
    assert model.materials[_strip(model).material].name == "default"
    (note,) = model.metadata["material_notes"]
    assert "'#Blue'" in note and "default material" in note
