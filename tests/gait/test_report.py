"""The report writes its plots and figures (matplotlib is a test extra)."""

from __future__ import annotations

import pytest

from game_demo import report


def test_report_writes_pngs_and_figures(tmp_path, capsys) -> None:
    pytest.importorskip("matplotlib")
    assert report.main(["--out", str(tmp_path), "--seconds", "6", "--presets", "normal,brisk"]) == 0
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names == ["heel_height.png", "joint_angles_brisk.png", "joint_angles_normal.png",
                     "movement_profile.png", "pelvis.png", "slip.png"]
    assert all(p.stat().st_size > 10_000 for p in tmp_path.glob("*.png"))
    out = capsys.readouterr().out
    for key in ("gvs_knee_flexion", "gait_profile_score", "knee_swing_peak", "slip_max_mm"):
        assert out.count(key) >= 1, key
    assert out.count("gait_profile_score") == 2  # one lab block per preset


def test_report_refuses_a_missing_model(tmp_path, capsys) -> None:
    assert report.main(["--out", str(tmp_path), "--model", str(tmp_path / "nope.dae")]) == 2
    assert "cannot load model" in capsys.readouterr().err
