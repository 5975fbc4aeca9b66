"""Planetary dynamics benchmark (issue 8): the thesis's 20-DOF drive line (21/39/99,
three planets, analytic mesh curves, contact loss), 1 s of simulated time at
dt = 1e-5 s with ``oxgear.dynamics.PlanetaryModel`` against
``scipy.integrate.solve_ivp`` (RK45, rtol 1e-6) on the same equations in one run, and
the scaling with the number of planets.

The peer's right-hand side is a = M⁻¹(F − C v − K u) with K, C, F from the engine's
own ``operators`` at each state (the model's look-ups, contact flags and load law), so
both integrate exactly the same equations and the peer is not slowed by a Python
spline. Run with ``./dev.sh bench`` or ``python benchmarks/bench_planetary_dynamics.py
[--peer-duration S]`` (the peer's time is scaled to 1 s when S < 1).
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np
from scipy.integrate import solve_ivp

import oxgear as ox
from oxgear.dynamics import PlanetaryModel

DT = 1e-5
warnings.filterwarnings("ignore", message=".*Sainsot.*")


def best_of(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def rhs_of(pm: PlanetaryModel):
    m = pm.mass_matrix()
    n = m.shape[0]
    minv = np.linalg.inv(m)  # M is constant: one inverse, then products
    operators = pm._core.operators  # the engine call behind PlanetaryModel.operators,
    # without the Python-side argument checks, so the peer is not slowed by them

    def rhs(t, y):
        u, v = y[:n], y[n:]
        k, c, f = operators(t, u, v)
        return np.concatenate([v, minv @ (f - c @ v - k @ u)])

    return rhs


def scaling_set(n: int) -> ox.PlanetarySet:
    """48/18/84, m = 5 mm: (Zs + Zr)/N whole and the planets clear each other for
    N = 1, 2, 3, 4, 6."""
    kw = dict(module=5e-3, face_width=17e-3, material=ox.thesis.STEEL_THESIS)
    return ox.PlanetarySet(
        ox.Gear(teeth=48, **kw),
        ox.Gear(teeth=18, **kw),
        ox.Gear(teeth=84, internal=True, addendum_coef=0.849, rim_outer_radius=0.26, **kw),
        n_planets=n,
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument(
        "--peer-duration",
        type=float,
        default=1.0,
        help="simulated seconds for solve_ivp (its time is scaled to 1 s)",
    )
    args = ap.parse_args()
    pm = PlanetaryModel.from_set(ox.thesis.planetary_set())
    dof = len(pm.dof_labels)
    t_ours, out = best_of(lambda: pm.simulate(duration=1.0, dt=DT), 3)
    print(
        f"oxgear PlanetaryModel ({dof} DOF), 1 s at dt = 1e-5 (1e5 steps, "
        f"{out.total_solves} solves): {t_ours:.3f} s"
    )
    st = pm.steady_state()
    y0 = np.concatenate([st["displacement"], st["velocity"]])
    peer_t = args.peer_duration
    n_eval = round(peer_t / DT)
    t_ivp, sol = best_of(
        lambda: solve_ivp(
            rhs_of(pm),
            (0.0, peer_t),
            y0,
            method="RK45",
            rtol=1e-6,
            atol=1e-12,
            t_eval=np.linspace(0.0, peer_t, n_eval + 1),
        ),
        1,
    )
    scale = 1.0 / peer_t
    print(
        f"scipy solve_ivp RK45, {peer_t:g} s ({sol.nfev} evaluations): {t_ivp:.2f} s -> "
        f"{t_ivp * scale:.2f} s per simulated s"
    )
    # Both integrate the same equations: compare over the peer's span.
    k = min(n_eval, out.t.size - 1)
    uc = pm.dof_labels.index("carrier.u")
    rc = pm.parameters["base_radius"]["carrier"]
    w_ivp = sol.y[dof + uc] / rc
    w_ours = out.carrier_speed[: k + 1]
    print(
        f"agreement over {peer_t:g} s: mean carrier speed {w_ours.mean():.6f} / "
        f"{w_ivp.mean():.6f} rad/s, STD {w_ours.std():.6f} / {w_ivp.std():.6f} rad/s, "
        f"largest difference {np.abs(w_ours - w_ivp[: w_ours.size]).max():.2e} rad/s "
        "(oxgear / solve_ivp)"
    )
    print(
        f"ratio: {t_ivp * scale / t_ours:.0f}x faster than solve_ivp (target >= 50); "
        f"{t_ours:.3f} s per simulated second (target < 0.5 s)"
    )
    print("scaling with the number of planets (48/18/84, 1 s at dt = 1e-5):")
    print("  N   DOF   s per simulated s   µs per step")
    for n in (1, 2, 3, 4, 6):
        model = PlanetaryModel.from_set(scaling_set(n))
        t_n, _ = best_of(lambda model=model: model.simulate(duration=1.0, dt=DT), 2)
        print(f"  {n}   {3 * n + 11:3d}   {t_n:.3f}               {t_n / 1e5 * 1e6:.2f}")


if __name__ == "__main__":
    main()
