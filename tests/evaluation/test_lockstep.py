"""A sweep's table: each seat evaluates under its own run's config (or one phase's), and
gets what its run alone would get."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from bipedevo.evaluation import plan
from bipedevo.evaluation.evaluators import LocalEvaluator
from bipedevo.evaluation.lockstep import Lockstep
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.simulation import objectives
from tests.helpers import tiny


def test_a_seat_evaluates_its_phase_1_nominal_and_refuses_another_runs_config() -> None:
    cfg = tiny(robustness={"episodes": 2, "factors": "one", "phase1": False})
    bits = Blueprint(cfg).layout.random(6, np.random.default_rng(1))
    seat = Lockstep(LocalEvaluator(cfg, 1), [cfg]).seat(0)
    distances = []
    for under in (cfg, plan.evaluated_in(cfg, 1)):
        got, alone = seat.evaluate(bits, under), LocalEvaluator(under, 1).evaluate(bits)
        for name in objectives.NAMES:
            assert np.array_equal(got.objectives[name], alone.objectives[name])
        distances.append(got.objectives["distance"])
    assert not np.array_equal(*distances)  # the seat simulated under the config it was given
    assert plan.evaluated_in(cfg, 1).robustness.episodes == 0 and plan.evaluated_in(cfg, 2) is cfg
    with pytest.raises(ValueError, match="its own run's config"):
        seat.evaluate(bits, dataclasses.replace(cfg, seed=cfg.seed + 1))


def test_a_seat_evaluates_each_generation_s_draw_of_a_redrawn_run_and_no_other_draw() -> None:
    cfg = tiny(robustness={"episodes": 2, "factors": "one", "redraw": "generation"})
    bits = Blueprint(cfg).layout.random(4, np.random.default_rng(3))
    seat = Lockstep(LocalEvaluator(cfg, 1), [cfg]).seat(0)
    for under in (plan.evaluated_in(cfg, 1, 2), plan.evaluated_in(cfg, 2, 0)):
        got, alone = seat.evaluate(bits, under), LocalEvaluator(under, 1).evaluate(bits)
        for name in objectives.NAMES:
            assert np.array_equal(got.objectives[name], alone.objectives[name])
    other_run = tiny(robustness={"episodes": 2, "factors": "one", "redraw": "generation"}, seed=cfg.seed + 1)
    with pytest.raises(ValueError, match="its own run's config"):
        seat.evaluate(bits, plan.evaluated_in(other_run, 1, 2))


def test_a_seat_evaluates_phase_1_s_push_episodes_as_a_run_alone_does() -> None:
    robust = {"episodes": 2, "factors": "one", "phase1": False, "floor_step": 0.005, "push": 0.07}
    pushes = {**robust, "phase1_floor_steps": 1, "phase1_push_episodes": 2, "push_window": [0.1, 0.6]}
    cfg = tiny(robustness={**pushes, "redraw": "phase1"})
    bits = Blueprint(cfg).layout.random(4, np.random.default_rng(5))
    seat = Lockstep(LocalEvaluator(cfg, 1), [cfg]).seat(0)
    under = plan.evaluated_in(cfg, 1, 1)
    assert under.robustness.perturbed_episodes == 3
    got, alone = seat.evaluate(bits, under), LocalEvaluator(under, 1).evaluate(bits)
    for name in objectives.NAMES:
        assert np.array_equal(got.objectives[name], alone.objectives[name])
    floor_only = plan.evaluated_in(
        tiny(robustness={**robust, "phase1_floor_steps": 1, "redraw": "phase1"}), 1, 1
    )
    assert not np.array_equal(
        got.objectives["distance"], LocalEvaluator(floor_only, 1).evaluate(bits).objectives["distance"]
    )
