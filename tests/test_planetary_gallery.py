"""The planetary example (figures of docs/dynamics.md and docs/validation.md) runs end
to end and reproduces the kinematic impact counts and the thesis's operating point."""

import importlib.util
from pathlib import Path

import pytest

EXAMPLE = Path(__file__).parents[1] / "examples" / "planetary_dynamics.py"


def test_example_writes_the_figures_and_counts_the_impacts(tmp_path):
    spec = importlib.util.spec_from_file_location("planetary_dynamics", EXAMPLE)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    out = example.main(tmp_path)
    assert {p.name for p in tmp_path.glob("*.png")} == {
        "planetary_healthy.png",
        "planetary_cracks.png",
        "planetary_pins.png",
        "planetary_phasing.png",
    }
    assert out["speed"]["carrier"] == pytest.approx(27.60, abs=0.005)
    assert out["speed"]["sun"] == pytest.approx(157.7, abs=0.05)
    for rate, expected in out["counts"].values():
        assert rate == pytest.approx(expected, rel=1e-12)
    t71 = out["table_7_1"]
    assert t71["mean", "healthy"] == pytest.approx(27.60, abs=0.005)
    # Every crack raises the kurtosis of the residual carrier speed (Table 7.2's FM4);
    # with the analytic stiffness the ring-side cracks most (docs/validation.md).
    t72 = out["table_7_2"]
    for case in t72.columns[1:]:
        assert t72["kurtosis", case] > t72["kurtosis", "healthy"]
    for case in ("planet 1 tooth, ring side", "ring tooth"):
        assert t72["kurtosis", case] > 2 * t72["kurtosis", "healthy"]
