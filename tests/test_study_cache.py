"""The stage cache: content-addressed keys, write-once entries safe against racing
writers and crashes, damaged entries recomputed, interrupted runs resumed."""

import json
import threading
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import oxgear.study as st
from oxgear.study import cache as cache_mod
from oxgear.study import store
from oxgear.study.cache import Cache, code_fingerprint, unit_key
from oxgear.study.stages import stiffness as stiffness_stage

OUTPUTS = {"a": np.arange(5.0), "info": {"x": 0.1 + 0.2, "n": [1, 2]}}


def test_keys_depend_on_every_input():
    code = code_fingerprint(("oxgear.study.phasing",))
    k = unit_key("s", "1", code, {"a": 1.0}, {"in": "abc"})
    assert k == unit_key("s", "1", code, {"a": 1.0}, {"in": "abc"})
    others = [
        unit_key("t", "1", code, {"a": 1.0}, {"in": "abc"}),
        unit_key("s", "2", code, {"a": 1.0}, {"in": "abc"}),
        unit_key("s", "1", code_fingerprint(("oxgear.study.signals",)), {"a": 1.0}, {"in": "abc"}),
        unit_key("s", "1", code, {"a": 1.0 + 1e-15}, {"in": "abc"}),
        unit_key("s", "1", code, {"a": 1.0}, {"in": "abd"}),
    ]
    assert len({k, *others}) == 6


def test_store_and_load_round_trip_exactly(tmp_path):
    c = Cache(tmp_path)
    assert c.load("s", "k" * 64) is None
    c.store("s", "k" * 64, OUTPUTS, {"unit": "u"})
    back = c.load("s", "k" * 64)
    np.testing.assert_array_equal(back["a"], OUTPUTS["a"])
    assert back["info"] == {"x": 0.30000000000000004, "n": [1, 2]}


def _race(root, key, n):
    c = Cache(root)
    for _ in range(n):
        c.store("s", key, {"a": np.full(1000, 7.0)}, {"unit": "u"})
    return True


def test_racing_writers_leave_one_complete_entry(tmp_path):
    key = "f" * 64
    threads = [threading.Thread(target=_race, args=(tmp_path, key, 20)) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    with ProcessPoolExecutor(3) as ex:
        assert all(ex.map(_race, [tmp_path] * 3, [key] * 3, [20] * 3))
    parent = Cache(tmp_path).folder("s", key).parent
    assert [p.name for p in parent.iterdir()] == [key]  # no temporaries left
    np.testing.assert_array_equal(Cache(tmp_path).load("s", key)["a"], np.full(1000, 7.0))


def test_a_crash_while_writing_leaves_no_entry(tmp_path, monkeypatch):
    def crash(folder, outputs, manifest):
        (folder / "values.json").parent.mkdir(parents=True)
        (folder / "values.json").write_text("{")
        raise KeyboardInterrupt

    monkeypatch.setattr(cache_mod, "save_outputs", crash)
    c = Cache(tmp_path)
    with pytest.raises(KeyboardInterrupt):
        c.store("s", "e" * 64, OUTPUTS, {})
    assert c.load("s", "e" * 64) is None
    assert list(c.folder("s", "e" * 64).parent.iterdir()) == []


def test_a_damaged_entry_is_moved_aside_and_recomputed(tmp_path):
    c = Cache(tmp_path)
    key = "d" * 64
    c.store("s", key, OUTPUTS, {})
    (c.folder("s", key) / "values.json").write_text("not json")
    assert c.load("s", key) is None
    c.store("s", key, OUTPUTS, {})
    assert c.load("s", key)["info"]["n"] == [1, 2]
    assert c.clear_temporaries() == 1  # the damaged copy


def test_outputs_must_be_results_arrays_or_json(tmp_path):
    with pytest.raises(
        TypeError, match="output 'f' is a builtin_function_or_method: a stage output must be"
    ):
        store.save_outputs(tmp_path / "x", {"f": len}, {})


def _small(**changes):
    base = {
        "spur_pair.enabled": False,
        "dynamics.enabled": False,
        "cracks.cases": ["healthy", "sun", "ring"],
    }
    return st.StudyConfig.default().with_values(base | changes)


def test_rerun_is_served_from_the_cache(tmp_path):
    cfg = _small()
    r1 = st.run(cfg, None, cache=tmp_path)
    r2 = st.run(cfg, None, cache=tmp_path)
    assert {u["status"] for s in r1.stages.values() for u in s["units"]} == {"computed"}
    assert {u["status"] for s in r2.stages.values() for u in s["units"]} == {"cached"}
    assert r1.numbers == r2.numbers
    # A longer crack recomputes only the cracked curves and what depends on them.
    r3 = st.run(cfg.with_value("cracks.length", 3e-3), None, cache=tmp_path)
    status = {(n, u["id"]): u["status"] for n, s in r3.stages.items() for u in s["units"]}
    assert status[("stiffness", "sun_planet/healthy")] == "cached"
    assert status[("stiffness", "sun_planet/sun")] == "computed"
    assert status[("phasing", "healthy")] == "cached"
    assert status[("phasing", "sun")] == "computed"


def test_an_interrupted_run_resumes_from_the_cache(tmp_path):
    calls = []
    real = stiffness_stage.compute

    def flaky(unit, inputs):
        calls.append(unit.id)
        if len(calls) == 3:
            raise KeyboardInterrupt  # Ctrl-C during the third curve
        return real(unit, inputs)

    stage = stiffness_stage.STIFFNESS
    patched = st.Stage(**{**stage.__dict__, "compute": flaky})
    from oxgear.study.stages import DEFAULT_STAGES

    pipe = st.Pipeline([patched if s.name == "stiffness" else s for s in DEFAULT_STAGES])
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        st.run(_small(), out, cache=tmp_path / "c", pipeline=pipe)
    assert not out.exists() and not any(p.name.startswith(".out") for p in tmp_path.iterdir())
    r = st.run(_small(), out, cache=tmp_path / "c", pipeline=pipe)
    status = [u["status"] for u in r.stages["stiffness"]["units"]]
    assert status[:2] == ["cached", "cached"] and set(status[2:]) == {"computed"}
    assert json.loads((out / "results.json").read_text())["numbers"] == r.numbers
