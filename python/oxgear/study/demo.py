"""The built-in thesis study (``oxgear demo``): :func:`oxgear.study.run` on the
default study definition, whose every default is the thesis's value (see
:mod:`oxgear.study.config`)."""

from __future__ import annotations

from pathlib import Path

from .config import StudyConfig
from .runner import run


def run_demo(out_dir: str | Path = "oxgear-demo", progress: bool = True, cache=None) -> Path:
    """Runs the built-in thesis study into ``out_dir``; returns the path of the HTML
    report."""
    result = run(StudyConfig.default(), out_dir, cache=cache, progress=progress)
    if progress:
        print(f"report written to {result.report_html}")
    return result.report_html
