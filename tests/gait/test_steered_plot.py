"""The steered crowd benchmark's density plot (issue 18 item 5: the figures people see)."""

from __future__ import annotations

from pathlib import Path

import pytest


def test_the_density_plot_draws_every_density(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    from benchmarks.steered_crowd import plot_densities

    def stages(frame: float, steering: float) -> dict[str, float]:
        return {"frame": frame, "SteeringProcessor": steering, "search": 0.3 * steering,
                "avoid": 0.4 * steering}

    rows = [(d, stages(10.0 + d, 2.0 + d)) for d in (0.1, 0.5, 1.0, 2.0)]
    out = tmp_path / "plots" / "steered.png"
    plot_densities(rows, stages(9.0, 0.8), 1000, out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000
