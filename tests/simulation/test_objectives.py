from __future__ import annotations

import numpy as np
import pytest

from bipedevo.simulation import objectives
from bipedevo.simulation.results import RolloutResult
from bipedevo.simulation.status import Status


def test_eq5_efficiency_by_hand() -> None:
    np.testing.assert_allclose(objectives.f_efficiency(np.array([0.0, 1.0, 4.0, 9.0])), [10.0, 5.0, 2.0, 1.0])


def test_eq6_movability_by_hand() -> None:
    steps = [np.array([0.1, 0.12, 0.08, 0.1]), np.array([0.1]), np.array([]), np.array([0.05, 0.2])]
    # (0.1 - 0.02) + (0.1 - 0.02) + (0.1 - 0) = 0.26; one step or none: 0; a step
    # three times the first: 0.05 - 0.15 = -0.1
    np.testing.assert_allclose(objectives.f_movability(steps), [0.26, 0.0, 0.0, -0.1])


def _result(status: list[Status]) -> RolloutResult:
    n = len(status)
    return RolloutResult(
        status=np.array(status, np.int8),
        reason=[""] * n,
        end_time=np.ones(n),
        com_start=np.zeros(n),
        com_end=np.array([0.5, -0.3, 2.0][:n]),
        torque_integral=np.array([1.0, 3.0, 0.0][:n]),
        joint_torque_integral=np.zeros((n, 3)),
        abs_work=np.ones(n),
        mass=np.ones(n),
        touchdowns=[np.zeros((0, 3))] * n,
        step_lengths=[np.array([0.1, 0.1, 0.1])] * n,
    )


def test_objectives_by_name_and_failures_in_one_place() -> None:
    values = objectives.evaluate(_result([Status.TIME_LIMIT, Status.FELL, Status.UNSTABLE]))
    np.testing.assert_allclose(values["distance"], [0.5, 0.3, 0.0])
    np.testing.assert_allclose(values["efficiency"], [5.0, 2.5, 0.0])
    np.testing.assert_allclose(values["movability"], [0.2, 0.2, 0.0])
    assert values["efficiency"][2] == objectives.FAILED_OBJECTIVES["efficiency"]


def test_cost_of_transport() -> None:
    cot = objectives.cost_of_transport(np.array([1.0, 1.0]), np.array([0.5, 0.5]), np.array([2.0, 0.0]), 10.0)
    assert cot[0] == pytest.approx(0.1) and np.isinf(cot[1])
