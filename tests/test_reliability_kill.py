"""Nothing lost (issue 12): a study killed with SIGKILL (no clean-up runs at all) in the
middle of its stiffness stage resumes from the cache — finished units are not
recomputed, no partial output folder or cache entry is ever read — and gives the same
numbers as a run that was never interrupted."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import oxgear.study as st

# The child runs a small study whose stiffness units each take at least 0.4 s, so the
# parent can kill it after the first unit is committed and before the last.
_CHILD = """
    import sys, time
    import oxgear.study as st
    from oxgear.study.stages import DEFAULT_STAGES
    from oxgear.study.stages import stiffness as stiffness_stage

    real = stiffness_stage.compute

    def slow(unit, inputs):
        out = real(unit, inputs)
        time.sleep(0.4)
        return out

    stage = stiffness_stage.STIFFNESS
    patched = st.Stage(**{**stage.__dict__, "compute": slow})
    pipe = st.Pipeline([patched if s.name == "stiffness" else s for s in DEFAULT_STAGES])
    cfg = st.StudyConfig.default().with_values(
        {"spur_pair.enabled": False, "cracks.cases": ["healthy", "sun", "ring"]}
    )
    r = st.run(cfg, sys.argv[1], cache=sys.argv[2], pipeline=pipe)
    print(json.dumps([u["status"] for u in r.stages["stiffness"]["units"]]))
"""


def _child(out: Path, cache: Path) -> subprocess.Popen:
    code = "import json\n" + textwrap.dedent(_CHILD)
    return subprocess.Popen(
        [sys.executable, "-c", code, str(out), str(cache)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _entries(cache: Path) -> list[Path]:
    return sorted(p.parent for p in (cache / "stiffness").glob("*/*/manifest.json"))


def test_a_killed_study_resumes_from_the_cache_with_the_same_numbers(tmp_path):
    out, cache = tmp_path / "out", tmp_path / "cache"
    child = _child(out, cache)
    deadline = time.monotonic() + 240
    while not _entries(cache):
        assert child.poll() is None, f"finished before it could be killed: {child.stderr.read()}"
        assert time.monotonic() < deadline, "no stiffness unit was committed in 240 s"
        time.sleep(0.05)
    os.kill(child.pid, signal.SIGKILL)
    child.wait()
    assert child.returncode == -signal.SIGKILL
    committed = _entries(cache)
    assert committed
    # Killed mid-stage: no output folder was published.
    assert not out.exists()

    resumed = _child(out, cache)
    stdout, stderr = resumed.communicate(timeout=600)
    assert resumed.returncode == 0, stderr
    status = json.loads(stdout.strip().splitlines()[-1])
    # Every unit committed before the kill is served from the cache, the rest computed.
    assert status.count("cached") >= len(committed) >= 1
    assert "computed" in status
    numbers = json.loads((out / "results.json").read_text())["numbers"]

    # The same study, never interrupted, in a fresh cache.
    cfg = st.StudyConfig.default().with_values(
        {"spur_pair.enabled": False, "cracks.cases": ["healthy", "sun", "ring"]}
    )
    clean = st.run(cfg, None, cache=tmp_path / "clean")
    assert numbers == json.loads(json.dumps(clean.numbers))
