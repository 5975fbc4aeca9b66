"""Every invalid study in tests/study_corpus gives one clear message naming the key
and the reason (first line of each file: ``# expect: KEY | REASON``), exits with
status 2 and writes nothing: no output folder, no cache entry."""

from pathlib import Path

import pytest

from oxgear.cli import main

CORPUS = sorted((Path(__file__).parent / "study_corpus").glob("*.toml"))


def _expected(path: Path) -> tuple[str, str]:
    head = path.read_text().splitlines()[0]
    key, reason = head.removeprefix("# expect:").split("|")
    return key.strip(), reason.strip()


def test_the_corpus_is_there():
    assert len(CORPUS) >= 20


@pytest.mark.parametrize("path", CORPUS, ids=[p.stem for p in CORPUS])
def test_invalid_study_names_the_key_and_writes_nothing(path, tmp_path, capsys):
    key, reason = _expected(path)
    out, cache = tmp_path / "out", tmp_path / "cache"
    rc = main(["run", str(path), "--out", str(out), "--cache", str(cache), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2
    assert len(err) == 1, err
    prefix = f"oxgear: error: {path}: {key}"
    assert err[0].startswith(prefix), err[0]
    assert reason in err[0], err[0]
    assert not out.exists() and not cache.exists()
    assert list(tmp_path.iterdir()) == []
