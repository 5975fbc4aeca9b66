"""The ring beam against gear-fe's 2-D plane-stress FE of the real ring gear (teeth,
11 pin holes of 10 mm on the rim mid-circle tied to pilots on 1e9 N/m springs), under
a 1 kN radial point load at the mid-circle of tooth 4 (mid-bay). The beam leaves out
what the FE has, so this is a cross-check with understood differences, not the 2 %
closed-form checks (crates/gear-dyn/tests/ring.rs):

* thin rim (h = 25.5 mm): the teeth (21 mm deep) stiffen the rim, the beam is ≈ 8 %
  more compliant;
* thick rim (h = 101.5 mm, 32.7° bays of L = 0.32 m, L/h = 3.1): shear deformation,
  which Euler–Bernoulli elements leave out, adds (E/κG)(h/L)² ≈ 32 % to a mid-bay
  deflection; the FE is ≈ 20-25 % more compliant than the beam.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from oxgear import fe, thesis
from oxgear.dynamics import Pins, RingModel, RingSensor

LOAD = 1000.0
TOOTH = 4


def ratios(outer: float) -> list[float]:
    """FE / beam radial displacement at the rim's outer surface, 4° and 8° from the
    loaded point (inside the loaded bay, away from the point load's node)."""
    ring = thesis.ring(rim_outer_radius=outer)
    mesh = fe.GearMesh(ring, level=2, pins=11)  # pin 0 on tooth 0's centre line (+y)
    xy = mesh.nodes
    r, ang = np.hypot(*xy.T), np.arctan2(xy[:, 1], xy[:, 0])
    mid = 0.5 * (ring.root_radius + outer)
    phi = math.pi / 2 + TOOTH * 2 * math.pi / ring.teeth
    node = int(np.argmin(np.hypot(xy[:, 0] - mid * math.cos(phi), xy[:, 1] - mid * math.sin(phi))))
    force = [(node, LOAD * math.cos(ang[node]), LOAD * math.sin(ang[node]))]
    u = mesh.solve(force, support="pins", pin_stiffness=1e9).displacement
    u_r = u[:, 0] * np.cos(ang) + u[:, 1] * np.sin(ang)
    # The same frame for the beam: node 0 and pin 0 on tooth 0 at 90°.
    beam = RingModel(ring, support=Pins(11, 1e9, first_angle_deg=90.0), first_node_angle_deg=90.0)
    ub = beam.static_displacement(math.degrees(ang[node]), radial=LOAD)
    out = []
    for d in (4.0, 8.0):
        a = ang[node] + math.radians(d)
        k = int(np.argmin(np.hypot(xy[:, 0] - outer * math.cos(a), xy[:, 1] - outer * math.sin(a))))
        assert r[k] == pytest.approx(outer, abs=1e-6)
        reading = beam.read(RingSensor(math.degrees(ang[k]), "radial_displacement"), ub)
        out.append(u_r[k] / reading)
    return out


def test_thin_rim_beam_is_within_ten_percent_of_the_fe_and_softer():
    for x in ratios(0.533):
        assert 0.85 < x < 1.0, x


def test_thick_rim_fe_is_softer_by_about_the_missing_shear_deformation():
    ring = thesis.ring()
    h = ring.rim_outer_radius - ring.root_radius
    span = (ring.root_radius + ring.rim_outer_radius) / 2 * 2 * math.pi / 11
    e_over_kg = 2 * (1 + ring.material.poisson_ratio) / (5 / 6)
    shear = e_over_kg * (h / span) ** 2
    assert shear == pytest.approx(0.32, abs=0.02)
    for x in ratios(0.609):
        assert 1.0 + 0.5 * shear < x < 1.0 + shear, x
