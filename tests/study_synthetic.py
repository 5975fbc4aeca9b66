"""A test-only signal source for the diagnostics stage: NOT a model of the gearbox.

Its "torsional" signal is the carrier speed plus small terms proportional to the
mean sun-planet stiffness of the phased tables and to its change against the healthy
set, so that the crack passages of each case leave a known, kinematically correct
mark for the diagnostics to find. It stands in for the dynamics stage only inside
the tests.
"""

import oxgear.study as st


def plan(cfg, upstream):
    return [
        st.Unit(
            u.id,
            {"speed": cfg.carrier_speed()},
            needs={"tables": ("phasing", u.id), "healthy": ("phasing", "healthy")},
            labels=dict(u.labels) | {"support": "uniform"},
            signals=("torsional",),
        )
        for u in upstream["phasing"]
    ]


def compute(unit, inputs):
    t = inputs["tables"]["tables"]
    k = t.sun_planet.mean(axis=1) + t.planet_ring.mean(axis=1)
    h = inputs["healthy"]["tables"]
    kh = h.sun_planet.mean(axis=1) + h.planet_ring.mean(axis=1)
    w = unit.params["speed"]
    x = w * (1.0 + 1e-4 * (k / k.mean() - 1.0) + 1e-3 * (k - kh) / kh.mean())
    theta = t.carrier_angle
    sig = st.signals.SensorSignal(
        time=theta / w,
        x=x,
        carrier_angle=theta,
        name="torsional",
        quantity="carrier angular speed (test proxy)",
        unit="rad/s",
        is_carrier_speed=True,
    )
    return {"torsional": sig}


SYNTHETIC = st.Stage(
    "synthetic",
    "Test signal source",
    "1",
    ("study_synthetic",),
    plan,
    compute,
    description="test-only proxy signal",
)


def pipeline():
    from oxgear.study.stages import DIAGNOSTICS, GEOMETRY, PHASING, STIFFNESS

    return st.Pipeline([GEOMETRY, STIFFNESS, PHASING, SYNTHETIC, DIAGNOSTICS])
