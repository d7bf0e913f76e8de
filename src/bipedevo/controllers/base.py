"""What every controller offers: genome fields, parameters, and a pure vectorised step.

A controller is a pure function of (params, observation, state): act() returns
(torque, new state) and never keeps anything between calls, so a rollout is
reproducible and its state checkpointable. All arrays are batch-first, and
every operation is row-wise, so a robot's torques do not depend on the other
rows of its batch.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Protocol, TypeVar

import numpy as np

from bipedevo.genome import GenomeField
from bipedevo.simulation.morphology import Morphology
from bipedevo.simulation.readout import observation_width

P = TypeVar("P")


class Controller(Protocol[P]):
    kind: str

    def genome_fields(self) -> list[GenomeField]:
        """The chromosome fields of this controller's parameters."""
        ...

    def params(self, genes: dict[str, np.ndarray], torque_limit: np.ndarray) -> P:
        """Batch parameters from decoded genes (n rows) and each robot's torque limit."""
        ...

    def init_state(self, params: P, genes: dict[str, np.ndarray] | None = None) -> np.ndarray:
        """(n, k) state at t = 0 (k may be 0)."""
        ...

    def act(
        self, params: P, obs: np.ndarray, state: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray]: ...

    def to_json(self, params: P, i: int) -> dict[str, Any]:
        """Robot i's parameters as named plain numbers (controller.json)."""
        ...

    def from_json(self, data: dict[str, Any]) -> P:
        """Parameters of one robot (a batch of 1) from to_json's output."""
        ...


def mirror_maps(morph: Morphology) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Index and sign maps that exchange the legs: (obs perm, obs sign, torque perm, torque sign).

    The observation maps cover every column of readout.observation_names, so that
    mirrored[:, c] = obs[:, perm[c]] * sign[c]. Joints are in chain order (left foot
    to right foot), so exchanging the legs reverses them, their angles and their
    rates alike; the feet's forces swap, and so do the feet's distances from the
    hip; the root's pitch, pitch rate and forward speed stay (and model C's roll and every
    sideways quantity change sign). Model A's hip is the
    right thigh relative to the left one, so its angle, rate and torque change sign.
    (Model A's root is the left thigh, whose mirror image, the right thigh's pitch, is
    no column: the map keeps the root's pitch, and no model-A controller reads it.)
    """
    nj = len(morph.actuated_joints)
    joint_perm = np.arange(nj)[::-1]
    joint_sign = morph.joint_mirror_sign
    feet, pitch, pitch_rate = nj, nj + 2, nj + 3  # first columns of each group
    rates, speed, foot_x = nj + 4, 2 * nj + 4, 2 * nj + 5
    obs_perm = np.concatenate(
        [joint_perm, [feet + 1, feet], [pitch, pitch_rate], rates + joint_perm, [speed], [foot_x + 1, foot_x]]
    )
    obs_sign = np.concatenate([joint_sign, np.ones(4), joint_sign, np.ones(3)])
    if morph.spatial:
        # a 3-D body's columns after those (readout.SPATIAL_COLUMNS): the roll, its rate, the
        # sideways speed and every sideways distance change sign, the feet's distances swap
        extra = 2 * nj + 7
        roll, roll_rate, lateral, foot_y, cop_x, cop_y = (extra + k for k in (0, 1, 2, 3, 5, 6))
        obs_perm = np.concatenate([obs_perm, [roll, roll_rate, lateral, foot_y + 1, foot_y, cop_x, cop_y]])
        obs_sign = np.concatenate([obs_sign, [-1.0, -1.0, -1.0, -1.0, -1.0, 1.0, -1.0]])
    assert obs_perm.size == observation_width(nj, morph.spatial)
    return obs_perm, obs_sign, joint_perm.copy(), joint_sign.copy()


def matvec(weights: np.ndarray, x: np.ndarray) -> np.ndarray:
    """out[n, ..., o] = sum_i weights[n, i, o] * x[n, ..., i], one small product per robot.

    A stacked matmul computes each robot's product on its own, with the same
    routine for every row, so a robot's result does not depend on its batch
    (tests/controllers check this bit for bit).
    """
    if x.ndim == 2:
        return np.matmul(x[:, None, :], weights)[:, 0, :]
    return np.matmul(x, weights)


# a controller of named scalar constants, each a gene (low, high, what it is): model C's two
CONSTANT_BITS = 8
Constants = dict[str, tuple[float, float, str]]


def constant_fields(constants: Constants) -> list[GenomeField]:
    """One gene of CONSTANT_BITS per constant, in the table's order."""
    return [GenomeField(name, CONSTANT_BITS, lo, hi, (), what) for name, (lo, hi, what) in constants.items()]


def constant_values(constants: Constants, genes: dict[str, np.ndarray]) -> np.ndarray:
    """(n, constants) the decoded constants, a column each in the table's order."""
    return np.stack([np.asarray(genes[name], float) for name in constants], axis=1)


def constants_to_json(constants: Constants, row: np.ndarray) -> dict[str, float]:
    """One robot's constants by name (controller.json)."""
    return {name: float(row[k]) for k, name in enumerate(constants)}


def constants_from_json(constants: Constants, data: dict[str, Any]) -> np.ndarray:
    """(1, constants) from constants_to_json's table."""
    return np.array([[float(data[name]) for name in constants]])


def stance_balance(morph: Morphology) -> tuple[float, float]:
    """(b_knee, b_hip): the ankle pitch b_knee q_knee - b_hip q_hip that puts the robot's centre
    of mass over its ankles when both legs stand with hip pitch q_hip and knee q_knee on flat
    plates, to first order in the angles. An ankle pitch a leans the shank forward by a, the thigh
    by a - q_knee, the upper body by a - q_knee + q_hip; the masses are the body's own (links,
    servos at their joints, the pelvis at the hips, the upper body's centre half its length above
    them; the plates sit under the ankles and add nothing)."""
    shank, thigh = morph.shank_length, morph.thigh_length
    m_shank, m_thigh = morph.link_density * shank, morph.link_density * thigh
    servo = morph.servo_mass
    top = morph.upper_body_mass + morph.link_density * morph.hip_width  # at the hips
    arm = morph.upper_body_mass * morph.upper_body_length / 2  # the upper body's moment per rad
    # the centre of mass's x, times the mass: lean * a + knee * q_knee + hip * q_hip
    lean = (
        2
        * (m_shank * shank / 2 + servo * shank + m_thigh * (shank + thigh / 2) + 3 * servo * morph.leg_length)
        + top * morph.leg_length
        + arm
    )
    knee = -(2 * (m_thigh * thigh / 2 + 3 * servo * thigh) + top * thigh + arm)
    return -knee / lean, arm / lean


def balanced_values(constants: Constants, morph: Morphology, genes: dict[str, np.ndarray]) -> np.ndarray:
    """(n, constants + 2): the decoded constants, then each robot's stance_balance (its body the
    controller's morph with the genes' shank and hip width), the columns a model-C kernel reads."""
    shank, hips = np.broadcast_arrays(genes["shank_length"], genes["hip_width"])
    balance = np.array(
        [
            stance_balance(dataclasses.replace(morph, shank_length=float(s), hip_width=float(w)))
            for s, w in zip(np.ravel(shank), np.ravel(hips), strict=True)
        ]
    ).reshape(-1, 2)
    return np.hstack([constant_values(constants, genes), balance])


def balanced_from_json(constants: Constants, morph: Morphology, data: dict[str, Any]) -> np.ndarray:
    """(1, constants + 2): constants_to_json's table, then the stance balance of morph, the
    exported robot's own body (controller.json does not store it)."""
    return np.hstack([constants_from_json(constants, data), np.array([stance_balance(morph)])])


def require_servo_model_c(morph: Morphology, what: str) -> None:
    """The ValueError a model-C controller raises for another body or for torque joints."""
    if not morph.spatial:
        raise ValueError(f"{what} drives model C's joints (body.model = 'C')")
    if morph.servo is None:
        raise ValueError(f"{what} sets servo targets (body.actuator = 'servo')")
