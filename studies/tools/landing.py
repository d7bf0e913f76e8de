"""How deep feet go into the floor: a standing robot dropped onto it, and an evolved robot's own
episode seen at every physics step (docs/paper.md, "the floor"; studies/tools/landing_depth.py and
studies/tools/deepest_landing.py print them)."""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from typing import Any, Literal

import mujoco
import numpy as np

from bipedevo.config import SimConfig
from bipedevo.interop.robot import EvolvedRobot
from bipedevo.simulation.morphology import FOOT_GEOMS, Morphology, compile_model


def drop_depth(
    model_name: Literal["A", "B"],
    sim: SimConfig,
    height: float,
    solimp: Sequence[float] | None = None,
    seconds: float = 0.3,
    shank: float = 0.14,
) -> float:
    """Deepest penetration (m) of a foot sphere when the robot, standing straight, falls from
    height onto the floor (impact speed sqrt(2 g height)); solimp replaces every geom's."""
    model = compile_model(Morphology(model_name, shank), sim)
    if solimp is not None:
        model = copy.copy(model)  # the compiled model is cached: change a copy
        model.geom_solimp[:] = solimp
    data = mujoco.MjData(model)
    data.qpos[1] = height
    feet = [model.geom(g).id for g in FOOT_GEOMS]
    deepest = 0.0
    for _ in range(round(seconds / sim.timestep)):
        mujoco.mj_step(model, data)
        deepest = max(deepest, sim.physics.foot_radius - float(data.geom_xpos[feet, 2].min()))
    return deepest


class _EveryPhysicsStep:
    """A batch stepped one physics step at a time, keeping the feet's deepest point in the floor."""

    def __init__(self, batch: Any, depth: Callable[[], float]):
        self._batch, self._depth = batch, depth
        self.deepest = 0.0

    def step(self, ids: Any, nstep: int = 1) -> None:
        for _ in range(nstep):
            self._batch.step(ids, nstep=1)
            self.deepest = max(self.deepest, self._depth())

    def __getattr__(self, name: str) -> Any:
        return getattr(self._batch, name)


def episode_depth(robot: EvolvedRobot) -> dict[str, Any]:
    """The robot's episode in the NumPy loop (the reference), each control period's physics steps
    taken one at a time so that a landing's deepest instant is seen, not only the control steps:
    the deepest any foot went into the floor, and the episode's distance and steps beside it."""
    stepper = robot.stepper()
    out = stepper.out
    reach = out.foot_reach[0]
    every = _EveryPhysicsStep(stepper.b, lambda: float(np.max(reach - out.geom_xpos[0, out.foot_ids, 2])))
    stepper.b = every  # only step() is called through it
    state = robot.controller_state
    for _ in range(robot.sim.control_steps):
        torque, state = robot.act(stepper.observation(), state)
        if not stepper.step(torque):
            break
    result = stepper.result()
    return {
        "robot": robot.name,
        "deepest_landing_m": every.deepest,
        "distance_m": float(result.distance[0]),
        "steps": len(result.step_lengths[0]),
        "end_time_s": float(result.end_time[0]),
    }
