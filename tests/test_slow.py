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
    # both bodies walk out of phase 1 on seed 0 (on the presets' hard floor, model A: 21 alternating
    # steps, 2.67 m; model B with the presets' oscillator: 26 steps, 7.02 m), and so do the preferred
    best, preferred = summary["phase1_best"], summary["preferred"]
    assert best["n_steps"] >= 8 and best["status"] == "time_limit"
    assert preferred["n_steps"] >= 8 and preferred["status"] == "time_limit"
    folder = export(tmp_path / "r", tmp_path / "x")
    expected = json.loads((folder / "controller.json").read_text())["expected"]
    got = replay(folder)
    assert got["efficiency"] == expected["efficiency"] and got["movability"] == expected["movability"]
    html = write_report(tmp_path / "r").read_text()
    assert "Final front" in html
