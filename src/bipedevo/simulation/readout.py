"""Physics read-outs of a batch: observations, contacts, centre of mass, divergence.

Kept apart from the objectives and the termination rules (dm_control's
Physics/Task split): this module only says what the simulation shows.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np
from mujoco import batch as mjbatch

from bipedevo.config import SimConfig
from bipedevo.simulation import frames
from bipedevo.simulation.body import TILT_LIMIT
from bipedevo.simulation.morphology import FOOT_GEOMS, SENSOR_LAYOUT
from bipedevo.simulation.results import InitialState

# a joint or base speed beyond this (rad/s, m/s) is a numerical divergence, not a gait
MAX_SPEED = 1000.0
# the reason a run's rows record for it, as they have since the guard was a config key (a
# record of the same episode stays the same string)
SPEED_REASON = f"speed above sim.max_speed = {MAX_SPEED}"

_BAD_WARNINGS = np.array(
    [
        int(mujoco.mjtWarning.mjWARN_BADQPOS),
        int(mujoco.mjtWarning.mjWARN_BADQVEL),
        int(mujoco.mjtWarning.mjWARN_BADQACC),
        int(mujoco.mjtWarning.mjWARN_BADCTRL),
    ]
)
ROOT_BODY_ID = 1  # the robot's root body is the world's only child


# the columns a 3-D body (model C) observes after the planar ones: the upper body's roll and its
# rate, the sideways speed, the feet's sideways distances from the hip, and the centre of
# pressure of the two plates' floor forces (each at its plate's centre) from the hip
SPATIAL_COLUMNS = (
    "root_roll",
    "root_roll_rate",
    "root_lateral_speed",
    "left_foot_y_from_hip",
    "right_foot_y_from_hip",
    "cop_x_from_hip",
    "cop_y_from_hip",
)
COS_TILT = math.cos(TILT_LIMIT)


def observation_names(joints: Sequence[str], spatial: bool = False) -> list[str]:
    """The observation's columns, in order, for a body whose actuated joints are joints (and,
    spatial, a 3-D body's columns after them)."""
    return [
        *(f"theta_{j}" for j in joints),
        "ext1_left_foot",
        "ext2_right_foot",
        "root_pitch",
        "root_pitch_rate",
        *(f"rate_{j}" for j in joints),
        "root_forward_speed",
        "left_foot_x_from_hip",
        "right_foot_x_from_hip",
        *(SPATIAL_COLUMNS if spatial else ()),
    ]


def link_geometry(models: Sequence[mujoco.MjModel], foot_ids: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """The robot's geoms other than its feet, and per robot and geom (half length, radius): what
    reaches below a capsule's centre along its axis and across it (a sphere has no length)."""
    model = models[0]
    # a geom that collides with nothing (a servo's mass) cannot touch the floor
    ids = [
        g
        for g in range(model.ngeom)
        if model.geom_bodyid[g] != 0
        and g not in foot_ids
        and (model.geom_contype[g] != 0 or model.geom_conaffinity[g] != 0)
    ]
    for g in ids:
        if int(model.geom_type[g]) not in (
            int(mujoco.mjtGeom.mjGEOM_CAPSULE),
            int(mujoco.mjtGeom.mjGEOM_SPHERE),
        ):
            raise ValueError(f"geom {model.geom(g).name!r}: only capsules and spheres can be links")
    capsule = model.geom_type[ids] == int(mujoco.mjtGeom.mjGEOM_CAPSULE)
    reach = np.zeros((len(models), len(ids), 2))
    for i, m in enumerate(models):
        reach[i, :, 0] = np.where(capsule, m.geom_size[ids, 1], 0.0)
        reach[i, :, 1] = m.geom_size[ids, 0]
    return np.array(ids, np.int64), reach


def observation_width(actuated: int, spatial: bool = False) -> int:
    """How many columns observation_names() has for a body of that many actuated joints."""
    return 2 * actuated + 7 + (len(SPATIAL_COLUMNS) if spatial else 0)


def free_base(model: mujoco.MjModel) -> bool:
    """Whether the robot's root is a free joint (a 3-D body) rather than the planar base."""
    return bool(model.njnt > 0 and int(model.jnt_type[0]) == int(mujoco.mjtJoint.mjJNT_FREE))


def is_servo(model: mujoco.MjModel) -> bool:
    """Whether the actuators are position servos (body.actuator = "servo"): their command is a
    target angle, and the torque they give is their force less the back-EMF (actuator_user)."""
    return bool(model.nu > 0 and int(model.actuator_biastype[0]) == int(mujoco.mjtBias.mjBIAS_AFFINE))


def back_emf(model: mujoco.MjModel) -> np.ndarray:
    """(nu,) each servo's back-EMF damping, N·m·s/rad (0 for torque sources)."""
    if not is_servo(model) or model.nuser_actuator < 1:
        return np.zeros(model.nu)
    return np.array(model.actuator_user[:, 0], float)


def actuated_joint_ids(model: mujoco.MjModel) -> list[int]:
    """The joints the actuators drive, in actuator order (the observation and torque order)."""
    return [int(model.actuator_trnid[a, 0]) for a in range(model.nu)]


_LEFT, _RIGHT, _ANY = (SENSOR_LAYOUT[k].start for k in ("left_foot", "right_foot", "any_contact"))
_FOUND = np.array([_LEFT, _RIGHT])  # contact counts of the feet
_FORCE_Z = _FOUND + 3  # normal (z) component of each foot's net contact force


class Readout:
    """Live views of one batch's fields, and what the loop reads from them.

    Derived fields (sensors, positions) are those of the last substep's
    forward pass, as with mj_step; they are bound before any call fills them.
    """

    def __init__(self, b: mjbatch.Batch, models: Sequence[mujoco.MjModel], sim: SimConfig):
        model = b.model
        self.b, self.sim = b, sim
        # everything is read off the models, so that a robot loaded from MJCF runs as it did
        self.free = free_base(model)
        self.servo = is_servo(model)
        joint_ids = actuated_joint_ids(model)
        self.qadr = np.array([model.jnt_qposadr[j] for j in joint_ids])
        self.vadr = np.array([model.jnt_dofadr[j] for j in joint_ids])
        self.root_id = ROOT_BODY_ID
        self.foot_ids = [model.geom(g).id for g in FOOT_GEOMS]
        mass = np.array([float(m.body_mass.sum()) for m in models])
        # foot forces are observed in body weights, so that controllers see O(1) numbers
        self.weight = mass * sim.physics.gravity if sim.physics.gravity > 0 else mass
        self.qpos, self.qvel, self.ctrl = b.bind("qpos"), b.bind("qvel"), b.bind("ctrl")
        self.actuator_force = b.bind("actuator_force")
        self.back_emf = np.stack([back_emf(m) for m in models])  # (n, nu)
        self.sensordata = b.bind("sensordata")
        self.subtree_com = b.bind("subtree_com")
        self.geom_xpos = b.bind("geom_xpos")
        self.geom_xmat = b.bind("geom_xmat")
        self.link_ids, self.link_reach = link_geometry(models, self.foot_ids)
        # each foot's radius (a sphere) or half sizes (a box plate): what reaches below its centre
        box = int(mujoco.mjtGeom.mjGEOM_BOX)
        self.box_feet = bool(int(model.geom_type[self.foot_ids[0]]) == box)
        sizes = np.array([m.geom_size[self.foot_ids] for m in models])  # (n, 2, 3)
        self.foot_reach = np.zeros((len(models), 2)) if self.box_feet else sizes[:, :, 0].copy()
        self.foot_half = sizes if self.box_feet else np.zeros_like(sizes)
        self._warning_counts = b.warning[:, :, 1]  # (n, warnings): how often each was raised
        self._warnings_seen = int(self._warning_counts.sum())

    def place(self, init: InitialState) -> np.ndarray:
        """Set each robot's initial state with its lowest foot on the floor (penetration 0).

        Returns the supporting foot of each robot: 0 left, 1 right, -1 both (level
        within a millimetre).
        """
        if self.free:
            return self._place_free(init)
        qpos, qvel, feet = self.qpos, self.qvel, self.foot_ids
        qpos[:] = 0.0
        qvel[:] = 0.0
        qpos[:, 2] = init.root_pitch
        qpos[:, self.qadr] = init.joint_angles
        self.b.forward(stage=mujoco.mjtStage.mjSTAGE_POS)
        left_z = self.geom_xpos[:, feet[0], 2].copy()
        right_z = self.geom_xpos[:, feet[1], 2].copy()
        # the root frame starts at the standing height: shift it down to the floor
        qpos[:, 1] = -(np.minimum(left_z, right_z) - self.sim.physics.foot_radius)
        qvel[:, 0] = init.forward_speed
        qvel[:, 2] = init.pitch_rate
        qvel[:, self.vadr] = init.joint_rates
        support = np.where(left_z + 1e-3 < right_z, 0, np.where(right_z + 1e-3 < left_z, 1, -1))
        if self.sim.planted_start:
            self._plant(support)
        self.b.forward()
        return support

    def _place_free(self, init: InitialState) -> np.ndarray:
        """place() for a free base: the upper body pitched by root_pitch above the origin, the
        lowest point of the lower foot plate on the floor."""
        qpos, qvel = self.qpos, self.qvel
        qpos[:] = 0.0
        qvel[:] = 0.0
        qpos[:, 2] = self.b.model.body_pos[self.root_id, 2]
        qpos[:, 3] = np.cos(0.5 * init.root_pitch)
        qpos[:, 5] = np.sin(0.5 * init.root_pitch)  # a turn about y
        qpos[:, self.qadr] = init.joint_angles
        self.b.forward(stage=mujoco.mjtStage.mjSTAGE_POS)
        lowest = self.foot_lowest()
        qpos[:, 2] -= lowest.min(axis=1)
        qvel[:, 0] = init.forward_speed
        qvel[:, 4] = init.pitch_rate  # the free joint's angular velocity is in the body's frame
        qvel[:, self.vadr] = init.joint_rates
        left, right = lowest[:, 0], lowest[:, 1]
        support = np.where(left + 1e-3 < right, 0, np.where(right + 1e-3 < left, 1, -1))
        self.b.forward()
        return support

    def _plant(self, support: np.ndarray) -> None:
        """Give each robot the vertical root speed that holds its supporting foot's centre still
        vertically at t = 0 (the left foot when both are level): velocities drawn freely
        otherwise lift the foot off or drive it into the floor within the first step."""
        foot = np.where(support == 1, self.foot_ids[1], self.foot_ids[0])
        model = self.b.model
        body = model.geom_bodyid[foot].astype(np.int32)
        self.b.forward(stage=mujoco.mjtStage.mjSTAGE_POS)
        point = self.geom_xpos[np.arange(len(foot)), foot].copy()
        jacp, _ = self.b.jac(body, point)
        vertical = jacp[:, 2, :]  # (n, nv): the foot's vertical speed per unit of each dof
        qvel = self.qvel
        qvel[:, 1] = 0.0
        qvel[:, 1] = -np.einsum("nv,nv->n", vertical, qvel) / vertical[:, 1]

    def observation(self, foot_force: np.ndarray) -> np.ndarray:
        """The columns observation_names() lists, batch-first.

        The paper's inputs come first (joint angles, ext1, ext2), then the root
        link's pitch (the trunk angle of model B); the rates and positions after
        them are read only by the servo and posture paths of the oscillator
        (docs/controllers.md) and by the reference feedback walkers: a servo
        senses its own joint's speed, a gyro the trunk's pitch rate. A 3-D body's
        pitch, roll and their rates are its upper body's, in its own frame.
        """
        hip_x = self.qpos[:, 0:1]
        if not self.free:
            return np.concatenate(
                [
                    self.qpos[:, self.qadr],
                    foot_force,
                    self.qpos[:, 2:3],
                    self.qvel[:, 2:3],
                    self.qvel[:, self.vadr],
                    self.qvel[:, 0:1],
                    self.geom_xpos[:, self.foot_ids, 0] - hip_x,
                ],
                axis=1,
            )
        hip_y = self.qpos[:, 1:2]
        att = self.attitude()
        feet_x = self.geom_xpos[:, self.foot_ids, 0] - hip_x
        feet_y = self.geom_xpos[:, self.foot_ids, 1] - hip_y
        return np.concatenate(
            [
                self.qpos[:, self.qadr],
                foot_force,
                att[:, 1:2],
                self.qvel[:, 4:5],
                self.qvel[:, self.vadr],
                self.qvel[:, 0:1],
                feet_x,
                att[:, 0:1],
                self.qvel[:, 3:4],
                self.qvel[:, 1:2],
                feet_y,
                centre_of_pressure(foot_force, feet_x)[:, None],
                centre_of_pressure(foot_force, feet_y)[:, None],
            ],
            axis=1,
        )

    def attitude(self) -> np.ndarray:
        """(n, 3) a free base's roll, pitch and uprightness (frames.attitude)."""
        return frames.attitudes(np.ascontiguousarray(self.qpos[:, 3:7]))

    def tilted(self) -> np.ndarray:
        """(n,) whether a free base's upper body leans more than TILT_LIMIT from upright."""
        if not self.free:
            return np.zeros(self.qpos.shape[0], bool)
        return self.attitude()[:, 2] < COS_TILT

    def applied_torque(self) -> np.ndarray:
        """(n, nu) the torque each joint's actuator gives: its command for a torque source, a
        servo's force less its back-EMF at the joint's speed."""
        if not self.servo:
            return self.ctrl
        return self.actuator_force - self.back_emf * self.qvel[:, self.vadr]

    def joint_rates(self) -> np.ndarray:
        return self.qvel[:, self.vadr]

    def foot_force(self) -> np.ndarray:
        """(n, 2) normal force of the floor on each foot, in body weights."""
        return np.abs(self.sensordata[:, _FORCE_Z]) / self.weight[:, None]

    def foot_contact(self) -> np.ndarray:
        """(n, 2) whether each foot touches the floor: a contact MuJoCo found, or, with
        sim.detection.touch_margin > 0, a foot whose lowest point is within that margin of the floor (a
        foot resting on a hard floor hovers microns above it as often as it sinks into it)."""
        touching = self.sensordata[:, _FOUND] > 0
        if self.sim.detection.touch_margin > 0:
            touching |= self.foot_lowest() < self.sim.detection.touch_margin
        return touching

    def foot_lowest(self) -> np.ndarray:
        """(n, 2) height of each foot's lowest point: a sphere's centre less its radius, a box
        plate's centre less its half sizes along each of its axes' vertical components."""
        low = self.geom_xpos[:, self.foot_ids, 2] - self.foot_reach
        if self.box_feet:
            xmat = self.geom_xmat[:, self.foot_ids]
            half = self.foot_half
            low = low - np.abs(xmat[:, :, 6]) * half[:, :, 0]
            low = low - np.abs(xmat[:, :, 7]) * half[:, :, 1]
            low = low - np.abs(xmat[:, :, 8]) * half[:, :, 2]
        return low

    def non_foot_contact(self) -> np.ndarray:
        """(n,) whether any part other than a foot touches the floor: a contact MuJoCo found, or,
        with sim.detection.touch_margin > 0, a link whose lowest point is within that margin of the floor."""
        sd = self.sensordata
        touching = sd[:, _ANY] > sd[:, _LEFT] + sd[:, _RIGHT] + 0.5
        if self.sim.detection.touch_margin > 0:
            touching |= self.link_clearance() < self.sim.detection.touch_margin
        return touching

    def link_clearance(self) -> np.ndarray:
        """(n,) height above the floor plane of the lowest point of any part other than a foot."""
        ids = self.link_ids
        # a capsule's lowest point: its centre, down its axis by the half length, down by its radius
        axis_z = np.abs(self.geom_xmat[:, ids, 8])
        lowest = self.geom_xpos[:, ids, 2] - axis_z * self.link_reach[:, :, 0] - self.link_reach[:, :, 1]
        return lowest.min(axis=1)

    def foot_x(self) -> np.ndarray:
        """(n, 2) forward position of each foot's centre."""
        return self.geom_xpos[:, self.foot_ids, 0]

    def com_x(self) -> np.ndarray:
        """(n,) forward position of the whole robot's centre of mass."""
        return self.subtree_com[:, self.root_id, 0]

    def com_y(self) -> np.ndarray:
        """(n,) sideways position of the whole robot's centre of mass."""
        return self.subtree_com[:, self.root_id, 1]

    def diverged(self, rows: np.ndarray) -> np.ndarray:
        """Which of rows diverged numerically: a MuJoCo warning, a non-finite state, a runaway speed."""
        # NaN fails every comparison, so one test catches non-finite and runaway speeds
        speed_ok = np.abs(self.qvel).max(axis=1) <= MAX_SPEED
        bad = ~speed_ok
        if not np.isfinite(self.qpos.sum()):
            bad |= ~np.isfinite(self.qpos).all(axis=1)
        total = int(self._warning_counts.sum())
        if total != self._warnings_seen:  # the counters only grow: look closer only when they do
            self._warnings_seen = total
            bad |= self._warning_counts[:, _BAD_WARNINGS].any(axis=1)
        return rows & bad

    def divergence_reasons(self, rows: np.ndarray) -> list[str]:
        reasons = []
        for i in np.flatnonzero(rows):
            if not (np.isfinite(self.qpos[i]).all() and np.isfinite(self.qvel[i]).all()):
                reasons.append("non-finite state")
            elif self._warning_counts[i, _BAD_WARNINGS].any():
                names = [mujoco.mjtWarning(int(w)).name for w in _BAD_WARNINGS if self._warning_counts[i, w]]
                reasons.append(f"MuJoCo instability warning ({', '.join(names)})")
            else:
                reasons.append(SPEED_REASON)
        return reasons


def centre_of_pressure(force: np.ndarray, position: np.ndarray) -> np.ndarray:
    """(n,) the two feet's positions weighted by their floor forces (n, 2); 0 with no force."""
    total = force[:, 0] + force[:, 1]
    weighted = force[:, 0] * position[:, 0] + force[:, 1] * position[:, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(total > 0, weighted / total, 0.0)
