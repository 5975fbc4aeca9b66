"""The diagnostics stage analyses every signal an upstream stage declares: here a
test-only source (tests/study_synthetic.py) whose signal carries the phased
stiffness of each crack case, measured through the tachometer as on a rig."""

import pytest

import oxgear.study as st
from study_synthetic import pipeline

CASES = ["healthy", "sun", "planet_sun_side"]


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    cfg = st.StudyConfig.default().with_values(
        {
            "cracks.cases": CASES,
            "spur_pair.enabled": False,
            "stiffness.carrier_revolutions": 4,
            "diagnostics.samples_per_rev": 2048,
        }
    )
    tmp = tmp_path_factory.mktemp("diag")
    return st.run(cfg, tmp / "out", cache=tmp / "cache", pipeline=pipeline())


def _out(result, case):
    return result.outputs("diagnostics", f"synthetic/{case}/torsional")


def test_one_unit_per_declared_signal(result):
    ids = [u["id"] for u in result.stages["diagnostics"]["units"]]
    assert ids == [f"synthetic/{c}/torsional" for c in CASES]


def test_fault_orders_and_residual_show_the_cracks(result):
    out = {c: _out(result, c) for c in CASES}

    def rise(case, member):
        """Largest rise (dB) over healthy at the member's fault orders m·fm ± n·f."""
        pairs = zip(
            out[case]["levels"]["faults"][member],
            out["healthy"]["levels"]["faults"][member],
            strict=True,
        )
        return max(a["db"] - b["db"] for a, b in pairs)

    assert rise("planet_sun_side", "planet") > 6
    assert rise("sun", "sun") > 6
    # Thesis Table 7.2: the residual STD grows for the sun and planet (sun side) cracks.
    std = {c: out[c]["statistics"]["residual"]["std"] for c in CASES}
    assert std["sun"] > 2 * std["healthy"] and std["planet_sun_side"] > 1.2 * std["healthy"]


def test_report_section_and_rerender(result):
    md = result.report_md.read_text()
    assert "### torsional signal, uniform support (synthetic stage)" in md
    assert "RMS spectrum at the fault orders" in md
    figs = {p.name for p in (result.out_dir / "figures").glob("diagnostics_*.png")}
    assert figs == {
        "diagnostics_synthetic_uniform_support_torsional.png",
        "diagnostics_synthetic_uniform_support_torsional_wvd.png",
    }


def test_numbers_are_in_the_results(result):
    key = "diagnostics.synthetic.planet_sun_side.torsional.residual.kurtosis"
    assert result[key] == _out(result, "planet_sun_side")["statistics"]["residual"]["kurtosis"]
