"""Boundary hardening of oxgear.diagnostics: large requests refused up front, no NaN
or inf returned for extreme but valid inputs, and an oxgear error naming the
parameter (never a raw numpy / scipy exception) for bad ones."""

import contextlib
import tracemalloc
import types

import numpy as np
import pytest

from oxgear import InputError, OxgearError, ResourceError
from oxgear import diagnostics as dx
from oxgear.diagnostics.spectra import DB_FLOOR

TH = 2 * np.pi * np.arange(1024) / 1024
RNG = np.random.default_rng(7)
TA = np.sin(23 * TH) + 0.2 * np.sin(46 * TH) + 0.3 * np.sin(24 * TH) + 0.05 * RNG.normal(size=1024)
FS = 512.0
X_T = np.sin(2 * np.pi * 5 * np.arange(4 * 512 + 1) / FS) + 0.1 * RNG.normal(size=4 * 512 + 1)
PULSES = np.arange(5.0)
TEETH = dx.PlanetaryTeeth.equally_spaced(19, 32, 83, 3)
ORDERS = types.SimpleNamespace(
    mesh=83.0, carrier=1.0, sun_fault=14.1, planet_fault=5.2, ring_fault=3
)
SPEED = np.full(1001, 2 * np.pi * 10.0)


#: What a refusal may allocate (NumPy reports its buffers to tracemalloc): the inputs
#: here are a few tens of KiB, a refused request gigabytes.
_REFUSAL_BYTES = 4 << 20


@contextlib.contextmanager
def _peak_memory():
    """Yields a function giving the peak traced allocation (bytes) of the block: a
    refusal "before any allocation" is bounded by memory, not by seconds."""
    tracemalloc.start()
    peak = [0]
    try:
        yield lambda: peak[0]
    finally:
        peak[0] = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()


def _refused(cls, name, fn, *args, **kwargs):
    """Calls fn and checks it raises cls naming the parameter ``name``."""
    with pytest.raises(cls) as info:
        fn(*args, **kwargs)
    assert name in str(info.value), str(info.value)
    return str(info.value)


# --- large requests: refused on an estimate, before any allocation ------------------


def test_tsa_refuses_a_huge_samples_per_rotation_on_its_memory_estimate():
    with _peak_memory() as peak:
        msg = _refused(
            ResourceError,
            "samples_per_rotation",
            dx.tsa,
            X_T,
            FS,
            PULSES,
            samples_per_rotation=10**9,
        )
    assert "max_memory" in msg and peak() < _REFUSAL_BYTES
    _refused(ResourceError, "max_memory", dx.tsa, X_T, FS, PULSES, max_memory=1e3)
    assert dx.tsa(X_T, FS, PULSES, max_memory=1e8).ta.size == 512


def test_tsa_fft_method_is_estimated_for_one_segment_at_a_time():
    # 4 segments of 512 samples: the "fft" method never holds more than one.
    ta = dx.tsa(X_T, FS, PULSES, method="fft", max_memory=512 * 80 + 1).ta
    assert np.all(np.isfinite(ta))
    with pytest.raises(ResourceError):
        dx.tsa(X_T, FS, PULSES, method="linear", max_memory=512 * 80 + 1)


def test_resample_to_angle_refuses_a_huge_samples_per_rotation():
    _refused(
        ResourceError,
        "samples_per_rotation",
        dx.resample_to_angle,
        X_T,
        FS,
        PULSES,
        samples_per_rotation=10**8,
    )


def test_speed_pulses_refuses_a_huge_pulse_count_before_allocating_it():
    _refused(ResourceError, "pulses_per_rotation", dx.speed_pulses, SPEED, 1000.0, 10**9)
    assert dx.speed_pulses(SPEED, 1000.0, 4, max_memory=1e6).size == 41


def test_a_scalar_pulse_period_too_small_to_count_is_refused():
    _refused(OxgearError, "pulse_times", dx.tsa, X_T, FS, 5e-324)
    _refused(ResourceError, "pulse_times", dx.tsa, X_T, FS, 1e-300)


def test_sideband_levels_refuses_a_count_that_cannot_fit_before_allocating():
    x = np.cos(99 * np.arange(4096) * 2 * np.pi / 4096)
    with _peak_memory() as peak:
        # No memory makes 2**32 sidebands 3 orders apart fit in (0, 2048]: an input error.
        _refused(InputError, "num_sidebands", dx.sideband_levels, x, 99, 3, 2**32)
        # With a spacing small enough to pass the range check, the estimate refuses it.
        _refused(ResourceError, "sideband_levels", dx.sideband_levels, x, 99, 1e-12, 2**32)
    assert peak() < _REFUSAL_BYTES


def test_stft_is_estimated_before_its_window_and_transform_are_built():
    x = RNG.normal(size=2**16)
    with _peak_memory() as peak:
        msg = _refused(ResourceError, "max_memory", dx.stft, x, 1.0, nperseg=2**16, hop=1)
    # Neither the window nor the transform was built: a 2**16-point window alone is
    # 512 KiB, the transform terabytes.
    assert "stft needs about" in msg and peak() < 256 * 1024


def test_fault_orders_refuses_a_huge_sideband_grid():
    _refused(
        ResourceError,
        "num_sidebands",
        dx.fault_orders,
        ORDERS,
        "sun",
        num_sidebands=10**6,
        carrier_sidebands=10**6,
    )


def test_wide_bandwidths_are_handled_in_the_bins_of_the_record():
    d = dx.tsa_residual(TA, [23], bandwidth_orders=1e300)
    assert np.allclose(d, 0.0)  # every bin removed, none allocated beyond the record


# --- NaN / inf: scale-invariant metrics, scaled sums ---------------------------------

SCALE_INVARIANT = ["kurtosis", "skewness", "na4", "fm4", "m6a", "m8a", "crest_factor"]


@pytest.mark.parametrize("name", SCALE_INVARIANT)
@pytest.mark.parametrize("scale", [1e300, 1e-300, 5e-310])
def test_scale_invariant_metrics_do_not_depend_on_the_scale(name, scale):
    fn = getattr(dx, name)
    assert fn(scale * TA) == pytest.approx(fn(TA), rel=1e-12)


def test_scale_invariant_spectral_metrics_do_not_overflow():
    for fn in (dx.fm0, dx.sideband_level_factor):
        assert fn(1e307 * TA, 23) == pytest.approx(fn(TA, 23), rel=1e-12)


@pytest.mark.parametrize("scale", [1e300, 1e-300])
def test_rms_and_std_scale_with_the_signal(scale):
    assert dx.rms(scale * TA) == pytest.approx(scale * dx.rms(TA), rel=1e-15)
    assert dx.std(scale * TA) == pytest.approx(scale * dx.std(TA), rel=1e-15)
    d, y = dx.tsa_difference(TA, [23]), dx.tsa_regular(TA, [23])
    assert dx.energy_ratio(scale * d, scale * y) == pytest.approx(dx.energy_ratio(d, y), rel=1e-14)


def test_results_beyond_the_float_range_are_refused_not_inf():
    _refused(InputError, "x", dx.std, np.array([1.7e308, -1.7e308, 1.7e308]))
    d, y = dx.tsa_difference(TA, [23]), dx.tsa_regular(TA, [23])
    _refused(InputError, "difference", dx.energy_ratio, 1e300 * d, 1e-300 * y)
    _refused(InputError, "ta", dx.order_spectrum, 1e300 * TA, scale="power")


def test_na4_state_of_huge_records_is_finite_and_scale_invariant():
    a, b = dx.NA4State(), dx.NA4State()
    for k in (1.0, 2.0):
        ra, rb = a.update(k * TA), b.update(1e150 * k * TA)  # 4th moments ~1e600
    assert rb["na4"] == pytest.approx(ra["na4"], rel=1e-12)
    # A variance beyond the float range is refused, and the state left as it was.
    _refused(InputError, "residual", b.update, 1e300 * TA)
    assert b.records == 2


def test_tacho_pulses_refuses_a_subnormal_sampling_rate():
    square = (np.sin(2 * np.pi * 5 * np.arange(2000) / 1000 - 0.1) > 0).astype(float)
    _refused(InputError, "fs", dx.tacho_pulses, square, 5e-324)
    # Its crossings do not depend on the waveform's scale.
    assert np.allclose(dx.tacho_pulses(1e305 * square, 1000.0), dx.tacho_pulses(square, 1000.0))


def test_speed_pulses_validates_t0_and_the_angle_range():
    _refused(InputError, "t0", dx.speed_pulses, SPEED, 1000.0, t0=np.nan)
    _refused(InputError, "t0", dx.speed_pulses, SPEED, 1000.0, t0=1e300)
    _refused(InputError, "speed", dx.speed_pulses, np.full(1001, 1.7e308), 1e-300)


def test_t0_too_far_from_zero_to_resolve_the_samples_is_refused():
    _refused(InputError, "t0", dx.tsa, X_T, FS, PULSES, t0=1e300)
    _refused(InputError, "t0", dx.resample_to_angle, X_T, FS, 1.0, t0=-1e20)


def test_order_spectrum_in_db_floors_empty_bins_at_a_finite_documented_level():
    # A tone at order 10 built from its spectrum: every other bin is exactly zero.
    x = np.fft.irfft(np.where(np.arange(513) == 10, 512.0, 0.0), 1024)
    for scale in ("amplitude", "rms", "power"):
        _, db = dx.order_spectrum(x, scale=scale, db=True)
        assert np.all(np.isfinite(db))
        assert db[3] == pytest.approx(20 * np.log10(DB_FLOOR))  # an empty bin
        assert db.min() == pytest.approx(20 * np.log10(DB_FLOOR))
    _, amp_db = dx.order_spectrum(x, scale="amplitude", db=True)
    assert amp_db[10] == pytest.approx(0.0, abs=1e-12)  # a non-empty bin unchanged
    _, zero_db = dx.order_spectrum(np.zeros(64), db=True, reference=1e300)
    assert np.all(zero_db == pytest.approx(20 * np.log10(DB_FLOOR) - 20 * 300))


def test_order_spectrum_in_db_of_extreme_records_is_finite():
    for scale in (1e300, 1e-300):
        for kind in ("amplitude", "power"):
            _, db = dx.order_spectrum(scale * TA, scale=kind, db=True)
            _, ref = dx.order_spectrum(TA, scale=kind, db=True)
            shift = 20 * np.log10(scale)  # power: 10·log10 of the scale squared
            assert np.all(np.isfinite(db))
            assert db[23] == pytest.approx(ref[23] + shift, rel=1e-12)


def test_time_frequency_maps_of_huge_signals_are_finite_or_refused():
    x = RNG.normal(size=256)
    tf, tf_big = dx.stft(x, 1.0, nperseg=32), dx.stft(1e300 * x, 1.0, nperseg=32)
    assert np.allclose(tf_big.values, 1e300 * tf.values, rtol=1e-12)
    cwt = dx.cwt(1e30 * x, 1.0, [0.1, 0.2])  # float32 values: up to 3.4e38
    assert np.all(np.isfinite(cwt.values))
    # A Wigner-Ville distribution reads A²: beyond the float32 result, refused.
    _refused(InputError, "x", dx.wigner_ville, 1e30 * x, 1.0, lag_length=16)


def test_sideband_ratio_of_an_empty_lower_sideband_is_refused_not_inf():
    x = np.zeros(4096)  # every bin exactly empty
    _refused(InputError, "ta", dx.sideband_levels, x, 99, 3, 1, db=False)
    s = dx.sideband_levels(x, 99, 3, 1)
    assert np.all(np.isfinite(s["asymmetry"]))


# --- raw exceptions: choices, windows, hops, huge integers --------------------------

CHOICES = [
    (dx.tsa, (X_T, FS, PULSES), "method"),
    (dx.tsa, (X_T, FS, PULSES), "angle_model"),
    (dx.resample_to_angle, (X_T, FS, PULSES), "method"),
    (dx.stft, (X_T, FS), "domain"),
    (dx.cwt, (X_T, FS, [10.0]), "domain"),
    (dx.wigner_ville, (X_T[:256], FS), "domain"),
    (dx.order_spectrum, (TA,), "scale"),
    (dx.level_at, (TA, 23), "scale"),
    (dx.demodulate, (TA, 23, 10), "detrend"),
    (dx.planet_separation, (np.zeros(33 * 83 * 2), 2, TEETH), "window"),
    (dx.fault_orders, (ORDERS,), "member"),
]


@pytest.mark.parametrize(("fn", "args", "name"), CHOICES)
@pytest.mark.parametrize("value", [np.array(["hann", "x"]), np.zeros(3), None, 3])
def test_a_non_string_choice_is_an_input_error_naming_it(fn, args, name, value):
    _refused(InputError, name, fn, *args, **{name: value})


def test_fault_orders_member_positional_array():
    _refused(InputError, "member", dx.fault_orders, ORDERS, np.array(["sun", "ring"]))


@pytest.mark.parametrize(
    ("fn", "args", "name", "window"),
    [
        (dx.stft, (X_T, FS), "window", "foo"),
        (dx.stft, (X_T, FS), "window", ("tukey", np.nan)),
        (dx.stft, (X_T, FS), "window", np.hanning(256)),
        (dx.stft, (X_T, FS), "window", np.nan),
        (dx.wigner_ville, (X_T[:256], FS), "lag_window", "kaiser"),
        (dx.wigner_ville, (X_T[:256], FS), "lag_window", ("kaiser", 1e300)),
        (dx.wigner_ville, (X_T[:256], FS), "lag_window", None),
    ],
)
def test_a_window_scipy_refuses_is_an_input_error_naming_it(fn, args, name, window):
    _refused(InputError, name, fn, *args, **{name: window})


@pytest.mark.parametrize("fn", [dx.stft, dx.cwt, dx.wigner_ville])
@pytest.mark.parametrize("hop", [10**30, 2**63])
def test_a_huge_hop_is_an_input_error_naming_it(fn, hop):
    args = (X_T[:256], FS, [10.0]) if fn is dx.cwt else (X_T[:256], FS)
    kwargs = {"lag_length": 16} if fn is dx.wigner_ville else {}
    _refused(InputError, "hop", fn, *args, hop=hop, **kwargs)


HUGE_INT_SLOTS = [
    (dx.order_spectrum, (TA,), "revolutions"),
    (dx.level_at, (TA, 23), "revolutions"),
    (dx.envelope, (TA, 23, 10), "revolutions"),
    (dx.tsa_regular, (TA, [23]), "num_harmonics"),
    (dx.tsa_residual, (TA, [23]), "shaft_harmonics"),
    (dx.tsa_difference, (TA, [23]), "num_sidebands"),
    (dx.fm0, (TA, 23), "num_harmonics"),
    (dx.sideband_levels, (TA, 23, 1), "num_sidebands"),
    (dx.tsa, (X_T, FS, PULSES), "pulses_per_rotation"),
    (dx.tsa, (X_T, FS, PULSES), "num_rotations"),
    (dx.tsa, (X_T, FS, PULSES), "resample_factor"),
    (dx.tsa, (X_T, FS, PULSES), "samples_per_rotation"),
    (dx.resample_to_angle, (X_T, FS, PULSES), "pulses_per_rotation"),
    (dx.speed_pulses, (SPEED, 1000.0), "pulses_per_rotation"),
    (dx.stft, (X_T, FS), "nperseg"),
    (dx.wigner_ville, (X_T[:256], FS), "lag_length"),
    (dx.wigner_ville, (X_T[:256], FS), "time_smoothing"),
    (dx.fault_orders, (ORDERS, "sun"), "num_sidebands"),
    (dx.fault_orders, (ORDERS, "sun"), "carrier_sidebands"),
    (
        lambda samples_per_tooth: dx.planet_separation(np.zeros(332), samples_per_tooth, TEETH),
        (),
        "samples_per_tooth",
    ),
    (dx.PlanetaryTeeth.equally_spaced, (19, 32, 83), "n_planets"),
    (dx.NA4State, (), "min_baseline"),
]


@pytest.mark.parametrize(("fn", "args", "name"), HUGE_INT_SLOTS)
@pytest.mark.parametrize("value", [2**63, 2**70])
def test_a_huge_integer_is_an_input_error_naming_it(fn, args, name, value):
    _refused(InputError, name, fn, *args, **{name: value})


def test_cwt_refuses_empty_or_2d_frequencies_with_its_message():
    for f in ([], np.ones((2, 2))):
        _refused(InputError, "frequencies", dx.cwt, X_T, FS, f)


def test_objects_of_the_wrong_kind_are_input_errors_naming_them():
    _refused(InputError, "teeth", dx.planet_separation, np.zeros(332), 2, None)
    _refused(InputError, "orders", dx.fault_orders, "x", "sun")
    _refused(InputError, "mesh_harmonics", dx.fault_orders, ORDERS, "sun", mesh_harmonics="x")
    _refused(InputError, "na4_state", dx.gear_condition_metrics, TA, na4_state="x")
    _refused(InputError, "planet_angles_deg", dx.PlanetaryTeeth, 19, 32, 83, "x")
    _refused(InputError, "planet_angles_deg", dx.PlanetaryTeeth, 19, 32, 83, [np.nan])
    _refused(InputError, "signals", dx.statistics_table, np.ones(4))
    _refused(InputError, "rows", dx.statistics_table, {"a": TA}, rows=np.ones(2))
    _refused(InputError, "rows", dx.statistics_table, {"a": TA}, rows=[np.ones(2)])
    _refused(
        InputError,
        "ring_tooth_positions",
        dx.virtual_transducer_average,
        np.zeros((2, 166)),
        [np.ones(2), np.ones(3)],
        2,
        TEETH,
    )
    _refused(InputError, "tf", dx.plot_time_frequency, "x")
    _refused(InputError, "ax", dx.plot_angle_record, TA, ax="x")


def test_flags_are_booleans():
    _refused(InputError, "db", dx.order_spectrum, TA, db="x")
    _refused(
        InputError, "analytic", dx.wigner_ville, X_T[:256], FS, lag_length=16, analytic=np.ones(2)
    )
    _refused(InputError, "remove_mean", dx.crest_factor, TA, remove_mean=None)
    assert dx.order_spectrum(TA, db=np.True_)[1].size == 513


def test_a_window_wider_than_the_record_is_refused_before_it_is_allocated():
    _refused(
        InputError,
        "window_teeth",
        dx.planet_separation,
        np.zeros(332),
        2,
        dx.PlanetaryTeeth.equally_spaced(19, 32, 83, 3),
        window_teeth=1e300,
    )


def test_errors_are_oxgear_errors():
    assert issubclass(InputError, OxgearError) and issubclass(ResourceError, OxgearError)


# --- found by a sweep of every public function with extreme arguments ---------------


def test_fault_orders_of_a_huge_harmonic_are_finite():
    assert np.all(np.isfinite(dx.fault_orders(ORDERS, "sun", mesh_harmonics=1e300)))


def test_condition_metrics_name_the_argument_at_fault():
    _refused(
        InputError,
        "envelope",
        dx.gear_condition_metrics,
        TA,
        envelope=np.ones((2, 2)),
        nb4_state=dx.NA4State(),
    )
    _refused(
        InputError,
        "sideband_spacing",
        dx.gear_condition_metrics,
        TA,
        mesh_order=23,
        sideband_spacing=1e300,
    )


def test_plots_name_the_argument_at_fault():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    try:
        _refused(InputError, "label", dx.plot_angle_record, TA, label=[np.ones(3)])
        _refused(InputError, "am", dx.plot_demodulation, np.nan, TA)
        _refused(InputError, "max_order", dx.plot_order_spectrum, TA, max_order="x")
    finally:
        plt.close("all")


@pytest.mark.filterwarnings("ignore::oxgear.diagnostics.DiagnosticsWarning")
def test_a_sampling_rate_that_leaves_no_pulse_inside_the_signal_is_named():
    _refused(InputError, "fs", dx.tsa, X_T, 1e300, PULSES)


def test_pulses_closer_than_a_sample_are_refused_not_an_infinite_speed():
    _refused(InputError, "pulse_times", dx.tsa, X_T, FS, PULSES * 5e-324, samples_per_rotation=128)


def test_sideband_levels_names_the_centre_and_spacing_when_they_leave_the_record():
    msg = _refused(InputError, "center_order", dx.sideband_levels, TA, 1e300, 1)
    assert "spacing" in msg and "num_sidebands" in msg


def test_statistics_table_default_rows_for_an_empty_list():
    assert dx.statistics_table({"a": TA}, rows=[]).rows == tuple(dx.STATISTICS)
    assert dx.statistics_table({"a": 1e300 * TA})["mean", "a"] == pytest.approx(
        1e300 * np.mean(TA), rel=1e-12
    )
