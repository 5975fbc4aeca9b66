"""The reduced thesis study end to end: the output folder, the report's key numbers
(thesis values where it gives them), legible figures, the warm cache, re-rendering
and the atomic output folder."""

import json
import re

import pytest

import oxgear.study as st
from oxgear.cli import main

REDUCED = {"stiffness.positions_per_cycle": 24, "spur_pair.center_distance_offsets": [0.0, 1.07e-3]}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("study")
    cfg = st.StudyConfig.default().with_values(REDUCED)
    return st.run(cfg, tmp / "out", cache=tmp / "cache"), tmp


def test_output_folder(study):
    r, _ = study
    names = {p.name for p in r.out_dir.iterdir()}
    assert names == {"report.md", "report.html", "figures", "data", "study.toml", "results.json"}
    assert st.StudyConfig.from_toml(r.out_dir / "study.toml") == r.config
    assert json.loads((r.out_dir / "results.json").read_text())["numbers"] == r.numbers
    for stage in ("geometry", "stiffness", "phasing"):
        for u in r.stages[stage]["units"]:
            assert (r.out_dir / "data" / stage / u["id"] / "manifest.json").is_file()


def test_key_numbers(study):
    r, _ = study
    assert r["geometry.contact_ratio.sun_planet"] == pytest.approx(1.6388, abs=1e-4)
    assert r["geometry.carrier_speed"] == pytest.approx(27.6, abs=0.01)  # thesis Ch. 6
    assert r["geometry.sun_speed"] == pytest.approx(157.7, abs=0.05)
    assert r["geometry.mesh_frequency_hz"] == pytest.approx(434.9, abs=0.05)  # thesis eq. 7.5
    assert r["geometry.orders.sun_fault"] == pytest.approx(3 * 99 / 21)
    assert r["geometry.spur_pair.contact_ratio.offset_1.07mm"] == pytest.approx(1.4198, abs=1e-4)
    # The sun crack meets every planet 5 times in the first carrier revolution (thesis
    # "five times", 4.71 per revolution); a planet crack only its own planet, 3 times.
    assert r["phasing.sun.sun_planet.passages_per_rev"] == [5.0, 5.0, 5.0]
    assert r["phasing.planet_sun_side.sun_planet.passages_per_rev"] == [3.0, 0.0, 0.0]
    assert r["phasing.ring.planet_ring.first_passage_deg"] == pytest.approx([0.0, 240.0, 120.0])
    # A 5 mm crack costs a few per cent of stiffness (more on the smaller sun).
    loss = {
        c: r[f"stiffness.{m}.{c}.max_loss"]
        for m, c in [
            ("sun_planet", "sun"),
            ("sun_planet", "planet_sun_side"),
            ("planet_ring", "planet_ring_side"),
            ("planet_ring", "ring"),
        ]
    }
    assert all(0.01 < x < 0.2 for x in loss.values())
    assert loss["sun"] > loss["planet_sun_side"] > loss["ring"]


def test_report_reads_top_to_bottom(study):
    r, _ = study
    md = r.report_md.read_text()
    order = [
        "## What was simulated",
        "## What was found",
        "## Not in this build",
        "## Geometry and kinematics",
        "## Mesh stiffness",
        "## Diagnostics",
        "## Key numbers",
    ]
    pos = [md.index(h) for h in order]
    assert pos == sorted(pos)
    for heading in (
        "## Spur-pair dynamics",
        "## Planetary dynamics",
        "## Flexible ring and rim transducers",
        "## Planet and sun separation",
    ):
        assert heading in md
    assert "No stage in this build simulates a signal" not in md
    html = r.report_html.read_text()
    for src in re.findall(r"<img src='([^']+)'", html):
        assert (r.out_dir / src).is_file()


def test_figures_are_labelled(study):
    r, _ = study
    assert len(r.figures) >= 4
    for fig in r.figures:
        for ax in fig["axes"]:
            if ax["lines"] == 0 and not ax["xlabel"]:  # a drawing of the gears
                continue
            assert ax["xlabel"] and ax["ylabel"], (fig["file"], ax)
            assert re.search(r"\(.+\)|order", ax["xlabel"] + ax["ylabel"]), (fig["file"], ax)
            if ax["lines"] > 1:
                assert ax["legend"], (fig["file"], ax)


def test_warm_run_is_cached_and_identical(study):
    r, tmp = study
    again = st.run(r.config, None, cache=tmp / "cache")
    assert {u["status"] for s in again.stages.values() for u in s["units"]} == {"cached"}
    assert again.numbers == r.numbers
    # Cold and warm runs hand the same stored bytes to the output folder.
    cache = st.Cache(tmp / "cache")
    for name, s in again.stages.items():
        for u in s["units"]:
            for p in cache.folder(name, u["key"]).glob("*.np[yz]"):
                q = r.out_dir / "data" / name / u["id"] / p.name
                assert q.read_bytes() == p.read_bytes()


def test_report_command_renders_again(study, capsys):
    r, _ = study
    before = r.report_md.read_text()
    (r.out_dir / "report.md").unlink()
    assert main(["report", str(r.out_dir), "--quiet"]) == 0
    assert r.report_md.read_text() == before


def test_failure_leaves_no_partial_folder(tmp_path, monkeypatch):
    from oxgear.study import runner

    def boom(*a, **k):
        raise RuntimeError("disk full")

    monkeypatch.setattr(runner, "render_report", boom)
    cfg = st.StudyConfig.default().with_values(REDUCED | {"spur_pair.enabled": False})
    with pytest.raises(RuntimeError):
        st.run(cfg, tmp_path / "out", cache=tmp_path / "cache")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cache"]


def test_refuses_to_replace_a_foreign_folder(tmp_path):
    (tmp_path / "mine.txt").write_text("keep me")
    with pytest.raises(st.StudyConfigError.__mro__[1], match="not an oxgear output folder"):
        st.run(None, tmp_path, cache=False)
    assert (tmp_path / "mine.txt").read_text() == "keep me"
