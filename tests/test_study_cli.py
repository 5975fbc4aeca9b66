"""The ``oxgear`` command line: help a new user can follow, the stiffness command,
config round trip, overrides, and one-line errors with status 2."""

import subprocess
import sys

import numpy as np
import pytest

import oxgear as ox
from oxgear.cli import build_parser, main
from oxgear.study import StudyConfig


def test_help_lists_every_command_with_examples(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    text = capsys.readouterr().out
    for cmd in ("demo", "run", "config", "stiffness", "report", "sweep"):
        assert f"  {cmd}" in text and f"oxgear {cmd}" in text
    for cmd in ("demo", "run", "config", "stiffness", "report", "sweep"):
        sub = build_parser()._subparsers._group_actions[0].choices[cmd]
        assert sub.description and len(sub.format_help()) > 200


def test_console_script_runs():
    out = subprocess.run(
        [sys.executable, "-m", "oxgear", "--version"], capture_output=True, text=True, check=True
    )
    assert out.stdout.startswith("oxgear ")


def test_config_writes_a_complete_study_that_runs_back(tmp_path, capsys):
    path = tmp_path / "study.toml"
    assert main(["config", "--set", "cracks.length=3e-3", "-o", str(path)]) == 0
    cfg = StudyConfig.from_toml(path)
    assert cfg == StudyConfig.default().with_value("cracks.length", 3e-3)
    assert main(["config", str(path), "--set", "sensors.noise=0.2"]) == 0
    assert "noise = 0.2" in capsys.readouterr().out


def test_bad_override_is_one_line(tmp_path, capsys):
    rc = main(["run", "--set", "cracks.lenght=3e-3", str(tmp_path / "missing.toml")])
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "missing.toml: cannot be read" in err[0]
    path = tmp_path / "s.toml"
    path.write_text("")
    assert (
        main(["run", str(path), "--set", "cracks.lenght=3e-3", "--out", str(tmp_path / "o")]) == 2
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "oxgear: error: overrides: cracks.lenght: not a study key (no key 'lenght' "
        "in cracks; valid keys: cases, length, angle_deg, sun, planet_sun_side, "
        "planet_ring_side, ring)"
    ]


def test_stiffness_command_writes_an_exact_curve(tmp_path, capsys):
    out = tmp_path / "k.npz"
    args = [
        "stiffness",
        "--crack",
        "driver",
        "--crack-length",
        "4e-3",
        "--positions",
        "60",
        "--cycles",
        "3",
        "--out",
        str(out),
    ]
    assert main(args) == 0
    assert "mean torsional" in capsys.readouterr().out
    k = ox.MeshStiffness.load(out)
    ref = ox.mesh_stiffness(
        ox.thesis.sun_planet_pair(tip_round_radius=1e-4),
        positions=60,
        cycles=3,
        method="analytic",
        driver_crack=ox.Crack(4e-3, 60.0, 1),
    )
    np.testing.assert_array_equal(k.torsional, ref.torsional)
    assert {p.suffix for p in tmp_path.iterdir()} == {".npz", ".csv", ".png", ".toml"}
    csv = (tmp_path / "k.csv").read_text().splitlines()
    assert csv[0].startswith("angle_deg,torsional_Nm_per_rad") and len(csv) == 61
    # The written pair definition reproduces the curve.
    assert (
        main(["stiffness", str(tmp_path / "k.toml"), "--out", str(tmp_path / "k2.npz"), "--quiet"])
        == 0
    )
    assert ox.MeshStiffness.load(tmp_path / "k2.npz") == k


def test_stiffness_of_an_internal_pair_from_a_file(tmp_path):
    pair = tmp_path / "ring.toml"
    pair.write_text(
        "[driver]\nteeth = 39\n[driven]\nteeth = 99\ninternal = true\n"
        "addendum_coef = 0.849\nrim_outer_radius = 0.609\n"
        "[stiffness]\npositions = 36\ncycles = 1\n"
    )
    assert main(["stiffness", str(pair), "--out", str(tmp_path / "r.npz"), "--quiet"]) == 0
    k = ox.MeshStiffness.load(tmp_path / "r.npz")
    assert k.meta["pair"]["internal"] and k.positions == 36


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--driver-teeth", "2"], "driver.teeth (--driver-teeth) = 2: must be >= 3"),
        (["--module", "-1"], "driver.module (--module) = -1.0: must be > 0 (m)"),
        (["--driver-teeth", "6"], "driver: impossible geometry: undercut"),
        (["--crack", "driven", "--crack-length", "0.05"], "crack: crack: length = 5.0000e-2 m"),
        (["--method", "fe", "--torque", "0"], "torque"),
    ],
)
def test_stiffness_errors_name_the_flag(args, expected, tmp_path, capsys):
    assert main(["stiffness", *args, "--out", str(tmp_path / "k.npz")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and expected in err[0], err
    assert not any(tmp_path.iterdir())


def test_report_of_a_non_output_folder(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    assert "not an oxgear output folder" in capsys.readouterr().err
