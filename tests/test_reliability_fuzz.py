"""Fuzzing the public API with hypothesis: every call either returns finite results
or raises an ``oxgear.OxgearError`` with a message; nothing else escapes (no
TypeError/IndexError/ZeroDivisionError, no PanicException, no NaN in a result).

The numbers of examples run are recorded in docs/reliability.md."""

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import oxgear as ox
from oxgear import diagnostics as dx

#: OXGEAR_FUZZ_EXAMPLES raises the count for a deep run (docs/reliability.md).
N_FUZZ = int(os.environ.get("OXGEAR_FUZZ_EXAMPLES", "60"))
FUZZ = settings(max_examples=N_FUZZ, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _finite(*arrays):
    for a in arrays:
        a = np.asarray(a, dtype=float)
        assert np.all(np.isfinite(a)), "non-finite value in a result"


def _expect_clean(call):
    """Runs ``call``; returns its value, or None when it raised an oxgear error
    (whose message must not be empty)."""
    try:
        return call()
    except ox.OxgearError as e:
        assert str(e).strip()
        return None


# ------------------------------------------------------------------ geometry
@FUZZ
@given(
    zs=st.integers(8, 45),
    zp=st.integers(8, 45),
    dz=st.integers(-2, 2),
    n=st.integers(1, 7),
    m=st.sampled_from([2e-3, 5e-3, 10e-3]),
    ha_ring=st.floats(0.6, 1.1),
)
def test_planetary_sets(zs, zp, dz, n, m, ha_ring):
    def build():
        return ox.PlanetarySet(
            ox.Gear(zs, m),
            ox.Gear(zp, m),
            ox.Gear(zs + 2 * zp + dz, m, internal=True, addendum_coef=ha_ring),
            n_planets=n,
        )

    ps = _expect_clean(build)
    if ps is None:
        return
    ph = ps.mesh_phases()
    _finite(ph.sun, ph.ring, ph.ring_sun, list(ps.orders().as_dict().values()))
    assert np.all((ph.sun >= 0) & (ph.sun < 1)) and 0 <= ph.ring_sun < 1


# ------------------------------------------------------------------ analytic stiffness
@FUZZ
@given(
    z1=st.integers(14, 45),
    z2=st.integers(14, 80),
    m=st.floats(2e-3, 12e-3),
    torque=st.floats(-10.0, 2000.0),
    positions=st.integers(-2, 150),
    cycles=st.floats(-0.5, 3.0),
    crack_len=st.one_of(st.none(), st.floats(1e-4, 2e-2)),
    crack_angle=st.floats(5.0, 90.0),
    tooth=st.integers(0, 3),
    on_driver=st.booleans(),
)
def test_analytic_mesh_stiffness(
    z1, z2, m, torque, positions, cycles, crack_len, crack_angle, tooth, on_driver
):
    pair = _expect_clean(lambda: ox.GearPair(ox.Gear(z1, m), ox.Gear(z2, m)))
    if pair is None:
        return
    crack = None if crack_len is None else ox.Crack(crack_len, crack_angle, tooth)
    kw = {"driver_crack": crack} if on_driver else {"driven_crack": crack}

    def run():
        return ox.mesh_stiffness(
            pair, torque=torque, positions=positions, cycles=cycles, method="analytic", **kw
        )

    # Invalid operations, division by zero and overflow must not happen (underflow of
    # absurdly small loads is harmless).
    with np.errstate(invalid="raise", divide="raise", over="raise"):
        res = _expect_clean(run)
    if res is None:
        return
    assert torque > 0 and positions >= 1 and cycles > 0
    _finite(res.angle, res.torsional, res.linear, res.load_sharing, res.transmission_error)
    assert np.all(res.torsional > 0)
    np.testing.assert_allclose(res.load_sharing.sum(axis=1), 1.0, atol=1e-9)


# ------------------------------------------------------------------ diagnostics
signal = st.integers(64, 4096).flatmap(
    lambda n: st.tuples(
        st.just(n), st.integers(0, 2**32 - 1), st.sampled_from([None, "nan", "inf"])
    )
)


def _make_signal(spec):
    n, seed, bad = spec
    rng = np.random.default_rng(seed)
    x = np.sin(2 * np.pi * 17 * np.arange(n) / n) + 0.3 * rng.standard_normal(n)
    if bad:
        x[rng.integers(n)] = np.nan if bad == "nan" else np.inf
    return x


@FUZZ
@given(
    spec=signal,
    orders=st.lists(st.floats(0.5, 3000.0), min_size=0, max_size=4),
    harmonics=st.one_of(st.none(), st.integers(-1, 5)),
    center=st.floats(-5.0, 3000.0),
    bw=st.floats(-1.0, 200.0),
)
def test_angle_domain_diagnostics(spec, orders, harmonics, center, bw):
    x = _make_signal(spec)
    for call in (
        lambda: dx.tsa_residual(x, orders, harmonics),
        lambda: dx.tsa_regular(x, orders, harmonics),
        lambda: dx.tsa_difference(x, orders, harmonics),
        lambda: dx.envelope(x, center, bw),
        lambda: dx.demodulate(x, center, bw),
    ):
        out = _expect_clean(call)
        if out is not None:
            assert spec[2] is None, "a NaN/inf sample must be refused"
            _finite(*(out if isinstance(out, tuple) else (out,)))


@FUZZ
@given(spec=signal, mesh=st.one_of(st.none(), st.floats(0.5, 5000.0)))
def test_condition_metrics(spec, mesh):
    x = _make_signal(spec)
    out = _expect_clean(lambda: dx.gear_condition_metrics(x, mesh_order=mesh))
    if out is not None:
        assert spec[2] is None
        _finite([v for v in out.values() if isinstance(v, (int, float))])


@FUZZ
@given(
    fs=st.floats(-10.0, 5e4),
    rev_time=st.floats(1e-3, 0.5),
    jitter=st.floats(0.0, 2.0),
    n_pulses=st.integers(0, 40),
    ppr=st.integers(-1, 4),
    nrot=st.integers(-1, 3),
    method=st.sampled_from(["linear", "spline", "pchip", "fft", "cubic"]),
    seed=st.integers(0, 2**32 - 1),
)
def test_tsa(fs, rev_time, jitter, n_pulses, ppr, nrot, method, seed):
    rng = np.random.default_rng(seed)
    n = 4000
    x = rng.standard_normal(n)
    pulses = np.cumsum(rev_time * (1 + jitter * (rng.random(n_pulses) - 0.5)))
    out = _expect_clean(
        lambda: dx.tsa(x, fs, pulses, pulses_per_rotation=ppr, num_rotations=nrot, method=method)
    )
    if out is not None:
        ta, t, phase, rpm = out
        _finite(ta, t, phase, rpm)


# ------------------------------------------------------------------ dynamics
@settings(
    max_examples=max(N_FUZZ // 3, 10), deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
@given(
    kb=st.floats(1e5, 1e10),
    tin=st.floats(-50.0, 400.0),
    c=st.floats(-1e-3, 0.05),
    dt=st.floats(-1e-6, 2e-4),
    iterate=st.booleans(),
    scheme=st.sampled_from(["newmark", "hht", "generalized_alpha", "rk4"]),
)
def test_spur_pair_dynamics(kb, tin, c, dt, iterate, scheme):
    pair = ox.thesis.spur_pair_type1()

    def run():
        sp = ox.dynamics.SpurPair(
            pair,
            bearing_stiffness=kb,
            input_torque=tin,
            load_coef=c,
            iterate_center_distance=iterate,
        )
        return sp.simulate(duration=0.004, dt=dt, scheme=scheme)

    out = _expect_clean(run)
    if out is None:
        return
    assert dt > 0
    _finite(
        out.t,
        out.pinion_speed,
        out.center_distance,
        out.pressure_angle_deg,
        out.contact_ratio,
        out.transmission_error,
    )


@FUZZ
@given(
    masses=st.lists(st.floats(-1.0, 50.0), min_size=4, max_size=4),
    kb=st.floats(-1e6, 1e10),
    km=st.floats(-1e6, 1e10),
    n=st.integers(1, 6),
    speed=st.floats(0.0, 500.0),
)
def test_lumped_planetary_modes(masses, kb, km, n, speed):
    c = math.cos(math.radians(20))
    assume(n <= 6)

    def run():
        m = ox.dynamics.LumpedPlanetary(
            n_planets=n,
            mass=dict(zip(("sun", "ring", "carrier", "planet"), masses, strict=True)),
            inertia_over_r2=dict(sun=0.39, ring=3.0, carrier=6.29, planet=0.61),
            base_radius=dict(sun=0.1 * c, ring=0.26 * c, carrier=0.18, planet=0.08 * c),
            bearing_stiffness=dict(sun=kb, ring=kb, carrier=kb, planet=kb),
            torsional_stiffness=dict(sun=0.0, ring=1e9, carrier=1e9),
            mesh_stiffness=dict(sun=km, ring=km),
            pressure_angle_deg=dict(sun=20.0, ring=20.0),
        )
        return m.modes(carrier_speed=speed)

    out = _expect_clean(run)
    if out is not None:
        _finite(out.frequencies_hz, out.shapes)
        assert np.all(out.frequencies_hz >= 0)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -1.0, 0.0])
def test_non_finite_and_non_positive_scalars_are_refused_everywhere(bad):
    pair = ox.thesis.sun_planet_pair()
    calls = [
        lambda: ox.Gear(21, bad),
        lambda: ox.GearPair(pair.driver, pair.driven, center_distance=bad),
        lambda: ox.mesh_stiffness(pair, torque=bad, method="analytic"),
        lambda: ox.thesis.planetary_set().frequencies(bad),
        lambda: ox.dynamics.SpurPair(ox.thesis.spur_pair_type1(), bearing_stiffness=bad),
        lambda: ox.Crack(length=bad),
    ]
    for call in calls:
        with pytest.raises(ox.OxgearError):
            call()
