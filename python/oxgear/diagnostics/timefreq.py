"""Time–frequency (or angle–order) distributions: STFT, Morlet CWT and the pseudo /
smoothed-pseudo Wigner–Ville distribution, all with memory bounded up front.

Convention: ``fs`` is samples per second for a time signal (``domain="time"``: axes
in s and Hz) or samples per revolution for an angle-domain record
(``domain="angle"``: axes in revolutions and orders). Every function estimates the
memory it needs before it starts and raises :class:`oxgear.ResourceError` with the
estimate when it exceeds ``max_memory`` (1 GiB by default): a full Wigner–Ville
distribution of 10⁶ samples (4 TB) is refused, not attempted.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import fft as sfft
from scipy.signal import ShortTimeFFT, hilbert, oaconvolve

from .. import _validate as v
from ..errors import InputError
from ..results import Result
from . import _checks as c

DOMAINS = ("time", "angle")
#: Working memory of one chunk of the Wigner–Ville and CWT loops (bytes).
CHUNK_BYTES = 1 << 23


@dataclass(frozen=True, eq=False)
class TimeFrequency(Result):
    """A distribution ``values[frequency, time]`` over ``frequency`` and ``time``.

    In the angle domain ``time`` is in revolutions and ``frequency`` in orders.
    ``kind`` says what the values are: "magnitude" (STFT, CWT: a tone of amplitude A
    reads A) or "distribution" (Wigner–Ville: real, may be negative, a tone reads A²).
    """

    SCHEMA = {
        "time": (("time",), "s | rev", "instant (time domain) or angle (angle domain)"),
        "frequency": (("frequency",), "Hz | order", "frequency or order"),
        "values": (("frequency", "time"), "1", "the distribution"),
    }
    time: np.ndarray
    frequency: np.ndarray
    values: np.ndarray
    method: str = ""
    domain: str = "time"
    kind: str = "magnitude"
    meta: dict = field(default_factory=dict)

    def plot(self, ax=None, *, db: bool = False, **kwargs):
        """Image of the distribution (angle in degrees on the x axis in the angle
        domain); returns the Axes."""
        from .plots import plot_time_frequency

        return plot_time_frequency(self, ax=ax, db=db, **kwargs)


def _common(x, fs, domain, max_memory):
    x = c.signal("x", x, min_length=4)
    fs = c.sampling_rate("fs", fs, x.size)
    domain = v.choice("domain", domain, DOMAINS)
    v.positive("max_memory", max_memory)
    return x, fs, domain


def _hop(hop, n: int) -> int:
    """An output step of 1 to n samples (a larger one gives the same single frame,
    and a huge integer would overflow numpy's)."""
    return c.count("hop", hop, lo=1, hi=n)


def _scaled_values(values: np.ndarray, e: int) -> np.ndarray:
    """values·2**e in the dtype of ``values``, refused (naming x) when beyond it."""
    return c.rescale("x", "distribution", values, e)


def stft(
    x,
    fs: float,
    *,
    nperseg: int = 256,
    hop: int | None = None,
    window: str = "hann",
    domain: str = "time",
    max_memory: float = c.DEFAULT_MAX_MEMORY,
) -> TimeFrequency:
    """Short-time Fourier transform magnitude (``scipy.signal.ShortTimeFFT``), scaled
    so that a tone of amplitude A reads A. Segments run past both ends of the signal
    with zero padding, as ``ShortTimeFFT`` does.

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> fs = 1024.0
    >>> x = 3.0 * np.cos(2 * np.pi * 128.0 * np.arange(8192) / fs)
    >>> tf = dx.stft(x, fs, nperseg=256)
    >>> float(tf.frequency[tf.values[:, 16].argmax()]), round(float(tf.values[:, 16].max()), 6)
    (128.0, 3.0)
    """
    x, fs, domain = _common(x, fs, domain, max_memory)
    nperseg = v.integer("nperseg", nperseg, lo=4, hi=x.size)
    hop = _hop(nperseg // 4 if hop is None else hop, x.size)
    # Estimated before anything is built: at most (N + nperseg) / hop + 2 slices (the
    # segments run past both ends) of nperseg // 2 + 1 complex bins and their moduli.
    n_slices = (x.size + nperseg) // hop + 2
    c.memory("stft", n_slices * (nperseg // 2 + 1) * (16 + 8), max_memory)
    win = c.window("window", window, nperseg)
    sft = ShortTimeFFT(win, hop, fs, fft_mode="onesided2X", scale_to="magnitude")
    # Linear in x: computed on x scaled (exactly) to a peak of 1, so the FFT sums
    # cannot overflow, then scaled back.
    u, e = c.unit(x)
    values = _scaled_values(np.abs(sft.stft(u)), e)
    return TimeFrequency(
        time=sft.t(x.size),
        frequency=sft.f,
        values=values,
        method="stft",
        domain=domain,
        kind="magnitude",
        meta={"nperseg": nperseg, "hop": hop, "window": str(window)},
    )


def cwt(
    x,
    fs: float,
    frequencies,
    *,
    omega0: float = 6.0,
    hop: int = 1,
    domain: str = "time",
    max_memory: float = c.DEFAULT_MAX_MEMORY,
) -> TimeFrequency:
    """Continuous wavelet transform magnitude with an analytic Morlet wavelet,
    computed by FFT (one multiplication per frequency), in chunks of frequencies.

    The wavelet at centre frequency ``f_c`` has the frequency response
    ``2·exp(−½ [ω0 (f / f_c − 1)]²)`` for f > 0 and 0 otherwise: a tone of amplitude A
    at ``f_c`` reads A; its time spread (1σ) is ``ω0 / (2π f_c)``. The transform is
    circular (the record is taken as periodic, exact for whole-revolution records).

    Parameters
    ----------
    frequencies : array_like
        Centre frequencies (Hz, or orders in the angle domain), in (0, fs/2].
    omega0 : float
        Morlet parameter (cycles of the carrier under the envelope ≈ ω0/π); ≥ 5 keeps
        the wavelet admissible to better than 1e-5.
    hop : int
        Keep every ``hop``-th output instant (the memory of the result falls by it).

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> fs = 1000.0
    >>> x = 2.0 * np.cos(2 * np.pi * 50.0 * np.arange(4000) / fs)
    >>> tf = dx.cwt(x, fs, [20.0, 50.0, 200.0])
    >>> np.round(tf.values[:, 2000], 3)
    array([0., 2., 0.], dtype=float32)
    """
    x, fs, domain = _common(x, fs, domain, max_memory)
    f = _frequencies(frequencies, fs)
    w0 = v.real("omega0", omega0, lo=5.0)
    hop = _hop(hop, x.size)
    n = x.size
    n_out = -(-n // hop)
    block = max(1, CHUNK_BYTES // (32 * n))
    c.memory("cwt", f.size * n_out * 4 + 2 * 16 * n + block * 32 * n, max_memory)
    u, e = c.unit(x)  # linear in x: computed at a peak of 1 (exact), scaled back
    spec = sfft.fft(u)
    freqs = sfft.fftfreq(n, 1.0 / fs)
    out = np.empty((f.size, n_out), np.float32)
    for i in range(0, f.size, block):
        fc = f[i : i + block, None]
        with np.errstate(over="ignore"):  # far from f_c the Gaussian is 0, not an error
            resp = np.where(freqs > 0, 2.0 * np.exp(-0.5 * (w0 * (freqs / fc - 1.0)) ** 2), 0.0)
        out[i : i + block] = np.abs(sfft.ifft(spec * resp, axis=1)[:, ::hop])
    return TimeFrequency(
        time=np.arange(0, n, hop) / fs,
        frequency=f,
        values=_scaled_values(out, e),
        method="cwt-morlet",
        domain=domain,
        kind="magnitude",
        meta={"omega0": w0, "hop": hop},
    )


def wigner_ville(
    x,
    fs: float,
    *,
    lag_length: int | None = None,
    lag_window: str = "hann",
    time_smoothing: int | None = None,
    hop: int = 1,
    analytic: bool = True,
    domain: str = "time",
    max_memory: float = c.DEFAULT_MAX_MEMORY,
) -> TimeFrequency:
    """Pseudo (lag-windowed) or smoothed-pseudo Wigner–Ville distribution.

    ``W[n, k] = Re Σ_m h(m) z̄(n, m) e^{−2πi k m / L} / Σ h`` with the kernel
    ``z(n+m) z*(n−m)`` (averaged over ``time_smoothing`` instants by a normalised Hann
    window for the smoothed-pseudo form), ``z`` the analytic signal, lags ``m`` in
    ``[−L/2, L/2)``. Bin ``k`` is frequency ``k·fs / (2L)``: ``L`` bins cover
    ``[0, fs/2)``. Samples beyond the ends are zero. A tone of amplitude A reads A².

    Cost ~ (N / hop)·L·log L and memory ~ (N / hop)·L·4 bytes for the result plus a
    fixed working chunk (:data:`CHUNK_BYTES` per array): bounded at 10⁶ samples with
    a hop. ``lag_length=None`` asks for the full WVD (L ≈ N), refused when too large.

    Parameters
    ----------
    lag_length : int, optional
        L, the number of lags and frequency bins (≥ 4).
    lag_window : str
        Lag window (``scipy.signal.get_window`` name), symmetric over |m| ≤ L/2.
    time_smoothing : int, optional
        Length (samples, odd) of the Hann time-smoothing window: smoothed-pseudo WVD.
    hop : int
        Output every ``hop``-th instant.
    analytic : bool
        Use the analytic signal (removes the interference between positive and
        negative frequencies; the default, as in the thesis's PWVD).

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> fs = 1000.0
    >>> x = np.cos(2 * np.pi * 125.0 * np.arange(2000) / fs)
    >>> tf = dx.wigner_ville(x, fs, lag_length=64, hop=10)
    >>> float(tf.frequency[tf.values[:, 100].argmax()]), round(float(tf.values[:, 100].max()), 2)
    (125.0, 1.0)
    """
    x, fs, domain = _common(x, fs, domain, max_memory)
    analytic = c.flag("analytic", analytic)
    n = x.size
    L = n + n % 2 if lag_length is None else c.count("lag_length", lag_length, lo=4)
    hop = _hop(hop, n)
    half_t = 0
    if time_smoothing is not None:
        g_len = c.count("time_smoothing", time_smoothing, lo=3)
        if g_len % 2 == 0:
            raise InputError(f"time_smoothing = {g_len}: must be odd (a centred window)")
        half_t = g_len // 2
    n_out = -(-n // hop)
    rows = max(1, CHUNK_BYTES // (16 * (L // 2 + 1)))
    # result (float32) + signal copies + ~6 chunk-sized arrays (indices, gathers,
    # product, FFT output, smoothed kernel).
    c.memory(
        "wigner_ville",
        n_out * L * 4
        + 3 * 16 * (n + 2 * (L + half_t))
        + 6 * 16 * (rows + 2 * half_t) * (L // 2 + 1),
        max_memory,
    )
    # Quadratic in x: computed at a peak of 1 (exact), scaled back by 2**(2e).
    u, e = c.unit(x)
    z = hilbert(u) if analytic else u.astype(complex)
    m_half = L // 2
    # The kernel is Hermitian in the lag (K(n, −m) = K(n, m)*, the window symmetric),
    # so its FFT is real: only lags 0…L/2 are formed and hfft does the rest (the
    # unpaired lag ±L/2 of an even L enters by its real part, the mean of the pair).
    lags = np.arange(m_half + 1)
    h = c.window("lag_window", lag_window, 2 * m_half + 1, fftbins=False)[lags + m_half]
    # Σ h over all lags −L/2…L/2−1 (the normalisation a tone of amplitude A reads A²),
    # checked before the work (a window with negative taps may sum to zero).
    norm = 2 * h.sum() - h[0] - (h[-1] if L % 2 == 0 else 0.0)
    if not norm > 0:
        raise InputError(
            f"lag_window = {v.describe(lag_window)}: its weights over the lags sum to "
            f"{norm:.6g}, must be > 0"
        )
    pad = m_half + half_t
    zp = np.pad(z, (pad, pad))
    g = None
    if half_t:
        g = c.window("hann", "hann", 2 * half_t + 3, fftbins=False)[1:-1]  # no zero end taps
        g /= g.sum()
    out = np.empty((L, n_out), np.float32)
    t_out = np.arange(0, n, hop)
    per_chunk = max(1, rows // hop) if half_t else rows
    for i in range(0, n_out, per_chunk):
        t = t_out[i : i + per_chunk]
        if half_t:
            dense = np.arange(t[0] - half_t, t[-1] + half_t + 1)
            kern = _lag_kernel(zp, dense + pad, lags, h)
            kern = oaconvolve(kern, g[:, None], mode="valid", axes=0)[t - t[0]]
        else:
            kern = _lag_kernel(zp, t + pad, lags, h)
        out[:, i : i + t.size] = sfft.hfft(kern, n=L, axis=1).T
    out /= norm
    return TimeFrequency(
        time=t_out / fs,
        frequency=np.arange(L) * fs / (2 * L),
        values=_scaled_values(out, 2 * e),
        method="spwvd" if half_t else ("pwvd" if lag_length is not None else "wvd"),
        domain=domain,
        kind="distribution",
        meta={
            "lag_length": L,
            "lag_window": str(lag_window),
            "time_smoothing": time_smoothing,
            "hop": hop,
            "analytic": bool(analytic),
        },
    )


def _frequencies(frequencies, fs: float) -> np.ndarray:
    """Centre frequencies: a non-empty 1-D list in (0, fs/2]."""
    f = v.finite_array("frequencies", frequencies)
    if f.ndim > 1 or f.size == 0:
        raise InputError(
            f"frequencies: must be a non-empty 1-D list of frequencies, got shape {f.shape}"
        )
    f = np.atleast_1d(f)
    if np.any(f <= 0) or np.any(f > fs / 2):
        raise InputError(
            f"frequencies: must be a non-empty list in (0, {fs / 2:.6g}] (the Nyquist "
            f"limit); got min {f.min():.6g}, max {f.max():.6g}"
        )
    return f


def _lag_kernel(zp: np.ndarray, centres: np.ndarray, lags: np.ndarray, h: np.ndarray):
    """h(m) z(n+m) z*(n−m) for every centre n (rows) and lag m (columns)."""
    return zp[centres[:, None] + lags] * np.conj(zp[centres[:, None] - lags]) * h
