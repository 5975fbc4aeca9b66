"""Measurement as on a rig (noise, speed fluctuation, tachometer) and the thesis's
diagnostics recovering the carrier-angle record from it."""

import math

import numpy as np
import pytest

from oxgear import InputError, thesis
from oxgear import diagnostics as dx
from oxgear.study.analysis import AnalysisSettings, analyze, angle_record
from oxgear.study.signals import RigOptions, SensorSignal, measure

W = 27.6  # rad/s


def shape(theta):
    """A carrier-angle signature: mesh order 99 and harmonics, a local event at 60°."""
    bump = np.exp(-0.5 * ((np.mod(theta, 2 * np.pi) - np.pi / 3) / 0.02) ** 2)
    return np.cos(99 * theta) + 0.5 * np.cos(198 * theta) + 0.3 * bump


def source(revs=4, per_rev=8000, speed=True):
    theta = 2 * np.pi * np.arange(revs * per_rev) / per_rev
    x = W * (1 + 1e-3 * shape(theta)) if speed else shape(theta)
    return SensorSignal(
        time=theta / W, x=x, carrier_angle=theta, name="s", unit="rad/s", is_carrier_speed=speed
    )


def settings(**kw):
    o = thesis.planetary_set().orders()
    faults = {m: getattr(o, f"{m}_fault") for m in ("sun", "planet", "ring")}
    return AnalysisSettings(mesh_order=99, n_planets=3, fault_orders=faults, **kw)


def test_tachometer_edges_mark_the_revolutions():
    m = measure(source(speed=False), RigOptions(sample_rate=20e3))
    pulses = dx.tacho_pulses(m.tacho, m.fs, t0=m.t0)
    # The key mark sits half a revolution after the record's carrier angle 0.
    np.testing.assert_allclose(pulses, 2 * np.pi * (np.arange(4) + 0.5) / W, atol=1e-3 / m.fs)


@pytest.mark.parametrize(
    ("fluctuation", "ppr", "tolerance"),
    [(0.0, 1, 5e-3), (0.05, 8, 5e-3), (0.05, 1, 0.5)],  # one pulse per rev cannot follow
)
def test_order_tracking_recovers_the_angle_record(fluctuation, ppr, tolerance):
    opts = RigOptions(
        sample_rate=50e3,
        speed_fluctuation=fluctuation,
        speed_fluctuation_hz=0.7,
        tacho_pulses_per_rev=ppr,
    )
    m = measure(source(speed=False), opts)
    ta = angle_record(m, settings(samples_per_rev=2048))
    theta = 2 * np.pi * np.arange(2048) / 2048
    err = np.max(np.abs(ta - shape(theta)))
    assert err < tolerance
    if tolerance > 0.1:
        assert err > 0.05  # a 5 % fluctuation needs more than one pulse per revolution


def test_speed_fluctuation_shows_in_a_speed_signal():
    m = measure(source(), RigOptions(speed_fluctuation=0.02, speed_fluctuation_hz=1.0))
    t = m.t0 + np.arange(m.x.size) / m.fs
    expected = W + 0.02 * W * np.sin(2 * np.pi * 1.0 * (t - t[0]))
    assert np.max(np.abs(m.x - expected)) < 2e-3 * W


def test_noise_is_seeded_and_scaled():
    clean = measure(source(speed=False))
    a = measure(source(speed=False), RigOptions(noise=0.5, seed=1))
    b = measure(source(speed=False), RigOptions(noise=0.5, seed=1))
    c = measure(source(speed=False), RigOptions(noise=0.5, seed=2))
    np.testing.assert_array_equal(a.x, b.x)
    assert not np.array_equal(a.x, c.x)
    assert np.std(a.x - clean.x) / np.std(clean.x) == pytest.approx(0.5, rel=0.05)


def test_averaging_revolutions_reduces_noise():
    m = measure(source(revs=8, speed=False), RigOptions(noise=1.0, sample_rate=30e3))
    theta = 2 * np.pi * np.arange(2048) / 2048
    err1 = np.std(angle_record(m, settings(samples_per_rev=2048)) - shape(theta))
    err6 = np.std(
        angle_record(m, settings(samples_per_rev=2048, average_revolutions=6)) - shape(theta)
    )
    assert err6 < 0.5 * err1


def test_analysis_outputs_and_levels():
    out = analyze(measure(source()), settings())
    assert set(out) >= {
        "angle_record",
        "residual",
        "envelope",
        "am",
        "pm",
        "spectrum_db",
        "statistics",
        "levels",
        "wigner_ville",
    }
    lv = out["levels"]
    # Mesh order 99 at 1e-3·W amplitude: RMS 27.6e-3/√2 rad/s in dB re 1 rad/s.
    assert lv["mesh"]["1"] == pytest.approx(20 * math.log10(W * 1e-3 / math.sqrt(2)), abs=0.05)
    assert [x["bin_order"] for x in lv["faults"]["planet"]] == [195, 201]
    assert out["statistics"]["raw"]["mean"] == pytest.approx(W, rel=1e-5)
    with pytest.raises(InputError, match="average_revolutions = 9"):
        angle_record(measure(source()), settings(average_revolutions=9))


def test_signal_contract_is_checked():
    with pytest.raises(InputError, match="must increase strictly"):
        SensorSignal(time=np.arange(5.0), x=np.zeros(5), carrier_angle=np.zeros(5), name="bad")
    with pytest.raises(InputError, match="same length"):
        SensorSignal(time=np.arange(5.0), x=np.zeros(4), carrier_angle=np.arange(5.0))
