"""End to end (issues 8 + 9): the planetary model's ring–planet forces moving on the
flexible ring, read by a fixed transducer. Thesis set and defaults
(``PlanetaryModel.from_set``: analytic mesh curves, 100 N·m, steady start at 27.6
rad/s), 0.7 s at dt = 1e-5 s (three carrier revolutions; spectra of the last two)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from oxgear import diagnostics as dx
from oxgear import thesis
from oxgear.dynamics import (
    Foundation,
    Pins,
    PlanetaryModel,
    RingLoads,
    RingModel,
    RingSensor,
    pin_modulation,
)

PER_REV = 16_000


def planetary(**kw):
    with warnings.catch_warnings():
        # The analytic curves extrapolate the Sainsot fillet fit for the ring (a
        # documented warning of issue 6), irrelevant here.
        warnings.simplefilter("ignore", UserWarning)
        pm = PlanetaryModel.from_set(thesis.planetary_set(), **kw)
    return pm.simulate(duration=0.7, dt=1e-5)


@pytest.fixture(scope="module")
def healthy():
    return planetary()


def spectrum(ring: RingModel, loads: RingLoads, tooth: int):
    out = ring.simulate(loads, [RingSensor(tooth * 360 / 99, "radial_displacement")])
    ad = out.to_angle_domain(skip_revolutions=1, samples_per_revolution=PER_REV)
    _, amp = dx.order_spectrum(ad.values[:, 0], ad.revolutions, scale="amplitude")
    return lambda o: float(amp[round(o * ad.revolutions)])


def asymmetry(a):
    return (a(102) - a(96)) / (a(102) + a(96))


def test_ring_loads_come_straight_from_the_planetary_response(healthy):
    loads = RingLoads.from_planetary(healthy)
    np.testing.assert_array_equal(loads.force, healthy.ring_mesh_force)
    np.testing.assert_array_equal(loads.positions, healthy.planet_position)
    assert loads.pressure_angle_deg == pytest.approx(healthy.pressure_angle_deg["ring"])
    assert loads.dt == pytest.approx(1e-5)
    # The thesis's 100 N·m over three planets: ≈ 338 N on each ring-planet mesh.
    assert healthy.ring_mesh_force.mean() == pytest.approx(100.0 / (3 * 0.0987), rel=0.02)
    # The sun-centre probe of thesis §7.4.1 is the planetary response's sun
    # translation in the fixed frame.
    sun = healthy.fixed_frame("sun")
    assert sun["x"].shape == healthy.t.shape and np.all(np.isfinite(sun["x"]))


def test_transducer_sees_the_mesh_order_with_sidebands_three_apart(healthy):
    loads = RingLoads.from_planetary(healthy)
    uniform = spectrum(RingModel(thesis.ring(), support=Foundation(1e9, 5e8)), loads, 0)
    thin = thesis.ring(rim_outer_radius=0.533)
    pinned = [spectrum(RingModel(thin, support=Pins(11, 1e9)), loads, k) for k in (0, 4)]
    for a in [uniform, *pinned]:
        mesh = a(99)
        assert min(a(96), a(102)) > 0.5 * mesh
        # Three identical, equally spaced planets: near the mesh order only multiples
        # of 3 (the rest is leakage of the lumped model's slowly decaying start).
        assert max(a(o) for o in (97, 98, 100, 101)) < 0.05 * min(a(96), a(102))
    # Nearly symmetric on the uniform support, less so on pins (thesis §7.2.2, §7.3.2).
    assert abs(asymmetry(uniform)) < 0.03
    assert min(abs(asymmetry(a)) for a in pinned) > 1.5 * abs(asymmetry(uniform))


def test_a_pin_modulation_that_follows_each_planet_gives_no_order_11(healthy):
    # PlanetaryModel's ring_modulation reads each planet's stiffness factor at its own
    # position on the ring: the drive line stays 120°-symmetric, so the ring
    # transducer sees no order 11 (the thesis's order 11 needs its in-phase phasing,
    # tests/test_ring_spectra.py), while 33 = 3 × 11 is strong.
    modulated = planetary(ring_modulation=pin_modulation(11, depth=0.2))
    assert np.ptp(modulated.ring_mesh_stiffness[:, 0]) > np.ptp(healthy.ring_mesh_stiffness[:, 0])
    ring = RingModel(thesis.ring(rim_outer_radius=0.533), support=Pins(11, 1e9))
    a = spectrum(ring, RingLoads.from_planetary(modulated), 4)
    assert a(11) < 3e-3 * a(99) and a(55) < 3e-3 * a(99)
    assert a(33) > 0.1 * a(99)
    assert math.isfinite(asymmetry(a))
