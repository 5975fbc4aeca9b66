"""The thesis's diagnostics of one measured channel (Ch. 7), as on a test rig: the
tachometer gives the carrier angle, the signal is resampled to equal carrier-angle
steps and (optionally) averaged over whole revolutions, then

* statistics of the raw record (Table 7.1: mean, STD, skewness, kurtosis, crest
  factor about the mean),
* the RMS order spectrum, the mesh-harmonic levels and the levels at the fault
  orders ``m·fm ± n·f_fault`` of the sun, planet and ring (§7.2.1; a fault order
  between bins is read at the nearest bin, which is reported),
* the planet-pass sidebands ``fm ± k·N`` (ring transducers, §7.2.2),
* the residual (mesh harmonics and any extra orders removed; Table 7.2, FM4 = its
  kurtosis),
* narrowband envelope and AM/PM demodulation about the chosen mesh harmonic,
* the pseudo Wigner–Ville distribution of the residual (mean removed; the record is
  treated as periodic).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import diagnostics as dx
from ..errors import InputError
from .signals import Measurement

__all__ = ["AnalysisSettings", "analyze", "angle_record"]


@dataclass(frozen=True)
class AnalysisSettings:
    """What :func:`analyze` computes (the study's ``[diagnostics]`` table plus the
    set's kinematics)."""

    mesh_order: float
    n_planets: int
    orders: dict
    samples_per_rev: int = 4096
    average_revolutions: int = 1
    mesh_harmonic: int = 2
    bandwidth_orders: float = 98.0
    residual_extra_orders: tuple[float, ...] = ()
    fault_sidebands: int = 1
    wigner_ville: bool = True

    @classmethod
    def from_config(cls, diagnostics: dict, ps) -> AnalysisSettings:
        d = dict(diagnostics)
        d["residual_extra_orders"] = tuple(d["residual_extra_orders"])
        o = ps.orders()
        return cls(mesh_order=o.mesh, n_planets=ps.n_planets, orders=o.as_dict(), **d)


def angle_record(m: Measurement, s: AnalysisSettings) -> np.ndarray:
    """One carrier revolution at ``samples_per_rev`` equal angle steps from carrier
    angle 0: the average of the first ``average_revolutions`` complete revolutions the
    tachometer marks, rotated by the known angle of its mark (``tacho_offset_rev``,
    an exact Fourier shift of the periodic record)."""
    pulses = dx.tacho_pulses(m.tacho, m.fs, t0=m.t0)
    a = dx.resample_to_angle(
        m.x,
        m.fs,
        pulses,
        pulses_per_rotation=m.pulses_per_rev,
        samples_per_rotation=s.samples_per_rev,
        method="spline",
        angle_model="cubic",
        t0=m.t0,
    )
    if a.rotations < s.average_revolutions:
        raise InputError(
            f"diagnostics.average_revolutions = {s.average_revolutions}: the {m.name!r} record "
            f"holds only {a.rotations} complete carrier revolution(s) between tachometer pulses"
        )
    ta = a.rotation_matrix()[: s.average_revolutions].mean(axis=0)
    return _rotate(ta, m.tacho_offset_rev)


def _rotate(x: np.ndarray, rev: float) -> np.ndarray:
    """The periodic record x(θ) (θ from the tacho mark) as a function of θ + offset:
    sample j moves to carrier angle offset + j/N."""
    if rev == 0:
        return x
    shift = rev * x.size
    if abs(shift - round(shift)) < 1e-9:
        return np.roll(x, round(shift))
    k = np.fft.rfftfreq(x.size, 1.0 / x.size)
    return np.fft.irfft(np.fft.rfft(x) * np.exp(-2j * np.pi * k * rev), x.size)


def _stats(x) -> dict[str, float]:
    return dx.statistics_table({"x": x}).as_dict()["x"]


def _fault_levels(spectrum_db: np.ndarray, s: AnalysisSettings) -> dict:
    out = {}
    center = s.mesh_harmonic * s.mesh_order
    n = np.arange(1, s.fault_sidebands + 1)
    for member in ("sun", "planet", "ring"):
        f = s.orders[f"{member}_fault"]
        rows = []
        for o in sorted(np.concatenate([center - n * f, center + n * f])):
            b = round(o)
            rows.append({"order": float(o), "bin_order": b, "db": float(spectrum_db[b])})
        out[member] = rows
    return out


def _periodic_wvd(x: np.ndarray, spr: int) -> dx.TimeFrequency:
    """Pseudo-WVD of a one-revolution record, computed on three copies and cut to the
    middle one (the record is periodic: no edge effects from zeros beyond its ends)."""
    hop = max(1, spr // 512)
    tf = dx.wigner_ville(np.tile(x, 3), spr, lag_length=1024, hop=hop, domain="angle")
    keep = (tf.time >= 1.0 - 1e-12) & (tf.time < 2.0 - 1e-12)
    return dx.TimeFrequency(
        tf.time[keep] - 1.0,
        tf.frequency,
        np.asarray(tf.values)[:, keep],
        method=tf.method,
        domain="angle",
        kind=tf.kind,
        meta=dict(tf.meta, periodic=True),
    )


def analyze(m: Measurement, s: AnalysisSettings) -> dict:
    """All outputs of the diagnostics of one channel (see the module docstring)."""
    ta = angle_record(m, s)
    zr = s.mesh_order
    _, spec = dx.order_spectrum(ta, scale="rms", db=True, reference=1.0)
    residual = dx.tsa_residual(ta, [zr, *s.residual_extra_orders], shaft_harmonics=0)
    center = s.mesh_harmonic * zr
    env = dx.envelope(ta, center, s.bandwidth_orders)
    am, pm = dx.demodulate(ta, center, s.bandwidth_orders)
    nyq_harm = int((s.samples_per_rev / 2 - 1) // zr)
    levels = {
        "mesh": {str(h): float(spec[round(h * zr)]) for h in range(1, min(nyq_harm, 4) + 1)},
        "faults": _fault_levels(spec, s),
        "planet_pass_sidebands": {
            k: float(x)
            for k, x in zip(
                ("lower", "mesh", "upper"),
                dx.sideband_levels(ta, zr, s.n_planets, 1)["values"],
                strict=True,
            )
        },
    }
    out = {
        "angle_record": ta,
        "residual": residual,
        "envelope": env,
        "am": am,
        "pm": pm,
        "spectrum_db": spec,
        "statistics": {
            "raw": _stats(ta),
            "residual": _stats(residual),
            "envelope": _stats(env),
            "am": _stats(am),
            "pm": _stats(pm),
        },
        "levels": levels,
    }
    if s.wigner_ville:
        out["wigner_ville"] = _periodic_wvd(residual - residual.mean(), s.samples_per_rev)
    return out
