"""What a gait looks like, in the numbers a comparison of gaits uses (the paper's Fig. 7-8, 11-12).

From one traced rollout of one robot: its alternating steps, their length and
period, the speed and its Froude number, each foot's duty factor (the share of
the episode it bears weight), the share of double support, each actuated
joint's range, its peak torque and speed, the cost of transport, how much of
its way a foot drags along the floor, and a 3-D body's sideways drift and sway. `bipedevo gait
TARGET` prints them for a run's preferred robot or an export; studies/LOG.md
sets the network's walker on model A beside the oscillator's on model B with
them (claim 4), and finds with the last why walkers fail a floor step.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from bipedevo.config import SimConfig
from bipedevo.interop.robot import EvolvedRobot
from bipedevo.simulation.morphology import FOOT_GEOMS
from bipedevo.simulation.objectives import cost_of_transport
from bipedevo.simulation.readout import actuated_joint_ids
from bipedevo.simulation.results import RolloutResult
from bipedevo.simulation.status import Status


def characterize(
    result: RolloutResult,
    sim: SimConfig,
    qpos_columns: list[int],
    i: int = 0,
    leg_length: float = 0.28,
    spatial: bool = False,
) -> dict[str, Any]:
    """Robot i's gait; result must carry a trace; qpos_columns are the actuated joints' qpos. The
    Froude number v^2 / (g l) is the speed's over the leg of length leg_length (so that legs of
    other lengths compare); a 3-D body (spatial) adds its sideways drift and the sway of its
    hips about it."""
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
    speed = distance / duration if duration > 0 else math.nan
    g = sim.physics.gravity
    rates = np.diff(qpos[:, qpos_columns], axis=0) / sim.control_dt if steps_run > 1 else np.zeros((0, 1))
    torque = np.abs(trace.torque[i, :steps_run])
    extra: dict[str, Any] = {}
    if spatial and steps_run:
        hip_y = qpos[:, 1]  # the free base's sideways position
        drift = np.linspace(hip_y[0], hip_y[-1], len(hip_y))
        extra = {
            "lateral_drift_m": float(result.lateral[i]) if result.lateral is not None else math.nan,
            "lateral_sway_m": float(np.ptp(hip_y - drift)),
        }
    return {
        "status": Status(int(result.status[i])).label,
        "duration_s": duration,
        "distance_m": distance,
        "speed_m_s": speed,
        "froude_number": speed**2 / (g * leg_length) if g > 0 else math.nan,
        **extra,
        "steps": len(lengths),
        "step_length_m": float(lengths.mean()) if len(lengths) else math.nan,
        "step_period_s": period,
        "duty_factor_left": float(contact[:, 0].mean()) if steps_run else math.nan,
        "duty_factor_right": float(contact[:, 1].mean()) if steps_run else math.nan,
        "double_support": float(both.mean()) if steps_run else math.nan,
        "joint_ranges": joints,
        "peak_torque_n_m": float(torque.max()) if torque.size else math.nan,
        "peak_joint_speed_rad_s": float(np.abs(rates).max()) if rates.size else math.nan,
        "cost_of_transport": float(
            cost_of_transport(result.abs_work, result.mass, result.distance, sim.physics.gravity)[i]
        ),
    }


# a foot whose lowest point is nearer the floor than this drags: the robustness suite's floor
# step (assess/robustness.py's STEP_HEIGHT) catches it wherever the step's edge is
DRAG_HEIGHT = 0.005  # m


def foot_paths(
    model: mujoco.MjModel, result: RolloutResult, sim: SimConfig, i: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """(forward position of each foot's centre, height of its lowest point above z = 0), each
    (control steps run, 2: left, right), from robot i's traced episode on model."""
    if result.trace is None:
        raise ValueError("foot_paths() (and foot_drag()) need a traced rollout (rollout(..., trace=True))")
    steps_run = round(float(result.end_time[i]) / sim.control_dt)
    feet = [model.geom(name).id for name in FOOT_GEOMS]
    box = int(model.geom_type[feet[0]]) == int(mujoco.mjtGeom.mjGEOM_BOX)
    size = model.geom_size[feet]
    data = mujoco.MjData(model)
    x, lowest = np.zeros((steps_run, 2)), np.zeros((steps_run, 2))
    for k in range(steps_run):
        data.qpos[:] = result.trace.qpos[i, k]
        mujoco.mj_kinematics(model, data)
        x[k] = data.geom_xpos[feet, 0]
        if box:  # a plate's lowest corner: its half sizes along its axes' vertical components
            vertical = np.abs(data.geom_xmat[feet].reshape(2, 3, 3)[:, 2, :])
            lowest[k] = data.geom_xpos[feet, 2] - (vertical * size).sum(axis=1)
        else:  # a foot sphere's radius: its lowest point below its centre
            lowest[k] = data.geom_xpos[feet, 2] - size[:, 0]
    return x, lowest


def foot_drag(model: mujoco.MjModel, result: RolloutResult, sim: SimConfig, i: int = 0) -> float | None:
    """The share of the feet's forward travel (in the direction robot i went) that they make
    with their lowest point within DRAG_HEIGHT of the floor (a flat floor at z = 0, the nominal
    episode's): 0 for feet that lift off and set down in place, near 1 for feet that slide or
    skim forward. A 5 mm step stops a walker whose edge one of its feet meets so low; on the
    fronts of studies/LOG.md ("Feet that drag") the walkers with a share of 0.03-0.04 pass it
    at 6-8 of 8 places and those of 0.40-0.98 at 0-5. None where the feet travel nothing
    forward (a share of nothing; JSON's null). result must carry a trace."""
    x, lowest = foot_paths(model, result, sim, i)
    low = lowest < DRAG_HEIGHT
    direction = 1.0 if result.com_end[i] >= result.com_start[i] else -1.0
    ahead = np.clip(direction * np.diff(x, axis=0), 0.0, None)  # forward travel per control step
    travel = float(ahead.sum())
    # a control step's travel drags when the foot is low at both its ends
    dragged = float((ahead * (low[1:] & low[:-1])).sum())
    return dragged / travel if travel > 0 else None


def of_robot(robot: EvolvedRobot) -> dict[str, Any]:
    """The gait of an evolved robot (a run's individual or an export), from a traced replay."""
    model = robot.model()
    columns = [int(model.jnt_qposadr[j]) for j in actuated_joint_ids(model)]
    result = robot.rollout(trace=True)
    gait = characterize(result, robot.sim, columns, 0, robot.morph.leg_length, robot.morph.spatial)
    return {**gait, "foot_drag": foot_drag(model, result, robot.sim)}
