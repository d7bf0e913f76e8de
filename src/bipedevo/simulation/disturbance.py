"""What a perturbed episode changes: the robot's model (masses, friction, motors, timestep) and
what its loop adds while it runs (sensor noise, a delay, a push).

Both the robustness suite (assess/robustness.py) and the evaluation under perturbation
(evolution/scenarios.py) describe an episode this way, and both episode loops (numpy_loop.py and the
compiled one) apply a Disturbance alike, so that a perturbed episode runs on either.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from bipedevo.simulation.readout import is_servo, observation_width


@dataclass(frozen=True)
class Disturbance:
    """What the loop adds to an episode, the same for every robot of a batch; the defaults add
    nothing."""

    noise: np.ndarray | None = None  # (control steps, observation columns), added to each observation
    delay: int = 0  # control periods between the sensors and the motors (the motors idle meanwhile)
    # s: when each push starts (none: no push); every one is push_impulse N·s along push_axis on
    # the root body, spread over one control period
    push_times: tuple[float, ...] = ()
    push_impulse: float = 0.0
    # where each push falls in the robot's step, in [0, 1) (none: each push at its time, by the
    # clock). Given, a push's time only arms it: it comes at the robot's first touchdown at or
    # after that time, this fraction of its last step later (GaitPushes, below)
    push_phases: tuple[float, ...] = ()
    # the world axis the pushes act along: 0 forward (x), 1 sideways (y, a 3-D body's)
    push_axis: int = 0

    @property
    def gait_timed(self) -> bool:
        """Whether the pushes come at phases of each robot's step rather than at their times."""
        return bool(self.push_phases) and self.push_impulse != 0.0

    def arm_steps(self, control_dt: float) -> np.ndarray:
        """Each push's time as a control step, in the pushes' order (int64): where a push by the
        clock comes, and where one by the gait starts to wait for a touchdown."""
        return np.array([round(t / control_dt) for t in self.push_times], np.int64)

    def push_steps(self, control_dt: float) -> np.ndarray:
        """The control steps that carry a push, in order (int64; empty for none)."""
        return np.unique(self.arm_steps(control_dt))

    def push_mask(self, control_dt: float, control_steps: int) -> np.ndarray:
        """Whether each control step carries a push (int8, a row per control step), or an empty
        array where no step does: the compiled loop's form of push_steps()."""
        steps = self.push_steps(control_dt)
        steps = steps[steps < control_steps]
        if steps.size == 0:
            return np.zeros(0, np.int8)
        mask = np.zeros(control_steps, np.int8)
        mask[steps] = 1
        return mask

    def check(self, control_steps: int, observation_columns: int) -> None:
        if self.push_axis not in (0, 1):
            raise ValueError(f"push axis {self.push_axis}: 0 (forward) or 1 (sideways)")
        if self.delay < 0:
            raise ValueError(f"a delay of {self.delay} control periods: it must be 0 or more")
        if any(t < 0 for t in self.push_times):
            raise ValueError(f"pushes at {self.push_times} s: every push time must be 0 or more")
        if self.push_phases and (
            len(self.push_phases) != len(self.push_times) or not all(0 <= p < 1 for p in self.push_phases)
        ):
            raise ValueError(
                f"push phases {self.push_phases} for pushes at {self.push_times} s: one phase in [0, 1) "
                "a push"
            )
        if self.noise is not None and (
            self.noise.ndim != 2
            or self.noise.shape[0] < control_steps
            or self.noise.shape[1] != observation_columns
        ):
            raise ValueError(
                f"sensor noise of shape {self.noise.shape}: it needs ({control_steps}, "
                f"{observation_columns}), a row per control step and a column per observation"
            )


NO_DISTURBANCE = Disturbance()


# a touchdown, for gait-timed pushes: a foot's contact after at least this long off the floor
# (10 control steps of 5 ms), so that a foot's contact flickering as it settles is one touchdown
TOUCHDOWN_SWING_S = 0.05
# the longest step a gait-timed push measures (s): a push armed and not placed by a touchdown
# within it comes when it runs out, so that a robot that takes no step (one that stands, or
# drags its feet) is pushed as by the clock, not spared
LONGEST_STEP_S = 0.6


def gait_push_steps(control_dt: float) -> tuple[int, int]:
    """TOUCHDOWN_SWING_S and LONGEST_STEP_S in control steps, as both loops count them."""
    return round(TOUCHDOWN_SWING_S / control_dt), round(LONGEST_STEP_S / control_dt)


class GaitPushes:
    """Disturbance.push_phases's rule, per robot: when each of its gait-timed pushes comes.

    After control step k, update() reads the robot's foot contacts: a touchdown is a foot's
    contact after at least TOUCHDOWN_SWING_S off the floor; at one, the robot's step is the time
    since its last (the episode's start, for its first; at most LONGEST_STEP_S), and each push
    armed by then and not yet placed is placed that phase of the step later. A push armed and
    unplaced for LONGEST_STEP_S comes at once. The compiled loop (engine/loop.py) implements
    the same rule, step for step; this one is the NumPy loop's, vectorised over the robots."""

    def __init__(self, disturbance: Disturbance, control_dt: float, n: int):
        self.arm = disturbance.arm_steps(control_dt)  # (pushes,)
        self.phase = np.array(disturbance.push_phases, float)
        self.swing, self.longest = gait_push_steps(control_dt)
        self.air = np.zeros((n, 2), np.int64)  # control steps each foot has been off the floor
        self.last = np.full(n, -1, np.int64)  # the step of each robot's last touchdown
        self.due = np.full((n, self.arm.size), -1, np.int64)  # the step each push comes at, -1: not yet

    def pushed(self, k: int) -> np.ndarray:
        """(n,) whether each robot is pushed during control step k."""
        return (self.due == k).any(axis=1)

    def update(self, k: int, contact: np.ndarray) -> None:
        """After control step k, with contact (n, 2) the feet on the floor."""
        landed = (contact & (self.air >= self.swing)).any(axis=1)
        self.air = np.where(contact, 0, self.air + 1)
        step = np.minimum(k - self.last, self.longest)
        armed = (self.due < 0) & (k + 1 >= self.arm)[None, :]
        placed = k + 1 + np.floor(self.phase[None, :] * step[:, None]).astype(np.int64)
        self.due = np.where(armed & landed[:, None], placed, self.due)
        self.last = np.where(landed, k, self.last)
        overdue = (self.due < 0) & (k + 1 >= self.arm + self.longest)[None, :]
        self.due = np.where(overdue, k + 1, self.due)


def noise_table(seed: int, sd: float, control_steps: int, actuated: int, spatial: bool = False) -> np.ndarray:
    """An episode's sensor noise: Gaussian, standard deviation sd, a row per control step and a
    column per observation of a body with that many actuated joints, from a generator seeded by
    seed (the same table for the same seed, whatever runs it)."""
    width = observation_width(actuated, spatial)
    return np.random.default_rng(seed).normal(0.0, sd, (control_steps, width))


def perturbed_model(
    model: mujoco.MjModel,
    mass: float = 1.0,
    upper_body_mass: float = 1.0,
    friction: float = 1.0,
    torque_limit: float = 1.0,
    timestep: float | None = None,
) -> mujoco.MjModel:
    """A copy of model with every link's mass and inertia scaled by mass (the upper body's by
    upper_body_mass on top), every sliding friction by friction, the motors' limit by
    torque_limit (a servo's stall torque), and the given timestep; model itself is left alone
    (it may be cached)."""
    out = copy.copy(model)
    if timestep is not None:
        out.opt.timestep = timestep
    out.body_mass[1:] *= mass
    out.body_inertia[1:] *= mass
    if upper_body_mass != 1.0:
        body = out.body("upper_body").id
        out.body_mass[body] *= upper_body_mass
        out.body_inertia[body] *= upper_body_mass
    out.geom_friction[:, 0] *= friction
    if is_servo(out):  # a servo's limit is its force range; its command range is the joints'
        out.actuator_forcerange *= torque_limit
    else:
        out.actuator_ctrlrange *= torque_limit
    return out


def step_place(start: float, end: float, ahead: float) -> tuple[float, float]:
    """Where a floor step `ahead` m in front of a robot begins and which way it rises (+1 or -1):
    in the direction the robot's nominal episode went from `start` to `end` (robots walk either
    way; standing still counts as forward)."""
    direction = 1.0 if end >= start else -1.0
    return start + direction * ahead, direction


def stepped_model(
    xml: str, start: float, direction: float, height: float, more: Sequence[float] = ()
) -> mujoco.MjModel:
    """The robot of MJCF text xml on a floor with a step up: a box `height` high from x = start
    on, toward `direction` (+1 or -1); with `more`, a staircase: a further rise of the same
    height at each of those x (each beyond start, in the same direction). The steps count as
    floor for the contact rules: the sensors that look for the floor look for the world body,
    which holds them all."""
    spec = mujoco.MjSpec.from_string(xml)
    length = 50.0  # far beyond any episode's walk
    for k, at in enumerate((start, *more)):
        # rise k sits on the k below it: each box runs from its edge to the end of the floor
        spec.worldbody.add_geom(
            name="floor_step" if k == 0 else f"floor_step_{k}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[length / 2, 0.5, height / 2],
            pos=[at + direction * length / 2, 0.0, height * (k + 0.5)],
        )
    for sensor in spec.sensors:
        if sensor.refname == "floor":
            sensor.reftype, sensor.refname = mujoco.mjtObj.mjOBJ_BODY, "world"
    return spec.compile()


def delayed(torque: np.ndarray, held: list[np.ndarray], delay: int) -> np.ndarray:
    """The torque the motors apply this control step when the controller's reaches them `delay`
    steps late (zero torque until the first one arrives); held is the queue in between."""
    if delay == 0:
        return torque
    held.append(torque)
    return held.pop(0) if len(held) > delay else np.zeros_like(torque)
