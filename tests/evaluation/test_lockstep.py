"""A sweep's table: each seat evaluates its own run's robots on its run's episodes (one phase's,
one generation's), and gets what its run alone would get."""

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

CURRICULUM = {"plan": "curriculum-v1", "episodes": 2, "ranges": {"floor_step": 0.005, "push": 0.07}}


def test_a_seat_evaluates_each_phase_s_episodes_as_a_run_alone_does() -> None:
    cfg = tiny(robustness=CURRICULUM)  # 4 phase-1 generations: the pushes from generation 2 on
    bits = Blueprint(cfg).layout.random(6, np.random.default_rng(1))
    seat = Lockstep(LocalEvaluator(cfg, 1), [cfg]).seat(0)
    distances = []
    unders = (plan.episodes(cfg, 1, 1), plan.episodes(cfg, 1, 2), plan.episodes(cfg, 2, 0))
    assert [u.perturbed_episodes for u in unders] == [1, 5, 8]
    for under in unders:
        got, alone = (
            seat.evaluate(bits, episodes=under),
            LocalEvaluator(cfg, 1).evaluate(bits, episodes=under),
        )
        for name in objectives.NAMES:
            assert np.array_equal(got.objectives[name], alone.objectives[name])
        distances.append(got.objectives["distance"])
    # the seat simulated the episodes it was given: the pushes of generation 2 on change them
    assert not np.array_equal(distances[0], distances[1])


def test_a_seat_refuses_another_run_s_config_and_episodes_its_run_never_sees() -> None:
    cfg = tiny(robustness=CURRICULUM)
    bits = Blueprint(cfg).layout.random(4, np.random.default_rng(3))
    seat = Lockstep(LocalEvaluator(cfg, 1), [cfg]).seat(0)
    with pytest.raises(ValueError, match="its own episodes only"):
        seat.evaluate(bits, dataclasses.replace(cfg, seed=cfg.seed + 1))
    with pytest.raises(ValueError, match="its own episodes only"):
        seat.evaluate(bits, episodes=dataclasses.replace(plan.final(cfg), episodes=5))
    # another generation's draw of the same phase is the run's own
    seat.evaluate(bits, episodes=plan.episodes(cfg, 1, 3))
