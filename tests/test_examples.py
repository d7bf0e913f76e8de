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


def test_reference_feedback_walker_walks_the_default_model_b() -> None:
    """Model B as built is walkable: a change that makes the body unwalkable fails here.

    The walker is examples/feedback_walker_b.py (SIMBICON's structure, fixed gains),
    not one of the paper's controllers.
    """
    namespace = runpy.run_path(str(EXAMPLES / "feedback_walker_b.py"))
    result = namespace["walk"](namespace["WalkerGains"]().vector(), trace=True)
    steps = result.step_lengths[0]
    assert result.reason[0] == "episode time limit"  # on its feet for the whole 5 s
    assert len(steps) >= 12  # alternating steps (measured: 19)
    assert result.distance[0] > 1.2  # m (measured: 1.85)
    pitch = result.trace.qpos[0][:, 2]
    assert abs(pitch).max() < 0.2  # the trunk stays upright (measured: within 0.07 rad)
    assert abs(result.trace.torque[0]).max() <= 2.0  # within model B's torque limit
