"""The thesis's published diagnostic numbers (Xue 2016), as the study report and
docs/validation.md compare with them. Sources: the digests
``thesis-ch4-5-spur-ring.md`` §1.10 and ``thesis-ch6-8-dynamics-diagnostics.md`` §2.
Case order of the planetary tables: healthy, sun, planet (sun side), planet (ring
side), ring."""

from __future__ import annotations

CASES = ("healthy", "sun", "planet_sun_side", "planet_ring_side", "ring")

#: Table 4.4: statistics of the spur signals, cracked pinion, flexible bearings,
#: (signal, model) → statistic → value.
TABLE_4_4 = {
    ("gear_y_velocity", "I"): {
        "mean": 0.0,
        "std": 0.0100,
        "skewness": -0.07,
        "kurtosis": 4.56,
        "crest_factor": 7.39,
    },
    ("gear_y_velocity", "II"): {
        "mean": 0.0,
        "std": 0.0127,
        "skewness": 0.11,
        "kurtosis": 4.22,
        "crest_factor": 7.51,
    },
    ("pinion_speed", "I"): {
        "mean": 114.14,
        "std": 0.1389,
        "skewness": 0.04,
        "kurtosis": 3.21,
        "crest_factor": 5.99,
    },
    ("pinion_speed", "II"): {
        "mean": 114.14,
        "std": 0.1815,
        "skewness": -0.13,
        "kurtosis": 3.11,
        "crest_factor": 6.88,
    },
    ("transmission_error", "I"): {
        "mean": 0.05,
        "std": 2.6e-5,
        "skewness": 0.31,
        "kurtosis": 4.83,
        "crest_factor": 7.02,
    },
    ("transmission_error", "II"): {
        "mean": 0.05,
        "std": 3.2e-5,
        "skewness": 0.15,
        "kurtosis": 4.51,
        "crest_factor": 7.04,
    },
}

#: Table 4.5 and §4.5: kurtosis of the envelope, AM and PM about the 5th mesh harmonic
#: (± 11 orders) and of the residual, (signal, model) → kind → value.
TABLE_4_5 = {
    ("gear_y_velocity", "I"): {"envelope": 14.65, "am": 14.25, "pm": 7.98, "residual": 62.29},
    ("gear_y_velocity", "II"): {"envelope": 14.28, "am": 12.79, "pm": 6.30, "residual": 52.47},
    ("pinion_speed", "I"): {"envelope": 14.73, "am": 14.25, "pm": 7.74, "residual": 47.60},
    ("pinion_speed", "II"): {"envelope": 14.21, "am": 12.71, "pm": 6.27, "residual": 41.43},
    ("transmission_error", "I"): {"envelope": 14.84, "am": 14.23, "pm": 8.50, "residual": 5.71},
    ("transmission_error", "II"): {"envelope": 13.07, "am": 12.95, "pm": 6.37, "residual": 6.04},
}

#: Table 7.1: the raw carrier speed, uniform support, per case (CASES order).
TABLE_7_1 = {
    "mean": (27.60, 27.60, 27.60, 27.60, 27.60),
    "std": (0.0043, 0.0046, 0.0044, 0.0045, 0.0045),
    "skewness": (0.07, 0.04, 0.06, 0.03, 0.04),
    "kurtosis": (1.62, 1.81, 1.67, 1.59, 1.58),
    "crest_factor": (3.65, 4.11, 4.17, 3.52, 3.37),
}

#: Table 7.2: the residual of the carrier speed (FM4 = kurtosis).
TABLE_7_2 = {
    "std": (6.15e-9, 2.21e-8, 1.617e-8, 5.02e-9, 4.58e-9),
    "skewness": (-0.03, -0.01, -0.04, -0.01, -0.03),
    "kurtosis": (3.3385, 1.86, 5.5591, 4.0157, 3.1065),
    "crest_factor": (7.47, 4.42, 8.69, 6.42, 6.32),
}

#: §7.2.1: RMS levels (dB) of the carrier speed at fault orders: case → [(order as
#: printed, exact order, faulty dB, healthy dB)]; the 2nd mesh harmonic per case.
FAULT_LEVELS = {
    "sun": [
        (170, 198 - 2 * 3 * 99 / 21, -38.654, -47.85),
        (184, 198 - 3 * 99 / 21, -35.39, -40.23),
        (212, 198 + 3 * 99 / 21, -36.897, -54.0559),
    ],
    "planet_sun_side": [(201, 198 + 99 / 39, -42.457, -46.7171)],
    "planet_ring_side": [(201, 198 + 99 / 39, -44.2651, -46.7171)],
    "ring": [(201, 201.0, -41.7633, -46.6229)],
}
MESH_2_DB = (-23.73, -23.69, -23.744, -23.52, -23.55)

#: §7.2.2: kurtosis of the separated signals' AM and PM, (case, member) → (AM, PM).
SEPARATION = {
    ("healthy", "sun"): (3.28, 2.48),
    ("sun", "sun"): (2.73, 2.57),
    ("planet_sun_side", "planet"): (3.77, 2.70),
    ("planet_ring_side", "planet"): (2.99, 2.41),
}

#: §7.3.1: the pin support's torsional signal: the 1st mesh harmonic (dB) per case
#: (healthy, sun, planet sun side, ring) and the fault-order levels as printed.
PINS_MESH_1_DB = {
    "healthy": -31.9559,
    "sun": -33.0369,
    "planet_sun_side": -32.8358,
    "ring": -32.8673,
}
PINS_FAULT_LEVELS = {
    "sun": [(113, 99 + 3 * 99 / 21, -45.7252, -56.9269)],
    "planet_sun_side": [(101, 99 + 99 / 39, -58.2498, -48.6849)],
}

#: §2.6 detectability: (signal, support) → case → verdict.
DETECTABILITY = {
    ("torsional", "uniform"): {
        "sun": "yes",
        "planet_sun_side": "yes (best)",
        "planet_ring_side": "weak",
        "ring": "no",
    },
    ("ring transducer", "uniform"): {
        "sun": "yes",
        "planet_sun_side": "yes",
        "planet_ring_side": "marginal",
        "ring": "not reported",
    },
    ("torsional", "pins"): {
        "sun": "weak",
        "planet_sun_side": "weak",
        "planet_ring_side": "not run",
        "ring": "no",
    },
    ("ring transducer", "pins"): dict.fromkeys(CASES[1:], "not run"),
    ("sun probe", "uniform"): {
        "sun": "-",
        "planet_sun_side": "-",
        "planet_ring_side": "-",
        "ring": "yes",
    },
}
