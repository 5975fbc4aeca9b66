"""Subprocess-isolated fuzzing of the public API (harness and catalogue in
tests/fuzz_api.py).

Every call of the catalogue, with hostile values in its slots, must return finite
results or raise an ``oxgear.OxgearError`` whose message names the parameter; a crash
or a hang of the worker process is counted, not fatal to pytest. The CI run makes
``OXGEAR_FUZZ_CALLS`` calls (default 3000, about two minutes on two cores); a deep run
sets it to 10000 or more. ``OXGEAR_FUZZ_JSON`` keeps the summary as JSON.
"""

import json
import os

from fuzz_api import DEFAULT_CALLS, SELFTEST, format_condensed, format_summary, fuzz

N_CALLS = int(os.environ.get("OXGEAR_FUZZ_CALLS") or DEFAULT_CALLS)


def test_the_harness_counts_every_outcome_class():
    """Entries that crash, hang, raise, return NaN or refuse on purpose are each
    classified as such, and the run survives them."""
    s = fuzz(len(SELFTEST) * 2, workers=2, timeout=5.0, entries=list(SELFTEST), progress=False)
    per = s["per_entry"]
    assert per["_selftest.crash"].get("crash") == 2
    assert per["_selftest.hang"].get("hang") == 2
    assert per["_selftest.raw"].get("raw_exception") == 2
    assert per["_selftest.harness"].get("harness_error") == 2
    assert per["_selftest.nonfinite"].get("nonfinite") == 2
    assert per["_selftest.named"].get("oxgear_error") == 2
    assert "unnamed" not in per["_selftest.named"]
    assert per["_selftest.unnamed"].get("unnamed") == 2
    assert s["calls"] == len(SELFTEST) * 2 and not s["baseline_failures"]


def test_public_api_fuzz(tmp_path):
    """The catalogue under hostile values: no crash, hang, raw exception or non-finite
    result, and every oxgear error names the parameter (the failure lists each
    defect once, with a replay command)."""
    s = fuzz(N_CALLS, workers=2)
    print(format_summary(s))
    path = os.environ.get("OXGEAR_FUZZ_JSON") or tmp_path / "fuzz-api-summary.json"
    with open(path, "w") as f:
        json.dump(s, f, indent=1, default=str)

    assert not s["baseline_failures"], f"baselines that fail: {s['baseline_failures']}"
    assert s["calls"] >= 0.95 * N_CALLS
    problems = []
    for outcome in (
        "harness_error",
        "crash",
        "hang",
        "raw_exception",
        "nonfinite",
        "oxgear_error_unnamed",
    ):
        defects = [d for d in s["defects"] if d["outcome"] == outcome]
        if defects:
            problems.append(f"{outcome}: {sum(d['count'] for d in defects)} call(s)")
            problems += [f"  {d['target']}: {format_condensed(d)}" for d in defects]
    assert not problems, "\n".join(problems)
