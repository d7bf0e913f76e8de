"""Long runs, outside the default test run: python -m pytest -m slow."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from bipedevo import config
from bipedevo.interop.export import export, replay
from bipedevo.report import write_report
from bipedevo.runner import run

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("preset", ["quick", "quick-oscillator"])
def test_a_quick_preset_end_to_end(preset: str, tmp_path: Path) -> None:
    summary = run(config.load(preset=preset), tmp_path / "r")
    assert summary["front"] and summary["preferred"] is not None
    assert summary["evaluations"] == 100 * 100 + 100 * 40 - 2 * 99  # elites are not re-evaluated
    if preset == "quick":  # model A walks out of phase 1 (issue 4; seed 0: 24 alternating steps)
        best = summary["phase1_best"]
        assert best["n_steps"] >= 4 and best["status"] == "time_limit"
    folder = export(tmp_path / "r", tmp_path / "x")
    expected = json.loads((folder / "controller.json").read_text())["expected"]
    got = replay(folder)
    assert got["efficiency"] == expected["efficiency"] and got["movability"] == expected["movability"]
    html = write_report(tmp_path / "r").read_text()
    assert "Final front" in html
