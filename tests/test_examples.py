"""The examples run, and say what they claim."""

from __future__ import annotations

import runpy
from pathlib import Path

import numpy as np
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
    assert len(steps) >= 12  # alternating steps (measured: 16)
    assert result.distance[0] > 1.2  # m (measured: 1.77)
    pitch = result.trace.qpos[0][:, 2]
    assert abs(pitch).max() < 0.2  # the trunk stays upright (measured: within 0.08 rad)
    assert abs(result.trace.torque[0]).max() <= 2.0  # within model B's torque limit


def test_reference_walker_walks_the_default_model_c() -> None:
    """Model C as built is walkable, at its timestep and at half of it: a change that makes the 3-D
    body unwalkable fails here. The walker is examples/feedback_walker_c.py (the phase pattern
    generator with constants found once by CMA-ES, fixed)."""
    namespace = runpy.run_path(str(EXAMPLES / "feedback_walker_c.py"))
    for divisor in (1, 2):
        result = namespace["walk"](divisor, trace=True)
        steps = result.step_lengths[0]
        assert result.reason[0] == "episode time limit"  # on its feet for the whole 10 s
        assert len(steps) >= 10  # alternating steps (measured: 36 and 34)
        assert result.com_end[0] - result.com_start[0] > 0.5  # m forward (measured: 1.38, 1.39)
        assert abs(result.lateral[0]) < 0.2  # m sideways (measured: 0.02, 0.03)
        assert result.distance[0] > 0.5
        torque = np.abs(result.trace.torque[0])
        assert torque.max() <= 2.0  # within the servos' stall torque (measured: 1.23 N·m at most)


def test_the_api_tour_runs_and_its_figures_agree_with_the_run(tmp_path: Path) -> None:
    import json

    import bipedevo

    namespace = runpy.run_path(str(EXAMPLES / "api_tour.py"))
    out = namespace["tour"](tmp_path / "tour")
    run = out["run"]
    summary = json.loads((tmp_path / "tour" / "summary.json").read_text())
    assert run.preferred.id == "{phase}:{generation}:{idx}".format(**summary["preferred"])
    assert run.preferred.distance == summary["preferred"]["distance"]
    assert len(out["history"]) == run.config.phase1.generations + run.config.phase2.generations
    assert out["trace"].distance == run.preferred.distance  # replay agrees with the stored row
    gait = run.preferred.gait()
    assert gait["steps"] == run.preferred.n_steps and gait["distance_m"] == run.preferred.distance
    robust = run.preferred.robustness()
    assert robust["nominal"]["steps"] == run.preferred.n_steps and 0.0 <= robust["score"] <= 1.0
    page = run.preferred.report(tmp_path / "robot-report")
    assert run.preferred.id in page.read_text()
    assert run.preferred.export(tmp_path / "robot").joinpath("robot.xml").exists()
    again = bipedevo.evaluate(run.config, out["bits"][None, :])
    assert again.distance[0] == out["search_best"]  # the simulator is deterministic


def test_the_own_optimiser_examples_search_the_simulator() -> None:
    """examples/own_optimiser.py: an ask/tell loop, CMA-ES and pymoo's NSGA-II on bipedevo.evaluate."""
    namespace = runpy.run_path(str(EXAMPLES / "own_optimiser.py"))
    for search in ("ask_tell", "cma_es"):
        best = namespace[search](generations=3)
        assert len(best) == 3 and all(0.0 < d < 2.0 for d in best)  # a second's walk: under 2 m
    result = namespace["nsga2"](generations=2, population=12)
    front = -np.atleast_2d(result.F)
    assert front.shape[1] == 2 and ((front[:, 0] > 0) & (front[:, 0] <= 10.0)).all()  # eq. 5's range
    assert (front[:, 1] >= 0).all()
