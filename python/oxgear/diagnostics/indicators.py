"""Gear condition indicators (definitions as in Lebold et al. 2000 and
``../shared/reference/diagnostics.md``; every one documented with its source).

Moments are population moments about the mean (MATLAB's ``kurtosis`` and
``skewness`` defaults), so a Gaussian reads kurtosis 3 (not the excess 0). ``std``
follows MATLAB's ``std`` (N − 1). Analytic values: a sinusoid has kurtosis 1.5,
M6A 2.5, M8A 4.375 and crest factor √2; Gaussian noise 3, 15 and 105.
"""

from __future__ import annotations

import numpy as np

from .. import _validate as v
from ..errors import InputError
from . import _checks as c
from . import _orderbins as ob
from .spectra import amplitude_spectrum


def _sig(x, name="x") -> np.ndarray:
    return c.signal(name, x)


def _deviation(a: np.ndarray) -> tuple[np.ndarray, int]:
    """``(u, e)``: the deviation from the mean ``a − ā = u·2**e``, max|u| in [0.5, 1).

    The signal is scaled to max 1 before its mean is removed (so neither the mean nor
    the deviation can overflow), then the deviation is scaled again (so its squares
    and higher powers neither overflow nor underflow). Both scalings are by powers of
    two: exact."""
    y, e1 = c.unit(a)
    d, e2 = c.unit(y - y.mean())
    return d, e1 + e2


def _normalised_moment(x, k: int, name="x") -> float:
    """m_k / m_2^(k/2) = N^(k/2 − 1) Σ(x − x̄)^k / [Σ(x − x̄)²]^(k/2).

    Scale invariant, so computed on the deviation scaled to max 1 (exact)."""
    d, _ = _deviation(_sig(x, name))
    m2 = np.mean(d * d)
    if m2 == 0:
        raise InputError(f"{name}: is constant, its normalised moments are undefined")
    return float(np.mean(d**k) / m2 ** (k / 2))


def _spread(a: np.ndarray, ddof: int, name: str) -> float:
    """Standard deviation √(Σ(a − ā)² / (N − ddof)), computed scaled (no overflow)."""
    d, e = _deviation(a)
    return c.rescale(name, "standard deviation", np.sqrt(np.sum(d * d) / (a.size - ddof)), e)


def rms(x) -> float:
    """√(mean x²), the mean included."""
    u, e = c.unit(_sig(x))
    return c.rescale("x", "RMS", np.sqrt(np.mean(u * u)), e)


def std(x) -> float:
    """Standard deviation with N − 1 (MATLAB ``std``)."""
    return _spread(_sig(x), 1, "x")


def skewness(x) -> float:
    """m3 / m2^1.5 (population moments)."""
    return _normalised_moment(x, 3)


def kurtosis(x) -> float:
    """N Σ(x − x̄)⁴ / [Σ(x − x̄)²]²: 3 for Gaussian noise, 1.5 for a sinusoid."""
    return _normalised_moment(x, 4)


def crest_factor(x, *, remove_mean: bool = False) -> float:
    """max|x| / RMS(x) (MATLAB ``peak2rms``); with ``remove_mean``, of x − x̄ (what
    the thesis's Tables 4.4 and 7.1 report for signals with a large mean)."""
    remove_mean = c.flag("remove_mean", remove_mean)
    # Scale invariant: computed on the signal (or its deviation) scaled to max 1.
    a = _deviation(_sig(x))[0] if remove_mean else c.unit(_sig(x))[0]
    r = np.sqrt(np.mean(a * a))
    if r == 0:
        raise InputError("x: is zero, its crest factor is undefined")
    return float(np.max(np.abs(a)) / r)


def fm4(difference) -> float:
    """FM4 (Stewart 1977): kurtosis of the difference signal."""
    return _normalised_moment(difference, 4, "difference")


def m6a(difference) -> float:
    """M6A (Martin 1989): N² Σ(d − d̄)⁶ / [Σ(d − d̄)²]³."""
    return _normalised_moment(difference, 6, "difference")


def m8a(difference) -> float:
    """M8A (Martin 1989): N³ Σ(d − d̄)⁸ / [Σ(d − d̄)²]⁴."""
    return _normalised_moment(difference, 8, "difference")


def fm0(ta, mesh_order: float, *, revolutions: int = 1, num_harmonics: int | None = None):
    """FM0 (Stewart 1977): peak-to-peak of the TSA over the sum of the peak amplitudes
    of the mesh order and its harmonics (all below Nyquist when None)."""
    x, r = ob.record("ta", ta, revolutions)
    x = c.unit(x)[0]  # FM0 is scale invariant: a peak of 1 keeps the FFT finite
    nyq = ob.nyquist_order(x.size, r)
    mesh = c.positive_orders("mesh_order", mesh_order, nyq, 1 / r)[0]
    nh = None if num_harmonics is None else c.count("num_harmonics", num_harmonics, lo=1)
    k = ob.bins_of(ob.harmonic_orders(mesh, nh, nyq), x.size, r, None)
    total = float(amplitude_spectrum(x)[k].sum())
    if total == 0:
        raise InputError(f"ta: has no content at mesh order {mesh:g} and its harmonics")
    return float((x.max() - x.min()) / total)


def energy_ratio(difference, regular) -> float:
    """ER: RMS(d) / RMS(y), RMS about the mean (the regular signal has none)."""
    d, ed = _deviation(_sig(difference, "difference"))
    y, ey = _deviation(_sig(regular, "regular"))
    ry = np.std(y)
    if ry == 0:
        raise InputError("regular: is zero, the energy ratio is undefined")
    # Each signal scaled (exactly) to max 1 about its mean: the ratio of the scaled
    # spreads times 2**(ed − ey) is the ratio, without squares that overflow.
    return c.rescale("difference", "energy ratio to regular", np.std(d) / ry, ed - ey)


def sideband_level_factor(ta, mesh_order: float, *, revolutions: int = 1, spacing=1.0):
    """SLF: (A(mesh − spacing) + A(mesh + spacing)) / σ(ta), the peak amplitudes of the
    first sidebands of the mesh fundamental over the TSA's standard deviation
    (definition unverified against the original; see diagnostics.md)."""
    return _slf(ta, mesh_order, revolutions, spacing, "spacing")


def _slf(ta, mesh_order, revolutions, spacing, spacing_name: str) -> float:
    x, r = ob.record("ta", ta, revolutions)
    x = c.unit(x)[0]  # SLF is scale invariant: a peak of 1 keeps the FFT finite
    nyq = ob.nyquist_order(x.size, r)
    mesh = c.positive_orders("mesh_order", mesh_order, nyq, 1 / r)[0]
    s = v.positive(spacing_name, spacing)
    if mesh - s <= 0 or mesh + s > nyq:
        raise InputError(
            f"{spacing_name} = {s:.6g}: a sideband of mesh order {mesh:g} leaves (0, {nyq:g}]"
        )
    k = ob.bins_of(np.array([mesh - s, mesh + s]), x.size, r, None)
    return float(amplitude_spectrum(x)[k].sum() / np.std(x))


class NA4State:
    """Running ensemble for NA4 / NA4* (Zakrajsek et al. 1993) and NB4.

    NA4 of record M divides its 4th moment by the square of the mean variance of
    records 1..M of the run, so it keeps growing as damage spreads instead of
    normalising itself away as kurtosis does. Feed the records in chronological order.

    NA4* (Decker et al. 1994) freezes that mean variance once the gearbox leaves its
    baseline. Call :meth:`freeze` at that point, or give ``freeze_sigma``: the mean
    is then frozen (before the new record enters it) the first time a record's
    variance exceeds the mean of the previous ones by ``freeze_sigma`` of their
    standard deviations, after at least ``min_baseline`` records (this automatic rule
    is oxgear's reading of Decker et al., not a verified transcription).

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> th = 2 * np.pi * np.arange(1024) / 1024
    >>> s = dx.NA4State()
    >>> round(s.update(np.sin(5 * th))["na4"], 12)        # one record: its kurtosis
    1.5
    >>> round(s.update(2 * np.sin(5 * th))["na4"], 6)     # 16·(3/8) / ((1/2 + 2)/2)²
    3.84
    """

    def __init__(self, *, freeze_sigma: float | None = None, min_baseline: int = 3):
        self.freeze_sigma = (
            None if freeze_sigma is None else v.positive("freeze_sigma", freeze_sigma)
        )
        self.min_baseline = c.count("min_baseline", min_baseline, lo=2)
        self.variances: list[float] = []
        self.frozen_variance: float | None = None

    @property
    def records(self) -> int:
        return len(self.variances)

    def freeze(self) -> None:
        """Freezes the NA4* denominator at the current mean variance."""
        if not self.variances:
            raise InputError("NA4State.freeze: no record yet, nothing to freeze")
        self.frozen_variance = float(np.mean(self.variances))

    def update(self, residual) -> dict[str, float]:
        """Adds one record; returns ``{"na4": ..., "na4_star": ...}`` for it."""
        return self._update(residual, "residual")

    def _update(self, record, name: str) -> dict[str, float]:
        # The moments of the scaled deviation u (d = u·2**e): the variance is stored
        # in the unit of the records (refused if it overflows), the 4th moment is only
        # ever divided by a squared variance, so it is kept scaled.
        u, e = _deviation(_sig(record, name))
        m2 = c.rescale(name, "variance", np.mean(u * u), 2 * e)
        m4_scaled = float(np.mean(u**4))
        if (
            self.freeze_sigma is not None
            and self.frozen_variance is None
            and self.records >= self.min_baseline
        ):
            base = np.asarray(self.variances)
            if m2 > base.mean() + self.freeze_sigma * base.std(ddof=1):
                self.frozen_variance = float(base.mean())
        scaled, e_var = c.unit(np.append(self.variances, m2))
        with np.errstate(over="ignore"):
            mean_var = float(np.ldexp(np.mean(scaled), e_var))
        if not np.isfinite(mean_var):
            raise InputError(f"{name}: the mean variance of the records exceeds the float range")
        self.variances.append(m2)
        if mean_var == 0:
            raise InputError(f"{name}: every record so far is constant: NA4 is undefined")
        star = self.frozen_variance if self.frozen_variance is not None else mean_var
        return {"na4": _ratio(m4_scaled, mean_var, e), "na4_star": _ratio(m4_scaled, star, e)}


def _ratio(m4_scaled: float, variance: float, e: int) -> float:
    """m4 / variance² with m4 = m4_scaled·2**(4e): the variance is scaled by 2**(−2e)
    first, so neither m4 nor the squared variance is formed in physical units."""
    with np.errstate(over="ignore"):  # a variance far above this record's: NA4 -> 0
        return float(m4_scaled / np.ldexp(variance, -2 * e) ** 2)


def na4(residual) -> float:
    """NA4 of a single record (an ensemble of one): the residual's kurtosis. For a run
    use :class:`NA4State`."""
    return _normalised_moment(residual, 4, "residual")


def gear_condition_metrics(
    ta,
    *,
    difference=None,
    regular=None,
    residual=None,
    mesh_order: float | None = None,
    revolutions: int = 1,
    envelope=None,
    na4_state: NA4State | None = None,
    nb4_state: NA4State | None = None,
    sideband_spacing: float = 1.0,
) -> dict[str, float]:
    """Condition indicators of one TSA record, like MATLAB's ``gearConditionMetrics``.

    Parameters
    ----------
    ta : array_like
        The TSA record (``revolutions`` whole revolutions).
    difference, regular, residual : array_like, optional
        Filtered signals (:func:`tsa_difference`, :func:`tsa_regular`,
        :func:`tsa_residual`). When ``mesh_order`` is given, any left out are made
        from ``ta`` with the defaults of those functions about ``[mesh_order]``.
    mesh_order : float, optional
        Mesh order (tooth count of the gear on the averaged shaft); FM0 and SLF need it.
    envelope : array_like, optional
        Narrowband envelope about the mesh order (:func:`envelope`) for NB4.
    na4_state, nb4_state : NA4State, optional
        Run ensembles: NA4 (and NA4*) / NB4 use and update them. Without one, NA4 and
        NB4 are those of an ensemble of one record (kurtosis of the signal).
    sideband_spacing : float
        Sideband spacing (orders) for SLF.

    Returns
    -------
    dict
        ``rms, std, skewness, kurtosis, crest_factor`` always; ``fm0, sideband_level_factor``
        with ``mesh_order``; ``fm4, m6a, m8a`` with a difference signal; ``energy_ratio``
        with difference and regular; ``na4`` (and ``na4_star`` with a state) with a
        residual; ``nb4`` with an envelope.

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> th = 2 * np.pi * np.arange(4096) / 4096
    >>> rng = np.random.default_rng(1)
    >>> ta = np.sin(23 * th) + 0.2 * np.sin(46 * th) + 0.01 * rng.normal(size=th.size)
    >>> m = dx.gear_condition_metrics(ta, mesh_order=23)
    >>> sorted(m)[:4]
    ['crest_factor', 'energy_ratio', 'fm0', 'fm4']
    """
    from .filters import tsa_difference, tsa_regular, tsa_residual

    x, r = ob.record("ta", ta, revolutions)
    for name, state in (("na4_state", na4_state), ("nb4_state", nb4_state)):
        if state is not None and not isinstance(state, NA4State):
            raise InputError(f"{name} = {v.describe(state)}: must be an NA4State or None")
    v.positive("sideband_spacing", sideband_spacing)
    out = {
        "rms": rms(x),
        "std": std(x),
        "skewness": skewness(x),
        "kurtosis": kurtosis(x),
        "crest_factor": crest_factor(x),
    }
    if mesh_order is not None:
        nyq = ob.nyquist_order(x.size, r)
        mesh = float(c.positive_orders("mesh_order", mesh_order, nyq, 1 / r)[0])
        if difference is None:
            difference = tsa_difference(x, [mesh], revolutions=r)
        if regular is None:
            regular = tsa_regular(x, [mesh], revolutions=r)
        if residual is None:
            residual = tsa_residual(x, [mesh], revolutions=r)
        out["fm0"] = fm0(x, mesh, revolutions=r)
        out["sideband_level_factor"] = _slf(x, mesh, r, sideband_spacing, "sideband_spacing")
    for name, sig in (("difference", difference), ("regular", regular), ("residual", residual)):
        if sig is not None:
            c.same_length("ta", x, name, _sig(sig, name))
    if difference is not None:
        out["fm4"] = fm4(difference)
        out["m6a"] = m6a(difference)
        out["m8a"] = m8a(difference)
        if regular is not None:
            out["energy_ratio"] = energy_ratio(difference, regular)
    if residual is not None:
        if na4_state is None:
            out["na4"] = na4(residual)
        else:
            out.update(na4_state.update(residual))
    if envelope is not None:
        out["nb4"] = (
            _normalised_moment(envelope, 4, "envelope")
            if nb4_state is None
            else nb4_state._update(envelope, "envelope")["na4"]
        )
    return out
