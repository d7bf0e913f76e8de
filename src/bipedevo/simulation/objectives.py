"""The paper's objectives (eq. 4-6), computed by name from a rollout's quantities.

All three are maximised. A numerically failed simulation (Status.UNSTABLE) is
not a measurement of a gait: it gets FAILED_OBJECTIVES, stated here and only
here. Robots that fell or left the floor keep the objectives of what they did
until then, as in the paper, where such a robot's simulation simply ends
(robust evaluation's `falls = "scaled"` departs from it: scaled_by_time_up).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from bipedevo.simulation.results import RolloutResult
from bipedevo.simulation.status import Status

# the worst value each objective takes for a valid robot (distance 0, efficiency -> 0),
# and a movability of 0, that of a robot that makes no second step
FAILED_OBJECTIVES = {"distance": 0.0, "efficiency": 0.0, "movability": 0.0}
NAMES = ("distance", "efficiency", "movability")


def f_distance(distance: np.ndarray) -> np.ndarray:
    """Eq. 4: l_g, the distance of the centre of mass from its start, m."""
    return np.asarray(distance, float)


def f_efficiency(torque_integral: np.ndarray) -> np.ndarray:
    """Eq. 5: 10 / (1 + integral of sum_i |tau_i| dt)."""
    return 10.0 / (1.0 + np.asarray(torque_integral, float))


def f_movability(step_lengths: Sequence[np.ndarray]) -> np.ndarray:
    """Eq. 6: sum over k >= 1 of (step_0 - |step_k - step_0|); 0 with fewer than two steps."""
    out = np.zeros(len(step_lengths))
    for i, s in enumerate(step_lengths):
        s = np.asarray(s, float)
        if s.size >= 2:
            out[i] = float(np.sum(s[0] - np.abs(s[1:] - s[0])))
    return out


def evaluate(result: RolloutResult) -> dict[str, np.ndarray]:
    """All objectives by name, with failed simulations given FAILED_OBJECTIVES."""
    values = {
        "distance": f_distance(result.distance),
        "efficiency": f_efficiency(result.torque_integral),
        "movability": f_movability(result.step_lengths),
    }
    failed = np.array([Status(int(s)).failed for s in result.status])
    for name, value in FAILED_OBJECTIVES.items():
        values[name] = np.where(failed, value, values[name])
    return values


def scaled_by_time_up(
    values: dict[str, np.ndarray], result: RolloutResult, episode_seconds: float
) -> dict[str, np.ndarray]:
    """Phase 2's objectives (efficiency, movability) times the fraction of the episode each robot
    stayed up: 1 for a robot that ran the whole episode, end_time / episode for one that fell or
    left the floor (the curriculum plan's, a departure from eq. 5-6). Distance, phase 1's
    objective, already counts a fall."""
    whole = np.asarray(result.status) == int(Status.TIME_LIMIT)
    up = np.where(whole, 1.0, np.clip(np.asarray(result.end_time, float) / episode_seconds, 0.0, 1.0))
    return {**values, "efficiency": values["efficiency"] * up, "movability": values["movability"] * up}


def cost_of_transport(
    abs_work: np.ndarray, mass: np.ndarray, distance: np.ndarray, gravity: float = 9.81
) -> np.ndarray:
    """Mechanical cost of transport: |work| / (m g d); infinite for a robot that went nowhere."""
    with np.errstate(divide="ignore", invalid="ignore"):
        cot = np.asarray(abs_work, float) / (np.asarray(mass, float) * gravity * np.asarray(distance, float))
    return np.where(np.asarray(distance) > 0, cot, np.inf)
