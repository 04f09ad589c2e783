"""Bad COLLADA input: one test per case, each a clear ModelLoadError naming the file and the element."""

from __future__ import annotations

import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

from engine.assets import ModelLoadError, collada, collada_archive, load_model
from engine.assets.xml_safety import parse_xml_bytes
from engine.maths.triangulate import MAX_EAR_CLIP_CORNERS
from tests.engine.test_collada_synthetic import (
    DEFAULTS,
    collada_text,
    image_texture_text,
    write_collada,
)


def _fails(path: Path, *fragments: str) -> ModelLoadError:
    """Load ``path``, expect ModelLoadError whose message names the file and holds every fragment."""
    with pytest.raises(ModelLoadError) as info:
        load_model(path)
    message = str(info.value)
    assert str(path) in message
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"
    return info.value


def _write(tmp_path: Path, text: str, name: str = "bad.dae") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _changed(tmp_path: Path, old: str, new: str) -> Path:
    text = collada_text()
    assert old in text
    return _write(tmp_path, text.replace(old, new, 1))


def test_missing_file(tmp_path: Path) -> None:
    _fails(tmp_path / "absent.dae", "file", "does not exist")


def test_not_xml(tmp_path: Path) -> None:
    _fails(_write(tmp_path, "this is { not xml"), "XML")


def test_empty_file(tmp_path: Path) -> None:
    _fails(_write(tmp_path, ""), "XML")


def test_xml_that_is_not_collada(tmp_path: Path) -> None:
    _fails(_write(tmp_path, '<?xml version="1.0"?><svg><g/></svg>'), "<svg>", "not a COLLADA document")


def test_reference_to_a_missing_source(tmp_path: Path) -> None:
    path = _changed(tmp_path, 'source="#strip-positions"', 'source="#nowhere"')
    _fails(path, '<input semantic="POSITION">', "'#nowhere'", "no element with id")


def test_reference_to_a_missing_geometry(tmp_path: Path) -> None:
    _fails(_changed(tmp_path, 'url="#tri"', 'url="#gone"'), "<instance_geometry>", "'#gone'")


def test_position_index_out_of_range(tmp_path: Path) -> None:
    path = _changed(tmp_path, "<p>0 0 1 1 3 3 2 2", "<p>0 0 1 1 9 3 2 2")
    _fails(path, "<polylist>", "POSITION index 9", "out of range")


def test_negative_index(tmp_path: Path) -> None:
    _fails(_changed(tmp_path, "<p>0 0 1 1 3 3 2 2", "<p>0 0 1 1 3 -1 2 2"), "<polylist>", "TEXCOORD index -1")


def test_array_count_that_does_not_match_its_array(tmp_path: Path) -> None:
    path = write_collada(tmp_path, positions_count="21")
    _fails(path, '<float_array id="strip-positions-array">', "count=21", "18 values")


def test_accessor_that_overruns_its_array(tmp_path: Path) -> None:
    _fails(write_collada(tmp_path, vertex_count="7"), "<accessor>", "count=7", "holds 18")


def test_polylist_whose_p_does_not_match_vcount(tmp_path: Path) -> None:
    _fails(_changed(tmp_path, "<vcount>4 4</vcount>", "<vcount>4 5</vcount>"), "<p>", "need 18")


def test_vcount_entries_that_do_not_match_count(tmp_path: Path) -> None:
    _fails(_changed(tmp_path, '<polylist material="mat" count="2">', '<polylist material="mat" count="3">'),
           "<vcount>", "count=3")


@pytest.mark.parametrize("token", ["nan", "inf", "-Infinity"])
def test_nan_or_infinity_in_an_array(tmp_path: Path, token: str) -> None:
    path = write_collada(tmp_path, positions=DEFAULTS["positions"].replace("0 0 2", f"0 0 {token}"))
    _fails(path, '<float_array id="strip-positions-array">', "NaN or infinity")


def test_text_that_is_not_a_number(tmp_path: Path) -> None:
    path = write_collada(tmp_path, positions=DEFAULTS["positions"].replace("0 0 2", "0 0 two"))
    _fails(path, '<float_array id="strip-positions-array">', "'two' is not a number")


def test_huge_declared_counts_fail_before_allocating(tmp_path: Path) -> None:
    huge = str(10**15)
    cases = [
        write_collada(tmp_path, name="a.dae", vertex_count=huge),
        write_collada(tmp_path, name="b.dae", positions_count=huge),
        _changed(tmp_path, '<triangles count="1">', f'<triangles count="{huge}">'),
        _changed(tmp_path, '<vertex_weights count="6">', f'<vertex_weights count="{huge}">'),
    ]
    for path in cases:
        start = time.perf_counter()
        _fails(path)
        assert time.perf_counter() - start < 2.0


def test_a_concave_polygon_over_the_corner_limit(tmp_path: Path) -> None:
    corners = MAX_EAR_CLIP_CORNERS + 4  # the strip's quad, round and round: a self-overlapping polygon
    ring = " ".join(f"{k} {k}" for k in (0, 1, 3, 2) * (corners // 4))
    primitive = ('<polylist material="mat" count="1">'
                 '<input semantic="VERTEX" source="#strip-vertices" offset="0"/>'
                 '<input semantic="TEXCOORD" source="#strip-uv" offset="1" set="0"/>'
                 f"<vcount>{corners}</vcount><p>{ring}</p></polylist>")
    _fails(write_collada(tmp_path, primitive=primitive), "<polylist>", f"{corners} corners",
           f"at most {MAX_EAR_CLIP_CORNERS}")


def test_skin_joint_index_out_of_range(tmp_path: Path) -> None:
    path = write_collada(tmp_path, v=DEFAULTS["v"].replace("1 0 1 0", "7 0 1 0"))
    _fails(path, "<v>", "joint index 7", "2 joints")


def test_skin_weight_index_out_of_range(tmp_path: Path) -> None:
    path = write_collada(tmp_path, v=DEFAULTS["v"].replace("1 0 1 0", "1 5 1 0"))
    _fails(path, "<v>", "weight index 5")


def test_negative_weight(tmp_path: Path) -> None:
    _fails(write_collada(tmp_path, weights="1 -0.5"), "<v>", "negative weight")


def test_vertex_weights_count_that_does_not_match_the_mesh(tmp_path: Path) -> None:
    _fails(_changed(tmp_path, '<vertex_weights count="6">', '<vertex_weights count="5">'),
           "<vertex_weights>", "6 vertices")


def test_skin_joint_missing_from_the_scene(tmp_path: Path) -> None:
    names = '<Name_array id="skin-joints-array" count="2">J0 Ghost</Name_array>'
    path = write_collada(tmp_path, joint_array=names)
    _fails(path, '<controller id="skin">', "'Ghost'")


def test_joint_accessor_longer_than_its_name_array(tmp_path: Path) -> None:
    path = write_collada(tmp_path, joint_array='<Name_array id="skin-joints-array" count="1">J0</Name_array>')
    _fails(path, "<accessor>", "count=2")


@pytest.mark.parametrize("extra", ["bind_shape", "zero"])
def test_joint_and_inverse_bind_counts_differ(tmp_path: Path, extra: str) -> None:
    # "zero": the extra matrix is also singular, and has no joint name to report (the zae fuzz run's
    # IndexError from inside the singular-matrix message)
    matrix = DEFAULTS["bind_shape"] if extra == "bind_shape" else " ".join(["0"] * 16)
    text = collada_text().replace('<float_array id="skin-ibm-array" count="32">',
                                  '<float_array id="skin-ibm-array" count="48">')
    text = text.replace(DEFAULTS["ibm"], DEFAULTS["ibm"] + " " + matrix)
    accessor = '<accessor source="#skin-ibm-array" count="{}"'
    text = text.replace(accessor.format(2), accessor.format(3))
    _fails(_write(tmp_path, text), "<joints>", "2 joints but 3 inverse bind matrices")


def test_bad_up_axis(tmp_path: Path) -> None:
    _fails(write_collada(tmp_path, up="W_UP"), "<up_axis>", "'W_UP'")


def test_bad_unit(tmp_path: Path) -> None:
    _fails(write_collada(tmp_path, unit='<unit meter="-1"/>'), "<unit>", "positive")


def test_matrix_with_the_wrong_number_of_values(tmp_path: Path) -> None:
    _fails(write_collada(tmp_path, armature="<matrix>1 0 0</matrix>"), "<matrix>", "expected 16")


def test_instance_node_cycle(tmp_path: Path) -> None:
    library = '<library_nodes><node id="loop"><instance_node url="#loop"/></node></library_nodes>'
    scene = '<node id="s"><instance_node url="#loop"/></node>'
    path = write_collada(tmp_path, library_nodes=library, extra_scene=scene)
    _fails(path, '<node id="loop">', "cycle")


def test_instance_node_explosion_is_refused(tmp_path: Path) -> None:
    nodes = "".join(f'<node id="n{i}"><instance_node url="#n{i + 1}"/><instance_node url="#n{i + 1}"/></node>'
                    for i in range(40))
    path = write_collada(tmp_path, library_nodes=f'<library_nodes>{nodes}<node id="n40"/></library_nodes>',
                         extra_scene='<node id="s"><instance_node url="#n0"/></node>')
    start = time.perf_counter()
    _fails(path, "more than")
    assert time.perf_counter() - start < 1.0  # counted before building, not built and then refused


@pytest.mark.parametrize(("old", "new"), [
    ("<authoring_tool>hand</authoring_tool>", "<authoring_tool>&x;</authoring_tool>"),
    ('<material id="Mat" name="Mat">', '<material id="Mat" name="&x;">'),
], ids=["text", "attribute"])
def test_external_entity_never_reaches_the_model(tmp_path: Path, old: str, new: str) -> None:
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET-4711", encoding="utf-8")
    text = collada_text().replace(
        '<?xml version="1.0" encoding="utf-8"?>',
        f'<?xml version="1.0" encoding="utf-8"?>\n<!DOCTYPE COLLADA [<!ENTITY x SYSTEM "file://{secret}">]>')
    error = _fails(_write(tmp_path, text.replace(old, new)), "entit")
    assert "TOP-SECRET" not in str(error)


def test_billion_laughs_fails_fast(tmp_path: Path) -> None:
    entities = '<!ENTITY l0 "lol">' + "".join(
        f'<!ENTITY l{i} "{f"&l{i - 1};" * 10}">' for i in range(1, 12))
    text = (f'<?xml version="1.0"?><!DOCTYPE COLLADA [{entities}]>'
            '<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">'
            "<asset><title>&l11;</title></asset></COLLADA>")
    path = _write(tmp_path, text)
    start = time.perf_counter()
    _fails(path)
    assert time.perf_counter() - start < 2.0


def test_internal_entities_alone_are_refused() -> None:
    with pytest.raises(ModelLoadError, match="<!DOCTYPE>"):
        parse_xml_bytes(b'<!DOCTYPE a [<!ENTITY e "x">]><a>&e;</a>', "mem.xml")


def test_zae_that_is_not_a_zip(tmp_path: Path) -> None:
    _fails(_write(tmp_path, "PK? no", name="bad.zae"), "zip archive")


def test_zae_without_a_document(tmp_path: Path) -> None:
    path = tmp_path / "empty.zae"
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("readme.txt", "nothing here")
    _fails(path, "zip archive", "no .dae")


@pytest.mark.parametrize("root", ["../outside.dae", "/etc/model.dae", "a/../../x.dae", "C:/x.dae"])
def test_zae_manifest_that_leaves_the_archive(tmp_path: Path, root: str) -> None:
    path = tmp_path / "escape.zae"
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("manifest.xml", f"<dae_root>{root}</dae_root>")
        zf.writestr("model.dae", collada_text())
    _fails(path, "manifest.xml <dae_root>", "leaves the archive")


def test_zae_image_that_leaves_the_archive(tmp_path: Path) -> None:
    text = image_texture_text("../../etc/passwd")
    path = tmp_path / "escape.zae"
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("model.dae", text)
    _fails(path, '<image id="tex">', "leaves the archive")


def test_error_is_a_value_error_with_its_parts(tmp_path: Path) -> None:
    error = _fails(write_collada(tmp_path, up="SIDEWAYS"))
    assert isinstance(error, ValueError)
    assert error.path == str(tmp_path / "model.dae") and "<up_axis>" in error.where
    assert "SIDEWAYS" in error.problem


def test_a_reference_to_a_duplicate_id_naming_different_elements_is_ambiguous(tmp_path: Path) -> None:
    """The skin's ``#strip`` names two different geometries (tests/engine/test_collada_exporter_quirks.py:
    copies of one element, and duplicates never looked up, are read)."""
    text = collada_text().replace('<geometry id="tri"', '<geometry id="strip"', 1)
    text = text.replace('"#tri"', '"#strip"')
    _fails(_write(tmp_path, text), '<geometry id="strip"', "duplicate id 'strip'", "ambiguous")


def test_reference_to_an_entity_of_an_external_dtd(tmp_path: Path) -> None:
    text = collada_text().replace('<?xml version="1.0" encoding="utf-8"?>',
                                  '<?xml version="1.0" encoding="utf-8"?>\n'
                                  '<!DOCTYPE COLLADA SYSTEM "http://127.0.0.1:9/collada.dtd">')
    harmless = load_model(_write(tmp_path, text, "harmless.dae"))  # the DTD is never fetched
    assert harmless.skeleton.names == ("J0", "J1")
    text = text.replace("0 0 2 1 0 2</float_array>", "0 0 2 1 0 2 &xxe;</float_array>")
    _fails(_write(tmp_path, text), "<float_array>", "entity reference &xxe;")


@pytest.mark.parametrize("uri", ["../secret.png", "%2E%2E/secret.png", "{root}/secret.png", "file://{root}/secret.png",
                                 "link.png"])
def test_image_outside_the_model_folder_is_refused(tmp_path: Path, uri: str) -> None:
    folder = tmp_path / "model"
    folder.mkdir()
    (tmp_path / "secret.png").write_bytes(b"\x89PNG secret")
    (folder / "link.png").symlink_to(tmp_path / "secret.png")
    path = _write(folder, image_texture_text(uri.format(root=tmp_path)))
    _fails(path, '<image id="tex">', "outside the model's folder")


def test_image_reference_outside_falls_back_to_its_name_inside_the_folder(tmp_path: Path) -> None:
    (tmp_path / "skin.png").write_bytes(b"\x89PNG")
    for uri in ("file:///C:/maya/project/skin.png", "/nowhere/skin.png", "http://example.invalid/skin.png"):
        model = load_model(_write(tmp_path, image_texture_text(uri)))
        expected = None if uri.startswith("http") else str(tmp_path / "skin.png")
        assert next(m for m in model.materials if m.name == "Mat").texture_path == expected, uri


def test_zae_member_that_cannot_be_inflated(tmp_path: Path) -> None:
    path = tmp_path / "corrupt.zae"
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("model.dae", collada_text())
    data = bytearray(path.read_bytes())
    data[60] ^= 0xFF  # inside the compressed document
    path.write_bytes(bytes(data))
    _fails(path, "zip member 'model.dae'", "cannot be read")


def test_zae_zip_bomb_is_refused_before_inflating(tmp_path: Path) -> None:
    path = tmp_path / "bomb.zae"
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("model.dae", collada_text().replace("<COLLADA", "<COLLADA" + " " * 20_000_000, 1))
    start = time.perf_counter()
    _fails(path, "zip member 'model.dae'", "zip bomb")
    assert time.perf_counter() - start < 1.0


def test_singular_inverse_bind_matrix(tmp_path: Path) -> None:
    zero = " ".join(["0"] * 16)
    _fails(write_collada(tmp_path, ibm=f"{zero} {DEFAULTS['ibm'].split(' ', 16)[-1]}"), "<joints>", "'J0'",
           "singular")


def test_node_scaled_to_zero_still_gives_finite_data(tmp_path: Path) -> None:
    model = load_model(write_collada(tmp_path, static_node='<node id="hidden"><scale>0 0 0</scale>'
                                                           '<instance_geometry url="#tri"/></node>'))
    for mesh in model.meshes:
        assert np.all(np.isfinite(mesh.positions)) and np.all(np.isfinite(mesh.normals))
        np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-5)


def test_absurd_magnitudes_are_refused(tmp_path: Path) -> None:
    path = write_collada(tmp_path, positions=DEFAULTS["positions"].replace("0 0 2", "0 0 1e300"))
    _fails(path, '<float_array id="strip-positions-array">', "magnitudes above")


def test_transforms_that_overflow_are_refused(tmp_path: Path) -> None:
    scales = "".join(f'<node id="s{i}"><scale>1e17 1e17 1e17</scale>' for i in range(20))
    nodes = scales + '<instance_geometry url="#tri"/>' + "</node>" * 20
    _fails(write_collada(tmp_path, static_node=nodes), '<geometry id="tri"', "overflow")


def test_many_sibling_nodes_load_fast(tmp_path: Path) -> None:
    path = write_collada(tmp_path, extra_scene="".join(f'<node id="n{i}"/>' for i in range(20_000)))
    start = time.perf_counter()
    assert load_model(path).skeleton.names == ("J0", "J1")
    assert time.perf_counter() - start < 5.0  # linear, not quadratic, in the node count


def test_zae_member_above_the_size_cap(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(collada_archive, "MAX_MEMBER_BYTES", 4096)  # the real cap is 64 MiB
    path = tmp_path / "large.zae"
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("model.dae", collada_text())
    _fails(path, "zip member 'model.dae'", "4096 byte limit")


def test_more_joints_than_16_bit_indices_can_name(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(collada, "MAX_JOINTS", 1)  # the real limit is 65536
    _fails(write_collada(tmp_path), "skeleton", "at most 1")
