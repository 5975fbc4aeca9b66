"""The thesis's diagnostics of one measured channel (Ch. 4 §4.5, Ch. 7), as on a test
rig: the tachometer gives the angle of the record's reference shaft (the carrier; a
spur pair's pinion), the signal is resampled to equal angle steps and (optionally)
averaged over whole revolutions (TSA), then

* statistics of the raw record (Tables 4.4/7.1: mean, STD, skewness, kurtosis,
  crest factor about the mean),
* the RMS order spectrum, the mesh-harmonic levels and the levels at the fault
  orders ``m·fm ± n·f_fault`` of every member that may be cracked (§7.2.1; a fault
  order between bins is read at the nearest bin, which is reported), and at any
  watched orders (the pin orders of §7.3),
* the planet-pass sidebands ``fm ± k·N`` (ring transducers, §7.2.2),
* the residual (mesh harmonics and any extra orders removed; Table 7.2, FM4 = its
  kurtosis),
* narrowband envelope and AM/PM demodulation about the chosen mesh harmonic (Table
  4.5: their kurtosis) and where the envelope and the residual peak,
* the pseudo Wigner–Ville distribution of the residual (mean removed; the record is
  treated as periodic).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import diagnostics as dx
from ..errors import InputError
from .signals import Measurement

__all__ = ["AnalysisSettings", "analyze", "analyze_record", "angle_record"]


@dataclass(frozen=True)
class AnalysisSettings:
    """What :func:`analyze` computes, in orders of the record's reference shaft: the
    mesh order, the fault order of each member that may be cracked (``fault_orders``,
    member → order), the planets whose passes make sidebands ``fm ± k·N``
    (``n_planets``; 0: none) and further orders whose levels are reported
    (``watch_orders``, e.g. the pin orders 11, 33, 55)."""

    mesh_order: float
    fault_orders: dict
    n_planets: int = 0
    samples_per_rev: int = 4096
    average_revolutions: int = 1
    mesh_harmonic: int = 2
    bandwidth_orders: float = 98.0
    residual_extra_orders: tuple[float, ...] = ()
    fault_sidebands: int = 1
    wigner_ville: bool = True
    watch_orders: tuple[float, ...] = ()

    @classmethod
    def from_config(
        cls, diagnostics: dict, ps, extra_orders=(), watch_orders=()
    ) -> AnalysisSettings:
        """The planetary signals (carrier orders): the study's ``[diagnostics]`` table
        and the set's kinematics; ``extra_orders`` are also removed from the
        residual."""
        d = dict(diagnostics)
        d["residual_extra_orders"] = tuple(d["residual_extra_orders"]) + tuple(extra_orders)
        d.pop("pins_residual_extra_orders", None)
        o = ps.orders()
        faults = {m: getattr(o, f"{m}_fault") for m in ("sun", "planet", "ring")}
        return cls(
            mesh_order=o.mesh,
            fault_orders=faults,
            n_planets=ps.n_planets,
            watch_orders=tuple(watch_orders),
            **d,
        )

    @classmethod
    def for_spur(
        cls, diagnostics: dict, pinion_teeth: int, fault_sidebands: int
    ) -> AnalysisSettings:
        """The spur-pair signals (pinion orders, thesis §4.5): the study's
        ``[spur_pair.diagnostics]`` table; a cracked pinion tooth meshes once per
        revolution (fault order 1)."""
        d = {k: v for k, v in diagnostics.items() if k != "sample_rate"}
        return cls(
            mesh_order=float(pinion_teeth),
            fault_orders={"pinion": 1.0},
            fault_sidebands=fault_sidebands,
            **d,
        )

    def to_params(self) -> dict:
        """JSON form (a unit's params); :meth:`from_params` reads it back."""
        d = dict(self.__dict__)
        for k in ("residual_extra_orders", "watch_orders"):
            d[k] = list(d[k])
        return d

    @classmethod
    def from_params(cls, d: dict) -> AnalysisSettings:
        d = dict(d)
        for k in ("residual_extra_orders", "watch_orders"):
            d[k] = tuple(d[k])
        return cls(**d)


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
    for member, f in s.fault_orders.items():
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


def _peak_angles(x: np.ndarray, count: int = 3, spacing_deg: float = 20.0) -> list[float]:
    """Angles (deg) of the ``count`` largest values of a periodic record at least
    ``spacing_deg`` apart: where a disturbance shows."""
    order = np.argsort(x)[::-1]
    n = x.size
    picked: list[int] = []
    gap = spacing_deg / 360.0 * n
    for i in order:
        if all(min(abs(i - j), n - abs(i - j)) >= gap for j in picked):
            picked.append(int(i))
            if len(picked) == count:
                break
    return [360.0 * i / n for i in picked]


def analyze(m: Measurement, s: AnalysisSettings) -> dict:
    """All outputs of the diagnostics of one channel (see the module docstring)."""
    return analyze_record(angle_record(m, s), s)


def analyze_record(ta: np.ndarray, s: AnalysisSettings) -> dict:
    """The diagnostics of one revolution of a signal at equal angle steps of its
    reference shaft (``s.samples_per_rev`` samples, or any length: orders are per
    record)."""
    zr = s.mesh_order
    spr = ta.size
    _, spec = dx.order_spectrum(ta, scale="rms", db=True, reference=1.0)
    residual = dx.tsa_residual(ta, [zr, *s.residual_extra_orders], shaft_harmonics=0)
    center = s.mesh_harmonic * zr
    env = dx.envelope(ta, center, s.bandwidth_orders)
    am, pm = dx.demodulate(ta, center, s.bandwidth_orders)
    nyq_harm = int((spr / 2 - 1) // zr)
    levels = {
        "mesh": {str(h): float(spec[round(h * zr)]) for h in range(1, min(nyq_harm, 4) + 1)},
        "faults": _fault_levels(spec, s),
        "watch": {f"{o:g}": float(spec[round(o)]) for o in s.watch_orders if round(o) < spec.size},
    }
    if s.n_planets:
        levels["planet_pass_sidebands"] = {
            k: float(x)
            for k, x in zip(
                ("lower", "mesh", "upper"),
                dx.sideband_levels(ta, zr, s.n_planets, 1)["values"],
                strict=True,
            )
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
        "peaks_deg": {
            "residual": _peak_angles(np.abs(residual - residual.mean())),
            "envelope": _peak_angles(env),
        },
    }
    if s.wigner_ville:
        out["wigner_ville"] = _periodic_wvd(residual - residual.mean(), spr)
    return out
