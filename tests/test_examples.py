"""Every script of the examples/ gallery runs as a user would run it and writes what
it says. How long they take is measured in benchmarks/, not here: a loaded CI machine
would fail a wall-clock budget whatever the code does; the timeout only stops a hang."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).parents[1] / "examples"

#: script -> files it writes into the output folder
GALLERY = {
    "study_geometry.py": ["study_geometry.png"],
    "analytic_stiffness.py": [],
    "planet_mesh_tables.py": ["planet_mesh_tables.png"],
    "rig_signal_diagnostics.py": ["rig_signal_diagnostics.png"],
    "crack_sweep.py": ["crack_sweep.png", "sweep.csv", "sweep.json"],
    "noise_sweep.py": ["noise_sweep.png"],
    "run_study.py": ["sun-crack-3mm/report.html"],
    "diagnostics_gallery.py": ["diagnostics_spwvd.png"],
    "fe_cracked_sun.py": ["cracked_sun.png", "cracked_sun.vtu"],
    "spur_crack_centre_distance.py": ["spur_crack_centre_distance.png"],
    "planetary_dynamics.py": ["planetary_cracks.png", "planetary_phasing.png"],
}

#: A script still running after this long hangs (each takes well under a minute on
#: an idle 2-core machine).
HANG_TIMEOUT = 900


def test_every_example_is_in_the_gallery():
    assert {p.name for p in EXAMPLES.glob("*.py")} == set(GALLERY)


@pytest.mark.parametrize("script", sorted(GALLERY))
def test_example_runs_and_writes_its_files(script, tmp_path):
    arg = str(tmp_path / "out.png") if script == "analytic_stiffness.py" else str(tmp_path)
    out = subprocess.run(
        [sys.executable, str(EXAMPLES / script), arg],
        capture_output=True,
        text=True,
        timeout=HANG_TIMEOUT,
        cwd=tmp_path,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.stdout.strip()
    for f in GALLERY[script]:
        assert (tmp_path / f).is_file(), f
