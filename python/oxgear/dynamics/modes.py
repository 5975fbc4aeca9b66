"""Modal analysis of the lumped planetary model and the classification of its modes
into rotational, translational and planet modes (Lin & Parker 1999)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from ..errors import InputError, NumericalError
from ..results import Result

#: Relative kinetic-energy share below which a group of DOFs counts as "not moving".
CLASSIFY_TOL = 1e-7
#: Relative frequency difference within which modes count as degenerate.
DEGENERACY_TOL = 1e-6


@dataclass(frozen=True, eq=False)
class Modes(Result):
    """Natural frequencies and mode shapes.

    ``kinds`` classifies each mode after Lin & Parker (1999): "rotational" (central
    members only rotate, all planets move alike), "translational" (central members
    only translate; degenerate pairs), "planet" (central members at rest;
    multiplicity N - 3), or "mixed" when none of these holds exactly (unequally
    spaced planets, for instance). ``multiplicity`` is the number of modes sharing
    the frequency.

    The ring model (:class:`oxgear.dynamics.RingModel`) uses its own kinds ("rigid",
    "flexural", "extensional", "support") and fills ``wave_numbers``, the dominant
    circumferential harmonic of each mode (None for the lumped model).
    """

    SCHEMA = {
        "frequencies_hz": (("mode",), "Hz", "natural frequency"),
        "shapes": (("dof", "mode"), "1", "mass-normalised mode shape (real part)"),
        "multiplicity": (("mode",), "1", "number of modes at this frequency"),
        "wave_numbers": (("mode",), "1", "dominant circumferential harmonic (ring)"),
    }
    frequencies_hz: np.ndarray
    shapes: np.ndarray
    multiplicity: np.ndarray
    kinds: list = field(default_factory=list)
    dof_labels: list = field(default_factory=list)
    carrier_speed: float = 0.0
    wave_numbers: np.ndarray | None = None

    def count(self, kind: str) -> int:
        return sum(k == kind for k in self.kinds)

    def table(self) -> list[tuple[float, str, int]]:
        """(frequency Hz, kind, multiplicity) per distinct frequency."""
        out, i = [], 0
        while i < len(self.kinds):
            m = int(self.multiplicity[i])
            out.append((float(self.frequencies_hz[i]), self.kinds[i], m))
            i += m
        return out

    def plot(self, ax=None):
        """Frequencies as a stem plot coloured by kind."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")
        colors = {"rotational": "C0", "translational": "C1", "planet": "C2", "mixed": "C3"}
        colors |= {"rigid": "C4", "flexural": "C5", "extensional": "C6", "support": "C7"}
        for kind, c in colors.items():
            idx = [i for i, k in enumerate(self.kinds) if k == kind]
            if idx:
                ax.stem(
                    np.asarray(idx),
                    self.frequencies_hz[idx],
                    linefmt=c,
                    markerfmt=c + "o",
                    basefmt=" ",
                    label=kind,
                )
        ax.set_xlabel("mode number")
        ax.set_ylabel("natural frequency (Hz)")
        ax.set_yscale("symlog", linthresh=1.0)
        ax.legend(fontsize="small")
        return ax


def _energy_groups(shape_abs2: np.ndarray, mass: np.ndarray, n_planets: int):
    # DOFs after the planets (a drive line's motor and load) rotate with the central
    # members.
    e = mass * shape_abs2
    total = e.sum()
    central_trans = e[[0, 1, 3, 4, 6, 7]].sum() / total
    central_rot = (e[[2, 5, 8]].sum() + e[9 + 3 * n_planets :].sum()) / total
    return central_trans, central_rot


def _classify(shape: np.ndarray, mass: np.ndarray, n_planets: int) -> str:
    a2 = np.abs(shape) ** 2
    ct, cr = _energy_groups(a2, mass, n_planets)
    if ct + cr < CLASSIFY_TOL:
        return "planet"
    planets = shape[9 : 9 + 3 * n_planets].reshape(n_planets, 3)
    scale = np.abs(planets).max() or 1.0
    identical = np.abs(planets - planets[0]).max() < math.sqrt(CLASSIFY_TOL) * scale
    if ct < CLASSIFY_TOL and identical:
        return "rotational"
    if cr < CLASSIFY_TOL:
        return "translational"
    return "mixed"


def _multiplicities(freqs: np.ndarray) -> np.ndarray:
    mult = np.ones(len(freqs), dtype=int)
    i = 0
    while i < len(freqs):
        j = i + 1
        ref = max(abs(freqs[i]), 1e-9)
        while j < len(freqs) and abs(freqs[j] - freqs[i]) <= DEGENERACY_TOL * ref:
            j += 1
        mult[i:j] = j - i
        i = j
    return mult


def solve_modes(
    mass: np.ndarray,
    stiffness: np.ndarray,
    gyroscopic: np.ndarray,
    centripetal: np.ndarray,
    n_planets: int,
    labels: list[str],
    carrier_speed: float = 0.0,
    extra_rotations: int = 0,
) -> Modes:
    """Modes of M q'' + W G q' + (K - W^2 K_W) q = 0 (W the carrier speed, rad/s).

    W = 0: the symmetric generalised eigenproblem. W != 0: the gyroscopic system in
    state space; frequencies are the positive imaginary parts of the eigenvalues.
    ``extra_rotations`` DOFs after the planets (a drive line's motor and load) are
    classified with the central members' rotations.
    """
    if len(mass) != 3 * (n_planets + 3) + extra_rotations:
        raise InputError(
            f"{len(mass)} DOFs for {n_planets} planets and {extra_rotations} extra rotations"
        )
    w = float(carrier_speed)
    with np.errstate(over="ignore", invalid="ignore"):
        k = stiffness - w * w * centripetal
        finite = bool(np.isfinite(k).all() and np.isfinite(w * gyroscopic).all())
    if not finite:
        raise InputError(
            f"carrier_speed = {w:.6g}: the centripetal and gyroscopic terms (W^2 K_W, W G) "
            "overflow; give a carrier speed of a physical size (rad/s)"
        )
    if w == 0.0:
        try:
            lam, vec = scipy.linalg.eigh(k, np.diag(mass))
        except np.linalg.LinAlgError as e:
            raise NumericalError(
                f"modal analysis failed ({e}); check for masses or "
                "stiffnesses many orders of magnitude apart"
            ) from None
        freqs = np.sqrt(np.clip(lam, 0.0, None)) / (2 * math.pi)
        # Eigenvalues a round-off below zero are rigid-body modes.
        freqs[lam < 0] = 0.0
        shapes = vec
    else:
        # A free rigid-body rotation is ill-posed in the rotating frame: the linearised
        # centripetal term -W^2 m (zeta^2 + eta^2) charges the planets' tangential
        # drift with the carrier, which is only a second-order (rotation) effect, and
        # turns the zero mode into a spurious divergence. Refuse instead of guessing.
        try:
            lam0 = scipy.linalg.eigvalsh(stiffness, np.diag(mass))
        except np.linalg.LinAlgError as e:
            raise NumericalError(f"modal analysis failed ({e})") from None
        if lam0[0] < 1e-9 * lam0[-1]:
            raise InputError(
                f"carrier_speed = {w}: the model has a rigid-body rotation, which the "
                "rotating-frame analysis cannot represent; give the sun or the carrier a "
                "torsional stiffness (e.g. the input/output shaft) for carrier_speed > 0"
            )
        n = len(mass)
        minv = 1.0 / mass
        a = np.zeros((2 * n, 2 * n))
        a[:n, n:] = np.eye(n)
        a[n:, :n] = -minv[:, None] * k
        a[n:, n:] = -w * minv[:, None] * gyroscopic
        try:
            lam, vec = scipy.linalg.eig(a)
        except np.linalg.LinAlgError as e:
            raise NumericalError(f"gyroscopic modal analysis failed ({e})") from None
        # Each vibration mode gives a conjugate pair +-i w; a rigid-body mode gives a
        # defective double zero, which round-off splits by ~sqrt(eps)|A|: keep the
        # positive imaginary parts and one zero per pair of near-zero eigenvalues.
        tol = 1e-6 * np.abs(lam).max()
        zero = np.flatnonzero(np.abs(lam) < tol)
        pos = np.flatnonzero((np.abs(lam) >= tol) & (lam.imag > 0))
        idx = np.concatenate([zero[: (len(zero) + 1) // 2], pos])
        if len(idx) != n:
            raise NumericalError(
                f"carrier_speed = {w}: the gyroscopic eigenproblem gave {len(idx)} modes for "
                f"{n} DOFs (unstable or divergent at this speed?)"
            )
        lam, vec = lam[idx], vec[:n, idx]
        freqs = np.where(np.abs(lam) < tol, 0.0, lam.imag) / (2 * math.pi)
        shapes = vec / np.sqrt((mass[:, None] * np.abs(vec) ** 2).sum(axis=0))
    if not (np.all(np.isfinite(freqs)) and np.all(np.isfinite(shapes))):
        raise NumericalError(
            "the eigenproblem is too ill-conditioned to solve (mass ratio "
            f"{mass.max() / mass.min():.3g}, stiffness scale {np.abs(stiffness).max():.3g}): "
            "check the masses and stiffnesses for values many orders of magnitude apart"
        )
    order = np.argsort(freqs)
    freqs, shapes = freqs[order], shapes[:, order]
    kinds = [_classify(shapes[:, i], mass, n_planets) for i in range(shapes.shape[1])]
    return Modes(freqs, np.real(shapes), _multiplicities(freqs), kinds, list(labels), w)
