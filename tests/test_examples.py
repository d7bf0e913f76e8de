"""The examples run, and say what they claim."""

from __future__ import annotations

import runpy
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_custom_body_example(capsys: pytest.CaptureFixture[str]) -> None:
    namespace = runpy.run_path(str(EXAMPLES / "custom_body.py"))
    values = namespace["main"]()
    out = capsys.readouterr().out
    assert out.count("shank") == 3  # one line per body
    assert len(values["distance"]) == 3
    assert all(0 < e <= 10 for e in values["efficiency"])
