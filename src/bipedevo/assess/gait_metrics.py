"""What a gait looks like, in the numbers a comparison of gaits uses (the paper's Fig. 7-8, 11-12).

From one traced rollout of one robot: its alternating steps, their length and
period, the speed, each foot's duty factor (the share of the episode it bears
weight), the share of double support, each actuated joint's range, and the
cost of transport. `bipedevo gait TARGET` prints them for a run's preferred
robot or an export; docs/results.md sets the network's walker on model A beside
the oscillator's on model B with them (claim 4).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from bipedevo.config import SimConfig
from bipedevo.evolution.objectives import cost_of_transport
from bipedevo.interop.robot import EvolvedRobot
from bipedevo.simulation.readout import actuated_joint_ids
from bipedevo.simulation.results import RolloutResult
from bipedevo.simulation.status import Status


def characterize(
    result: RolloutResult, sim: SimConfig, qpos_columns: list[int], i: int = 0
) -> dict[str, Any]:
    """Robot i's gait; result must carry a trace; qpos_columns are the actuated joints' qpos."""
    if result.trace is None:
        raise ValueError("characterize() needs a traced rollout (rollout(..., trace=True))")
    trace = result.trace
    steps_run = round(float(result.end_time[i]) / sim.control_dt)
    contact = trace.foot_contact[i, :steps_run]
    qpos = trace.qpos[i, :steps_run]
    lengths = np.asarray(result.step_lengths[i], float)
    events = np.asarray(result.touchdowns[i], float).reshape(-1, 3)
    # the alternating touchdowns, the ones eq. 6 counts: a foot after the other one
    alternating = [row for k, row in enumerate(events) if k == 0 or row[1] != events[k - 1][1]]
    times = np.array([row[0] for row in alternating])
    period = float(np.mean(np.diff(times))) if len(times) >= 2 else math.nan
    distance = float(result.distance[i])
    duration = float(result.end_time[i])
    both = contact[:, 0] & contact[:, 1]
    joints = {
        name: {
            "min_deg": float(np.degrees(qpos[:, col].min())) if steps_run else math.nan,
            "max_deg": float(np.degrees(qpos[:, col].max())) if steps_run else math.nan,
        }
        for name, col in zip(result.joints, qpos_columns, strict=True)
    }
    return {
        "status": Status(int(result.status[i])).label,
        "duration_s": duration,
        "distance_m": distance,
        "speed_m_s": distance / duration if duration > 0 else math.nan,
        "steps": len(lengths),
        "step_length_m": float(lengths.mean()) if len(lengths) else math.nan,
        "step_period_s": period,
        "duty_factor_left": float(contact[:, 0].mean()) if steps_run else math.nan,
        "duty_factor_right": float(contact[:, 1].mean()) if steps_run else math.nan,
        "double_support": float(both.mean()) if steps_run else math.nan,
        "joint_ranges": joints,
        "cost_of_transport": float(
            cost_of_transport(result.abs_work, result.mass, result.distance, sim.gravity)[i]
        ),
    }


def of_robot(robot: EvolvedRobot) -> dict[str, Any]:
    """The gait of an evolved robot (a run's individual or an export), from a traced replay."""
    model = robot.model()
    columns = [int(model.jnt_qposadr[j]) for j in actuated_joint_ids(model)]
    return characterize(robot.rollout(trace=True), robot.sim, columns)
