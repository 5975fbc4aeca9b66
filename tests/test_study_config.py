"""The study definition: defaults are the thesis study, the TOML template parses back
to the same study, overrides are validated like files, configs pickle as data."""

import pickle

import pytest

from oxgear.study import SCHEMA, StudyConfig, StudyConfigError
from oxgear.study.config import parse_override


def test_default_is_the_thesis_study():
    cfg = StudyConfig.default()
    teeth = [cfg[f"gear_set.{m}.teeth"] for m in ("sun", "planet", "ring")]
    assert teeth == [21, 39, 99]
    assert cfg["gear_set.ring.addendum_coef"] == 0.849  # the APDL scripts' value
    assert cfg["material.youngs_modulus"] == 206e9
    assert (cfg["cracks.length"], cfg["cracks.angle_deg"]) == (5e-3, 60.0)
    assert cfg["cracks.cases"] == ["healthy", "sun", "planet_sun_side", "planet_ring_side", "ring"]
    assert cfg["supports.cases"] == ["uniform", "pins"] and cfg["supports.pins"] == 11
    # Thesis Ch. 6: 100 N·m in, T_out = 0.75 ω², steady state 27.6 rad/s.
    assert cfg.carrier_speed() == pytest.approx(27.6, abs=0.01)


def test_template_parses_back_to_the_same_study():
    cfg = StudyConfig.default().with_values({"cracks.sun.length": 3e-3, "sensors.noise": 0.1})
    text = cfg.to_toml()
    assert "# crack length [m] (> 0)" in text  # every key documented with unit and range
    assert "# carrier_speed = ..." in text  # optional keys shown, commented out
    assert StudyConfig.from_toml_text(text) == cfg


def test_every_schema_key_is_in_the_template():
    text = StudyConfig.default().to_toml()

    def keys(table, prefix=""):
        for name, f in table.fields.items():
            if hasattr(f, "fields"):
                yield from keys(f, f"{prefix}{name}.")
            else:
                yield name

    for name in keys(SCHEMA):
        assert f"{name} = " in text, name


def test_overrides_are_validated_by_key():
    cfg = StudyConfig.default()
    assert cfg.with_value("operating.input_torque", 150)["operating.input_torque"] == 150.0
    assert cfg.with_value("cracks.ring.length", 2e-3)["cracks.ring.length"] == 2e-3
    with pytest.raises(StudyConfigError, match=r"^overrides: cracks\.lenght: not a study key"):
        cfg.with_value("cracks.lenght", 1e-3)
    with pytest.raises(StudyConfigError, match=r"cracks\.length = -0\.001: must be > 0 \(m\)"):
        cfg.with_value("cracks.length", -1e-3)
    with pytest.raises(StudyConfigError, match=r"gear_set\.sun = 3: is a table"):
        cfg.with_value("gear_set.sun", 3)


def test_all_errors_are_reported_one_line_each():
    with pytest.raises(StudyConfigError) as e:
        StudyConfig({"gear_set": {"sun": {"teeth": "x"}, "modul": 1}, "sensors": {"noise": -1}})
    assert [i.key for i in e.value.issues] == [
        "gear_set.modul",
        "gear_set.sun.teeth",
        "sensors.noise",
    ]
    assert len(str(e.value).splitlines()) == 3


def test_config_pickles_and_hashes_as_data():
    cfg = StudyConfig.default().with_value("cracks.length", 4e-3)
    back = pickle.loads(pickle.dumps(cfg))
    assert back == cfg and hash(back) == hash(cfg)
    assert back != StudyConfig.default()


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("cracks.length=3e-3", ("cracks.length", 3e-3)),
        ("stiffness.method=analytic", ("stiffness.method", "analytic")),
        ("cracks.cases=['sun']", ("cracks.cases", ["sun"])),
        ("sensors.torsional = false", ("sensors.torsional", False)),
    ],
)
def test_parse_override(text, expected):
    assert parse_override(text) == expected
