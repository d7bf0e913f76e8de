"""The Matsuoka–Taga oscillator extended to 3-D, for model C (`controller.kind = "oscillator-3d"`).

The paper's own suggestion (Sec. VI: the neural oscillator applied to a three-dimensional
model). Seven half-centres of Matsuoka neurons (paper eq. 7-9, with "+ y_i" as the model it
cites, docs/paper.md):

    tau_u du_i/dt = -u_i - sum_j w_ij y_j - beta v_i + u0 + FB_i,   tau_v dv_i/dt = -v_i + y_i,
    y_i = max(0, u_i)

pairs 0-2 the left leg's hip, knee and ankle pitch, 3-5 the right leg's, 6 the lateral pair
(neuron 12 shifts the weight onto the left leg, 13 onto the right); neuron 2p is pair p's
flexor, 2p+1 its extensor. The lateral pair's time constants are `lateral_tau` times the
others': the sway is slower than a joint's rhythm. Weights (positive inhibits), each shared by
both legs so that exchanging the legs maps the network onto itself:

- inside each pitch pair w_pair, inside the lateral pair w_lateral;
- the two hips, flexor to flexor and extensor to extensor: c_hips;
- a leg's hip onto its knee (c_hip_knee) and its knee onto its ankle (c_knee_ankle);
- the lateral neuron loading a leg inhibits that leg's hip flexor (c_lateral_hip): a loaded
  leg does not swing.

Feedback (to a pair's flexor, its negative to the extensor): the upper body's roll to the
lateral pair (g_roll), its pitch to both hips (g_pitch), each foot's load minus the other's to
its own hip (g_load). Outputs are servo targets in each leg's own convention (s = +1 left, -1
right; L = y_12 - y_13 the lateral output; b_knee, b_hip the robot's stance balance, as the
pattern generator's: every posture stands):

    hip pitch = h0 + A_hip (y_f - y_e)_hip,   knee = k0 + A_knee (y_f - y_e)_knee
    ankle pitch = b_knee knee - b_hip hip pitch + a0 + A_ankle (y_f - y_e)_ankle
    hip roll = -s A_roll L,   ankle roll = -hip roll + g_ankle s roll,   hip yaw = 0

The neurons' state is integrated by classical RK4 over each control period with the feedback
held. One scalar routine computes a robot's step, for the NumPy loop and the compiled loop alike.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numba
import numpy as np

from bipedevo.controllers.base import (
    balanced_from_json,
    balanced_values,
    constant_fields,
    constants_to_json,
    require_servo_model_c,
)
from bipedevo.genome import GenomeField
from bipedevo.simulation.morphology import Morphology
from bipedevo.simulation.readout import observation_names

# the constants, each a gene (low, high, what it is)
CONSTANTS: dict[str, tuple[float, float, str]] = {
    "tau_u": (0.02, 0.3, "the neurons' time constant, s"),
    "tau_v": (0.05, 0.6, "their adaptation's time constant, s"),
    "beta": (0.5, 4.0, "the adaptation's strength"),
    "u0": (0.2, 3.0, "the tonic input"),
    "lateral_tau": (0.5, 3.0, "the lateral pair's time constants over the others'"),
    "w_pair": (0.5, 4.0, "inhibition inside each pitch pair"),
    "w_lateral": (0.5, 4.0, "inhibition inside the lateral pair"),
    "c_hips": (-2.0, 2.0, "hip onto hip, flexor to flexor"),
    "c_hip_knee": (-2.0, 2.0, "a hip onto its knee"),
    "c_knee_ankle": (-2.0, 2.0, "a knee onto its ankle"),
    "c_lateral_hip": (-2.0, 2.0, "the lateral neuron loading a leg onto its hip flexor"),
    "g_roll": (-4.0, 4.0, "the upper body's roll onto the lateral pair"),
    "g_pitch": (-4.0, 4.0, "the upper body's pitch onto the hips"),
    "g_load": (-2.0, 2.0, "a foot's load, less the other's, onto its hip"),
    "g_ankle": (-2.0, 2.0, "ankle roll per rad of the upper body's roll"),
    "hip_offset": (-0.3, 0.5, "hip pitch's centre, rad"),
    "hip_amplitude": (0.0, 0.6, "hip pitch per unit of output, rad"),
    "knee_offset": (0.0, 0.8, "the knees' bend, rad"),
    "knee_amplitude": (-0.8, 0.8, "knee per unit of output, rad"),
    "ankle_offset": (-0.1, 0.1, "ankle pitch beyond the balanced stance, rad"),
    "ankle_amplitude": (-0.4, 0.4, "ankle pitch per unit of output, rad"),
    "roll_amplitude": (0.0, 0.3, "hip roll per unit of lateral output, rad"),
    "initial_hip": (-1.0, 1.0, "the left hip flexor's u at t = 0 (the others' 0)"),
    "initial_lateral": (-1.0, 1.0, "the lateral left neuron's u at t = 0"),
}
NAMES = tuple(CONSTANTS)
(
    TAU_U, TAU_V, BETA, U0, LATERAL_TAU, W_PAIR, W_LATERAL, C_HIPS, C_HIP_KNEE, C_KNEE_ANKLE,
    C_LATERAL_HIP, G_ROLL, G_PITCH, G_LOAD, G_ANKLE, HIP_OFFSET, HIP_AMPLITUDE, KNEE_OFFSET,
    KNEE_AMPLITUDE, ANKLE_OFFSET, ANKLE_AMPLITUDE, ROLL_AMPLITUDE, INITIAL_HIP, INITIAL_LATERAL,
    BALANCE_KNEE, BALANCE_HIP,  # after the constants: the robot's stance balance
) = range(len(NAMES) + 2)  # fmt: skip
NEURONS = 14
ROLES = {"hip_pitch": 0, "knee": 1, "ankle_pitch": 2, "hip_roll": 3, "ankle_roll": 4, "hip_yaw": 5}


@numba.njit(nogil=True, inline="always")
def _weight(p: np.ndarray, i: int, j: int) -> float:
    """w_ij: the inhibition neuron j's output puts on neuron i (the docstring's list)."""
    pi, pj, fi, fj = i // 2, j // 2, i % 2, j % 2
    if pi == pj:
        return p[W_LATERAL] if pi == 6 else p[W_PAIR]
    if pi < 6 and pj < 6:
        leg_i, leg_j, joint_i, joint_j = pi // 3, pj // 3, pi % 3, pj % 3
        if fi != fj:
            return 0.0
        if joint_i == 0 and joint_j == 0:  # hip onto the other hip
            return p[C_HIPS]
        if leg_i == leg_j and joint_i == 1 and joint_j == 0:
            return p[C_HIP_KNEE]
        if leg_i == leg_j and joint_i == 2 and joint_j == 1:
            return p[C_KNEE_ANKLE]
        return 0.0
    if pj == 6 and pi < 6 and pi % 3 == 0 and fi == 0:
        # neuron 12 loads the left leg (pair 0's hip), 13 the right (pair 3's)
        return p[C_LATERAL_HIP] if (fj == 0) == (pi == 0) else 0.0
    return 0.0


@numba.njit(nogil=True, inline="always")
def _output(z: np.ndarray, pair: int) -> float:
    """A pair's output: its flexor's y less its extensor's."""
    return max(z[2 * pair], 0.0) - max(z[2 * pair + 1], 0.0)


@numba.njit(nogil=True)
def _derivative(p: np.ndarray, z: np.ndarray, fb: np.ndarray, out: np.ndarray) -> None:
    for i in range(NEURONS):
        inhibition = 0.0
        for j in range(NEURONS):
            w = _weight(p, i, j)
            if w != 0.0:
                u = z[j]
                inhibition += w * (u if u > 0.0 else 0.0)
        scale = p[LATERAL_TAU] if i >= 12 else 1.0
        u, v = z[i], z[NEURONS + i]
        y = u if u > 0.0 else 0.0
        out[i] = (-u - inhibition - p[BETA] * v + p[U0] + fb[i]) / (p[TAU_U] * scale)
        out[NEURONS + i] = (-v + y) / (p[TAU_V] * scale)


@numba.njit(nogil=True)
def step(
    p: np.ndarray,
    obs: np.ndarray,
    z: np.ndarray,
    targets: np.ndarray,
    dt: float,
    roles: np.ndarray,
    columns: np.ndarray,
    work: np.ndarray,
) -> None:
    """One robot's control step: the feedback from obs, RK4 of the neurons' state z (2 x 14, in
    place) over dt, then each joint's target (roles: what each joint is, left leg first; columns:
    the observation's roll, pitch, left and right foot force)."""
    roll, pitch = obs[columns[0]], obs[columns[1]]
    load_left, load_right = obs[columns[2]], obs[columns[3]]
    fb = work[0, :NEURONS]
    for k in range(NEURONS):
        fb[k] = 0.0
    for leg in range(2):
        own, other = (load_left, load_right) if leg == 0 else (load_right, load_left)
        hip = p[G_PITCH] * pitch + p[G_LOAD] * (own - other)
        fb[6 * leg] = hip  # the leg's hip pair: neurons 6 leg, 6 leg + 1
        fb[6 * leg + 1] = -hip
    fb[12] = p[G_ROLL] * roll
    fb[13] = -p[G_ROLL] * roll
    n = 2 * NEURONS
    k1, k2, k3, k4, tmp = work[1, :n], work[2, :n], work[3, :n], work[4, :n], work[5, :n]
    _derivative(p, z, fb, k1)
    for c in range(n):
        tmp[c] = z[c] + (0.5 * dt) * k1[c]
    _derivative(p, tmp, fb, k2)
    for c in range(n):
        tmp[c] = z[c] + (0.5 * dt) * k2[c]
    _derivative(p, tmp, fb, k3)
    for c in range(n):
        tmp[c] = z[c] + dt * k3[c]
    _derivative(p, tmp, fb, k4)
    for c in range(n):
        z[c] = z[c] + (dt / 6.0) * (((k1[c] + 2.0 * k2[c]) + 2.0 * k3[c]) + k4[c])
    lateral = max(z[12], 0.0) - max(z[13], 0.0)
    half = targets.shape[0] // 2
    for j in range(targets.shape[0]):
        leg = 0 if j < half else 1
        s = 1.0 if leg == 0 else -1.0
        first = 3 * leg  # the leg's hip pair
        hip = p[HIP_OFFSET] + p[HIP_AMPLITUDE] * _output(z, first)
        knee = p[KNEE_OFFSET] + p[KNEE_AMPLITUDE] * _output(z, first + 1)
        hip_roll = -s * p[ROLL_AMPLITUDE] * lateral
        role = roles[j]
        if role == 0:
            targets[j] = hip
        elif role == 1:
            targets[j] = knee
        elif role == 2:
            targets[j] = (
                p[BALANCE_KNEE] * knee
                - p[BALANCE_HIP] * hip
                + p[ANKLE_OFFSET]
                + p[ANKLE_AMPLITUDE] * _output(z, first + 2)
            )
        elif role == 3:
            targets[j] = hip_roll
        elif role == 4:
            targets[j] = -hip_roll + p[G_ANKLE] * s * roll
        else:
            targets[j] = 0.0


@numba.njit(nogil=True)
def step_rows(
    values: np.ndarray,
    obs: np.ndarray,
    state: np.ndarray,
    targets: np.ndarray,
    dt: float,
    roles: np.ndarray,
    columns: np.ndarray,
) -> None:
    work = np.zeros((6, 2 * NEURONS))
    for i in range(obs.shape[0]):
        step(values[i], obs[i], state[i], targets[i], dt, roles, columns, work)


@dataclass(frozen=True)
class Oscillator3dParams:
    values: np.ndarray  # (n, constants + 2): the constants in NAMES order, then the stance balance

    def take(self, rows: np.ndarray) -> Oscillator3dParams:
        return Oscillator3dParams(self.values[rows])


class Oscillator3d:
    """The 3-D oscillator for a batch of model-C robots (state: every neuron's u, then its v)."""

    kind = "oscillator-3d"

    def __init__(self, morph: Morphology):
        require_servo_model_c(morph, "the 3-D oscillator")
        self.morph = morph
        self.joints = morph.actuated_joints
        names = observation_names(self.joints, spatial=True)
        self.roles = np.array([ROLES[j.split("_", 1)[1]] for j in self.joints], np.int64)
        self.columns = np.array(
            [names.index(c) for c in ("root_roll", "root_pitch", "ext1_left_foot", "ext2_right_foot")],
            np.int64,
        )

    def genome_fields(self) -> list[GenomeField]:
        return constant_fields(CONSTANTS)

    def params(self, genes: dict[str, np.ndarray], torque_limit: np.ndarray) -> Oscillator3dParams:
        return Oscillator3dParams(balanced_values(CONSTANTS, self.morph, genes))

    def init_state(
        self, params: Oscillator3dParams, genes: dict[str, np.ndarray] | None = None
    ) -> np.ndarray:
        """(n, 28): u then v; the left hip flexor and the lateral left neuron start apart, so that
        the network leaves its symmetric rest."""
        state = np.zeros((params.values.shape[0], 2 * NEURONS))
        state[:, 0] = params.values[:, INITIAL_HIP]
        state[:, 12] = params.values[:, INITIAL_LATERAL]
        return state

    def act(
        self, params: Oscillator3dParams, obs: np.ndarray, state: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray]:
        observed = np.ascontiguousarray(obs, float)
        new = np.array(state, float, order="C", copy=True)
        targets = np.zeros((observed.shape[0], len(self.joints)))
        values = np.ascontiguousarray(params.values, float)
        step_rows(values, observed, new, targets, dt, self.roles, self.columns)
        return targets, new

    def to_json(self, params: Oscillator3dParams, i: int) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "outputs": list(self.joints),
            **constants_to_json(CONSTANTS, params.values[i]),
        }

    def from_json(self, data: dict[str, Any]) -> Oscillator3dParams:
        return Oscillator3dParams(balanced_from_json(CONSTANTS, self.morph, data))


__all__ = ["CONSTANTS", "NAMES", "Oscillator3d", "Oscillator3dParams"]
