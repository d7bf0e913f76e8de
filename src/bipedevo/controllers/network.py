"""The mirrored layered network (paper Sec. II-B, Fig. 3-5, eq. 1-3).

Inputs: the joint angles, scaled by 2/pi so that they span about [-1, 1], the
feet's floor forces ext1, ext2 in body weights, and a constant bias input of 1
(the paper's eq. 1 has no bias; without one a robot at rest with straight legs
could only output zero torque). No velocities, accelerations or ZMP.

With inputs = "paper+balance" (off by default) it also reads the hip's forward
speed and each foot's distance ahead of the hip, both in leg lengths (per
second): SIMBICON's v and d, the two quantities a walker needs to place its
foot after a push, which the paper's inputs show only once the push has moved
the joints or the feet. Exchanging the legs keeps the speed and exchanges the
feet.

With placement = true (off by default) a direct path beside the hidden layers
adds SIMBICON's foot placement to the hips' activations: each hip, weighted by
the other foot's share of the floor force (its leg swings while the other
stands), gains g_d d + g_v v, d the hip's distance ahead of the stance feet and
v its forward speed, both in leg lengths (per second), g_d and g_v evolved. On
model A's single hip (the right thigh against the left) this is
(share_left - share_right) (g_d d + g_v v): a robot pushed forward reaches
further with whichever leg swings. The network could learn this from the
balance inputs, but a 3-neuron sigmoid layer rarely does (studies/LOG.md);
the path hands evolution the two gains directly.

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
from bipedevo.controllers.servo import placement_feedback
from bipedevo.genome import GenomeField
from bipedevo.simulation.morphology import Morphology
from bipedevo.simulation.readout import observation_names

ANGLE_SCALE = 2.0 / math.pi
# what the placement path reads: the feet's floor forces (for the stance shares), the hip's
# forward speed and each foot's distance ahead of the hip
PLACEMENT_READS = (
    "ext1_left_foot",
    "ext2_right_foot",
    "root_forward_speed",
    "left_foot_x_from_hip",
    "right_foot_x_from_hip",
)
# each hip's weight on (the left foot's share, the right foot's): a hip swings its leg forward
# while the other foot stands; model A's one hip is the right thigh against the left, so the
# left foot's stance swings it forward (+) and the right foot's backward (-)
HIP_SHARE_WEIGHTS = {"hip": (1.0, -1.0), "left_hip": (0.0, 1.0), "right_hip": (1.0, 0.0)}
# the floor force (body weights) from which the feet's stance shares are their fractions of it;
# below it the shares fade with the force, to 0 in flight. A share that jumped to 1 at the first
# micronewton, or read noise on an unloaded foot's sensor as a stance, would switch the feedback
# on and off with the chatter of a landing (and a negative noisy reading is no force)
STANCE_FORCE = 0.25


def _sigmoid(a: np.ndarray) -> np.ndarray:
    """1 / (1 + e^-a) (eq. 2), in the tanh form that cannot overflow."""
    return 0.5 + 0.5 * np.tanh(0.5 * a)


@dataclass(frozen=True)
class NetworkParams:
    w_hidden: np.ndarray  # (n, inputs + 1, hidden): inputs in observation order, then the bias
    w_out: np.ndarray  # (n, hidden, joints): hidden layer 1 -> outputs
    torque_limit: np.ndarray  # (n, 1)
    placement: np.ndarray | None = None  # (n, 2): g_d, g_v of the foot placement path

    def take(self, rows: np.ndarray) -> NetworkParams:
        placement = None if self.placement is None else self.placement[rows]
        return NetworkParams(self.w_hidden[rows], self.w_out[rows], self.torque_limit[rows], placement)


class MirroredNetwork:
    kind = "network"

    def __init__(self, cfg: NetworkConfig, morph: Morphology):
        self.cfg = cfg
        self.joints = morph.actuated_joints
        # the joint angles and the two feet: the paper's inputs
        self.inputs = [*(f"theta_{j}" for j in self.joints), "ext1_left_foot", "ext2_right_foot"]
        scales = [*(ANGLE_SCALE for _ in self.joints), 1.0, 1.0]
        if cfg.inputs == "paper+balance":
            self.inputs += ["root_forward_speed", "left_foot_x_from_hip", "right_foot_x_from_hip"]
            scales += [1.0 / morph.leg_length] * 3
        self.obs_scale = np.array(scales)
        names = observation_names(self.joints)
        self.obs_columns = np.array([names.index(name) for name in self.inputs], np.int64)
        # the whole observation's leg exchange, restricted to the inputs: input i's mirror image
        # is the input reading column obs_perm[column i] (every input's image is an input too)
        obs_perm, obs_sign, self.tau_perm, self.tau_sign = mirror_maps(morph)
        position = {int(column): i for i, column in enumerate(self.obs_columns)}
        self.obs_perm = np.array([position[int(obs_perm[c])] for c in self.obs_columns], np.int64)
        self.obs_sign = obs_sign[self.obs_columns]
        # the placement path's reads (observation columns) and each joint's weight on the two
        # feet's stance shares: a hip moves with the other foot's share, a knee not at all
        self.placement_columns = np.array([names.index(name) for name in PLACEMENT_READS], np.int64)
        self.placement_weights = np.array([HIP_SHARE_WEIGHTS.get(joint, (0.0, 0.0)) for joint in self.joints])
        self.leg_length = morph.leg_length

    def genome_fields(self) -> list[GenomeField]:
        c = self.cfg
        n_in, nj = len(self.inputs) + 1, len(self.joints)
        return [
            GenomeField(
                "w_hidden",
                c.weight_bits,
                -c.weight_range,
                c.weight_range,
                (n_in, c.hidden),
                f"input ({', '.join(self.inputs)}, bias) -> hidden layer 1 weights",
            ),
            GenomeField(
                "w_out",
                c.weight_bits,
                -c.output_range,
                c.output_range,
                (c.hidden, nj),
                "hidden layer 1 -> output weights (hidden layer 2's are mirrored)",
            ),
            *(self._placement_fields() if c.placement else []),
        ]

    def _placement_fields(self) -> list[GenomeField]:
        c = self.cfg
        span = (-c.placement_range, c.placement_range)
        return [
            GenomeField(
                "placement_d", c.weight_bits, *span, (), "swing hip activation per leg length of hip ahead"
            ),
            GenomeField(
                "placement_v", c.weight_bits, *span, (), "swing hip activation per leg length/s of speed"
            ),
        ]

    def params(self, genes: dict[str, np.ndarray], torque_limit: np.ndarray) -> NetworkParams:
        return NetworkParams(
            np.ascontiguousarray(genes["w_hidden"], float),
            np.ascontiguousarray(genes["w_out"], float),
            np.asarray(torque_limit, float).reshape(-1, 1),
            self._placement(genes),
        )

    def _placement(self, genes: dict[str, np.ndarray]) -> np.ndarray | None:
        if not self.cfg.placement:
            return None
        return np.stack([genes["placement_d"], genes["placement_v"]], axis=1).astype(float)

    def placement_activation(self, params: NetworkParams, obs: np.ndarray) -> np.ndarray:
        """(n, joints) what the placement path adds to the output activations (zero in flight).
        Each foot's stance share: its force (>= 0) over the feet's total, or over STANCE_FORCE
        body weights where they carry less."""
        assert params.placement is not None
        reads = obs[:, self.placement_columns]
        left, right = np.maximum(reads[:, 0], 0.0), np.maximum(reads[:, 1], 0.0)
        stance_total = np.maximum(left + right, STANCE_FORCE)
        share = np.stack([left / stance_total, right / stance_total], axis=1)
        # the hip's distance ahead of the stance feet and its speed, in leg lengths (per second)
        feedback = placement_feedback(params.placement, share, reads[:, 3:5], reads[:, 2], self.leg_length)
        w = self.placement_weights
        return (share[:, :1] * w[:, 0] + share[:, 1:] * w[:, 1]) * feedback[:, None]

    def init_state(self, params: NetworkParams, genes: dict[str, np.ndarray] | None = None) -> np.ndarray:
        return np.zeros((params.w_hidden.shape[0], 0))

    def act(
        self, params: NetworkParams, obs: np.ndarray, state: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray]:
        x = obs[:, self.obs_columns] * self.obs_scale  # the inputs (Sec. II-B; balance: also v, d)
        mirrored = x[:, self.obs_perm] * self.obs_sign
        ones = np.ones((x.shape[0], 1))
        both = np.stack([np.concatenate([x, ones], 1), np.concatenate([mirrored, ones], 1)], axis=1)
        hidden = _sigmoid(matvec(params.w_hidden, both))  # (n, 2, hidden): layer 1, layer 2
        u = matvec(params.w_out, hidden)  # (n, 2, joints)
        a = u[:, 0] + u[:, 1][:, self.tau_perm] * self.tau_sign
        if params.placement is not None:
            a = a + self.placement_activation(params, obs)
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
            **({} if params.placement is None else self._placement_json(params.placement[i])),
        }

    def _placement_json(self, gains: np.ndarray) -> dict[str, Any]:
        return {
            "placement": {
                "gains": gains.tolist(),  # g_d, g_v
                "reads": list(PLACEMENT_READS),
                "leg_length": self.leg_length,
                "stance_force": STANCE_FORCE,
                "share_weights": self.placement_weights.tolist(),  # per output: (left, right) share
            }
        }

    def from_json(self, data: dict[str, Any]) -> NetworkParams:
        return NetworkParams(
            np.array([data["w_hidden"]], float),
            np.array([data["w_out"]], float),
            np.array([[data["torque_limit"]]], float),
            np.array([data["placement"]["gains"]], float) if self.cfg.placement else None,
        )
