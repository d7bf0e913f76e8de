"""The mirrored layered network (paper Sec. II-B, Fig. 3-5, eq. 1-3).

Inputs: the joint angles, scaled by 2/pi so that they span about [-1, 1], the
feet's floor forces ext1, ext2 in body weights, and a constant bias input of 1
(the paper's eq. 1 has no bias; without one a robot at rest with straight legs
could only output zero torque). No velocities, accelerations or ZMP.

Two hidden layers of sigmoid neurons run in parallel. Hidden layer 1 sees the
state x; hidden layer 2 applies the same weights to the mirrored state M x,
the legs exchanged (Fig. 4). The output layer's weights from hidden layer 2 are
those from hidden layer 1, mirrored the same way, so that

    tau(M x) = M_tau tau(x)   exactly,

i.e. the same posture on the other leg gives the same action on the other leg
(Fig. 5). With u1 = V h1 and u2 = V h2 the output activation is
a = u1 + S (u2 permuted), tau = tau_max * 2 * (sigmoid(a) - 0.5) (eq. 2-3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from bipedevo.config import NetworkConfig
from bipedevo.controllers.base import matvec, mirror_maps
from bipedevo.genome import GenomeField
from bipedevo.simulation.morphology import Morphology
from bipedevo.simulation.readout import observation_names

ANGLE_SCALE = 2.0 / math.pi


def _sigmoid(a: np.ndarray) -> np.ndarray:
    """1 / (1 + e^-a) (eq. 2), in the tanh form that cannot overflow."""
    return 0.5 + 0.5 * np.tanh(0.5 * a)


@dataclass(frozen=True)
class NetworkParams:
    w_hidden: np.ndarray  # (n, inputs + 1, hidden): inputs in observation order, then the bias
    w_out: np.ndarray  # (n, hidden, joints): hidden layer 1 -> outputs
    torque_limit: np.ndarray  # (n, 1)

    def take(self, rows: np.ndarray) -> NetworkParams:
        return NetworkParams(self.w_hidden[rows], self.w_out[rows], self.torque_limit[rows])


class MirroredNetwork:
    kind = "network"

    def __init__(self, cfg: NetworkConfig, morph: Morphology):
        self.cfg = cfg
        self.joints = morph.actuated_joints
        # the joint angles and the two feet: the paper's inputs
        self.inputs = [*(f"theta_{j}" for j in self.joints), "ext1_left_foot", "ext2_right_foot"]
        scales = [*(ANGLE_SCALE for _ in self.joints), 1.0, 1.0]
        self.obs_scale = np.array(scales)
        names = observation_names(self.joints)
        self.obs_columns = np.array([names.index(name) for name in self.inputs], np.int64)
        # the whole observation's leg exchange, restricted to the inputs: input i's mirror image
        # is the input reading column obs_perm[column i] (every input's image is an input too)
        obs_perm, obs_sign, self.tau_perm, self.tau_sign = mirror_maps(morph)
        position = {int(column): i for i, column in enumerate(self.obs_columns)}
        self.obs_perm = np.array([position[int(obs_perm[c])] for c in self.obs_columns], np.int64)
        self.obs_sign = obs_sign[self.obs_columns]

    def genome_fields(self) -> list[GenomeField]:
        c = self.cfg
        n_in, nj = len(self.inputs) + 1, len(self.joints)
        return [
            GenomeField(
                "w_hidden",
                c.weight_bits,
                -c.ranges.weight,
                c.ranges.weight,
                (n_in, c.hidden),
                f"input ({', '.join(self.inputs)}, bias) -> hidden layer 1 weights",
            ),
            GenomeField(
                "w_out",
                c.weight_bits,
                -c.ranges.output,
                c.ranges.output,
                (c.hidden, nj),
                "hidden layer 1 -> output weights (hidden layer 2's are mirrored)",
            ),
        ]

    def params(self, genes: dict[str, np.ndarray], torque_limit: np.ndarray) -> NetworkParams:
        return NetworkParams(
            np.ascontiguousarray(genes["w_hidden"], float),
            np.ascontiguousarray(genes["w_out"], float),
            np.asarray(torque_limit, float).reshape(-1, 1),
        )

    def init_state(self, params: NetworkParams, genes: dict[str, np.ndarray] | None = None) -> np.ndarray:
        return np.zeros((params.w_hidden.shape[0], 0))

    def act(
        self, params: NetworkParams, obs: np.ndarray, state: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray]:
        x = obs[:, self.obs_columns] * self.obs_scale  # the inputs (Sec. II-B)
        mirrored = x[:, self.obs_perm] * self.obs_sign
        ones = np.ones((x.shape[0], 1))
        both = np.stack([np.concatenate([x, ones], 1), np.concatenate([mirrored, ones], 1)], axis=1)
        hidden = _sigmoid(matvec(params.w_hidden, both))  # (n, 2, hidden): layer 1, layer 2
        u = matvec(params.w_out, hidden)  # (n, 2, joints)
        a = u[:, 0] + u[:, 1][:, self.tau_perm] * self.tau_sign
        # eq. 2-3: tau_max * 2 * (sigmoid(a) - 0.5), computed as tau_max * tanh(a / 2), the same
        # function, whose oddness is exact in floating point: a mirrored hip gets exactly -tau
        torque = params.torque_limit * np.tanh(0.5 * a)
        return torque, state

    def to_json(self, params: NetworkParams, i: int) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "inputs": [*self.inputs, "bias"],
            "input_scale": [*self.obs_scale.tolist(), 1.0],
            "hidden": int(params.w_hidden.shape[2]),
            "outputs": list(self.joints),
            "w_hidden": params.w_hidden[i].tolist(),
            "w_out": params.w_out[i].tolist(),
            "mirror": {
                "input_permutation": self.obs_perm.tolist(),
                "input_sign": self.obs_sign.tolist(),
                "output_permutation": self.tau_perm.tolist(),
                "output_sign": self.tau_sign.tolist(),
            },
            "torque_limit": float(params.torque_limit[i, 0]),
        }

    def from_json(self, data: dict[str, Any]) -> NetworkParams:
        return NetworkParams(
            np.array([data["w_hidden"]], float),
            np.array([data["w_out"]], float),
            np.array([[data["torque_limit"]]], float),
        )
