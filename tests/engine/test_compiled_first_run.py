"""What a first run says and shows: the cold-cache notice, the cache check and the kernel count
(engine/maths/compiled.py), and the demo's loading screen (game_demo/loading.py)."""

from __future__ import annotations

import types

import numpy as np
import pytest

from engine.maths import compiled


def _compile_event(module: str):
    dispatcher = types.SimpleNamespace(py_func=types.SimpleNamespace(__module__=module))
    return types.SimpleNamespace(data={"dispatcher": dispatcher})


def test_the_first_compile_of_our_kernels_is_announced_once(capsys, monkeypatch) -> None:
    monkeypatch.delenv("PYGLET_GAIT_QUIET", raising=False)
    monkeypatch.setattr(compiled._ColdCacheNotice, "said", False)
    notice = compiled._ColdCacheNotice()
    notice.on_start(_compile_event("numba.np.arraymath"))  # numba's own helpers: not ours
    assert capsys.readouterr().err == ""
    notice.on_start(_compile_event("gait_systems.kernels.legs"))
    notice.on_start(_compile_event("engine.maths.roots"))
    err = capsys.readouterr().err
    assert err.count("pyglet-gait: compiling the numba kernels") == 1 and "game_demo.warmup" in err


def test_the_notice_keeps_quiet_when_asked(capsys, monkeypatch) -> None:
    monkeypatch.setenv("PYGLET_GAIT_QUIET", "1")
    monkeypatch.setattr(compiled._ColdCacheNotice, "said", False)
    compiled._ColdCacheNotice().on_start(_compile_event("gait_systems.kernels.legs"))
    assert capsys.readouterr().err == ""


def test_a_cache_is_warm_with_an_index_file_per_kernel(tmp_path, monkeypatch) -> None:
    monkeypatch.setattr(compiled, "cache_dir", lambda package: tmp_path / package)
    assert not compiled.cache_is_warm("engine")  # no folder
    (tmp_path / "engine").mkdir()
    assert not compiled.cache_is_warm("engine")  # empty
    engine_kernels = sum(1 for k in compiled.KERNELS if k.py_func.__module__.startswith("engine."))
    for k in range(max(engine_kernels, 1) - 1):
        (tmp_path / "engine" / f"k{k}.nbi").write_bytes(b"")
    assert not compiled.cache_is_warm("engine")  # one index file short
    (tmp_path / "engine" / "last.nbi").write_bytes(b"")
    assert compiled.cache_is_warm("engine")


def test_kernels_count_as_compiled_once_they_have_a_signature() -> None:
    @compiled.jit
    def _twice(x: float) -> float:
        return 2.0 * x

    done, total = compiled.compiled_kernels()
    assert compiled.KERNELS[-1] is _twice and not _twice.signatures
    assert _twice(1.5) == 3.0
    assert compiled.compiled_kernels() == (done + 1, total)
    compiled.KERNELS.remove(_twice)


@pytest.mark.gl
def test_the_loading_screen_draws_its_progress(gl_window) -> None:
    import pyglet

    from game_demo.loading import BAR, TRACK, LoadingScreen

    screen = LoadingScreen(gl_window)
    screen.draw(10, 40, 8.0)
    assert screen.figures.text == "10 of 40 kernels, 8 s, about 24 s left"
    image = pyglet.image.get_buffer_manager().get_color_buffer().get_image_data()
    rgb = np.frombuffer(image.get_data("RGB", image.width * 3), np.uint8)
    pixels = rgb.reshape(image.height, image.width, 3)
    width = min(560, int(0.7 * gl_window.width))
    left, y = (gl_window.width - width) // 2, gl_window.height // 2 - 10 + 9
    np.testing.assert_allclose(pixels[y, left + width // 8], BAR, atol=8)  # a quarter done
    np.testing.assert_allclose(pixels[y, left + 3 * width // 4], TRACK, atol=8)
