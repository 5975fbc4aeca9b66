"""Every script of the examples/ gallery runs as a user would run it, within its time
budget, and writes what it says."""

import subprocess
import sys
import time
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).parents[1] / "examples"

#: script -> (time budget in s, files it writes into the output folder)
GALLERY = {
    "study_geometry.py": (30, ["study_geometry.png"]),
    "analytic_stiffness.py": (30, []),
    "planet_mesh_tables.py": (30, ["planet_mesh_tables.png"]),
    "rig_signal_diagnostics.py": (45, ["rig_signal_diagnostics.png"]),
    "crack_sweep.py": (60, ["crack_sweep.png", "sweep.csv", "sweep.json"]),
    "noise_sweep.py": (60, ["noise_sweep.png"]),
    "run_study.py": (60, ["sun-crack-3mm/report.html"]),
    "diagnostics_gallery.py": (60, ["diagnostics_spwvd.png"]),
    "fe_cracked_sun.py": (60, ["cracked_sun.png", "cracked_sun.vtu"]),
    "spur_crack_centre_distance.py": (60, ["spur_crack_centre_distance.png"]),
    "planetary_dynamics.py": (60, ["planetary_cracks.png", "planetary_phasing.png"]),
}


def test_every_example_is_in_the_gallery():
    assert {p.name for p in EXAMPLES.glob("*.py")} == set(GALLERY)


@pytest.mark.parametrize("script", sorted(GALLERY))
def test_example_runs_within_its_budget(script, tmp_path):
    budget, files = GALLERY[script]
    arg = str(tmp_path / "out.png") if script == "analytic_stiffness.py" else str(tmp_path)
    t0 = time.perf_counter()
    out = subprocess.run(
        [sys.executable, str(EXAMPLES / script), arg],
        capture_output=True,
        text=True,
        timeout=budget * 3,
        cwd=tmp_path,
    )
    elapsed = time.perf_counter() - t0
    assert out.returncode == 0, out.stderr[-3000:]
    assert elapsed < budget, f"{script} took {elapsed:.1f} s (budget {budget} s)"
    assert out.stdout.strip()
    for f in files:
        assert (tmp_path / f).is_file(), f
