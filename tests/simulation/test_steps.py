from __future__ import annotations

import numpy as np
import pytest

from bipedevo.simulation import steps

DT = 0.005


def _times(n: int) -> np.ndarray:
    return DT * np.arange(1, n + 1)


def test_touchdowns_skip_bounces_and_steps_alternate() -> None:
    n = 60
    contact = np.zeros((n, 2), bool)
    contact[:, 0] = True  # the left foot stands throughout...
    contact[10:12, 0] = False  # ...apart from a 10 ms bounce: no touchdown
    contact[20:, 1] = True  # the right foot, in the air since t = 0, lands at step 20
    contact[30:, 1] = False
    contact[40:, 1] = True  # and lands again after 50 ms: a touchdown, but no new step
    x = np.zeros((n, 2))
    x[:, 1] = 0.1
    ev = steps.touchdowns(contact, x, _times(n), support=0, min_swing_time=0.03)
    assert ev[:, 1].tolist() == [1.0, 1.0]
    np.testing.assert_allclose(ev[:, 0], [21 * DT, 41 * DT])
    lengths = steps.steps(ev, x, _times(n), support=0)
    np.testing.assert_allclose(lengths, [0.1])  # the second landing repeats the right foot


def test_alternating_walk_gives_one_step_per_landing() -> None:
    n = 100
    contact = np.zeros((n, 2), bool)
    x = np.zeros((n, 2))
    # left stands first; then right, left, right, left take turns every 20 steps
    for k, (start, foot) in enumerate([(0, 0), (20, 1), (40, 0), (60, 1), (80, 0)]):
        contact[start : start + 20, foot] = True
        if start:
            contact[start : start + 2, 1 - foot] = True  # a short double support
        x[start:, foot] = 0.05 * (k + 1)
    ev = steps.touchdowns(contact, x, _times(n), support=0, min_swing_time=0.03)
    assert ev[:, 1].tolist() == [1, 0, 1, 0]
    lengths = steps.steps(ev, x, _times(n), support=0)
    assert len(lengths) == 4
    assert (lengths > 0).all()


def test_a_split_stance_stepping_in_place_takes_long_absolute_steps_and_signed_ones_that_cancel() -> None:
    # the left foot stays 0.2 m ahead; each foot lifts and lands in place in turn (studies/LOG.md)
    n = 100
    contact = np.ones((n, 2), bool)
    for start in range(10, n - 10, 40):
        contact[start : start + 25, 1] = False  # the right foot lifts and lands where it was
        contact[start + 20 : start + 45, 0] = False  # then the left
    contact[:, 1][85:] = True
    x = np.zeros((n, 2))
    x[:, 0] = 0.2
    ev = steps.touchdowns(contact, x, _times(n), support=-1, min_swing_time=0.03)
    lengths = steps.steps(ev, x, _times(n), support=-1)
    lead = steps.steps(ev, x, _times(n), support=-1, signed=True)
    assert len(lengths) >= 3
    np.testing.assert_allclose(lengths, 0.2)
    np.testing.assert_allclose(np.abs(lead), 0.2)
    assert set(np.sign(lead)) == {-1.0, 1.0}  # the right foot lands behind the left, the left ahead
    # a robot going the other way (toward -x) leads with the other foot
    np.testing.assert_allclose(steps.steps(ev, x, _times(n), support=-1, signed=True, direction=-0.3), -lead)


def test_a_walker_lands_each_foot_ahead_so_its_signed_steps_are_its_absolute_ones() -> None:
    from dataclasses import replace

    from bipedevo import config
    from bipedevo.config import ConfigError, SimConfig
    from bipedevo.interop.robot import load_robot
    from bipedevo.store import run_id
    from tests.helpers import tiny

    robot = load_robot("example")
    absolute = robot.rollout().step_lengths[0]
    signed = robot.rollout(sim=replace(robot.sim, step_length="signed")).step_lengths[0]
    assert len(absolute) == 24
    np.testing.assert_array_equal(signed, absolute)
    # version 1's default leaves every earlier run's id as it was; the other value is another experiment
    v2 = tiny()
    cfg = replace(v2, version=1, sim=replace(v2.sim, step_length="absolute"))
    assert run_id(cfg) == run_id(replace(cfg, sim=replace(cfg.sim, step_length="absolute")))
    assert run_id(cfg) != run_id(replace(cfg, sim=replace(cfg.sim, step_length="signed")))
    with pytest.raises(ConfigError, match="step_length"):
        config.from_dict(SimConfig, {"step_length": "backwards"}, "sim")
