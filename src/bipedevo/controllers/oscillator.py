"""The Matsuoka–Taga neural oscillator (paper Sec. IV, Fig. 10, eq. 7-9).

Each neuron i (Matsuoka 1985; Taga 1995):

    tau_u   du_i/dt = -u_i - sum_j w_ij y_j - beta v_i + u0 + sum_k FB_ik
    tau_v   dv_i/dt = -v_i + y_i
            y_i     = max(0, u_i)

The paper prints "-v_i - y_i" in eq. 8; the model it cites has "+ y_i" (the
self-inhibition grows with the output), which is what we use (docs/paper.md).

Structure (docs/controllers.md has the table): one flexor/extensor half-centre
per actuated joint of model B, in chain order left knee, left hip, right hip,
right knee; neuron 2j is joint j's flexor, 2j+1 its extensor. Weights are
inhibitory when positive (the minus sign of eq. 7). Every constant is per joint
type (hip, knee) and shared by both legs, so exchanging the legs maps the
network onto itself:

- mutual inhibition inside each pair (w_pair);
- left-right coupling of the hips (c_hips) and of the knees (c_knees),
  flexor to flexor and extensor to extensor;
- hip -> knee (c_hip_knee) and knee -> hip (c_knee_hip) inside a leg;
- feedback FB to a joint's flexor, and its negative to the extensor, from the
  own leg's hip and knee angles, the other hip's angle, both feet's forces and
  the upper body's pitch (Taga's trunk angle; no velocities, as the paper says);
- torque = gain * (y_flexor - y_extensor), clipped to the torque limit.

The ODE is integrated with classical RK4 over each control step, with the
feedback held for the step (a zero-order hold of the sensors).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from bipedevo.config import OscillatorConfig
from bipedevo.controllers import servo
from bipedevo.genome import GenomeField
from bipedevo.simulation.morphology import Morphology

JOINTS = ("left_knee", "left_hip", "right_hip", "right_knee")
TYPES = ("hip", "knee")
SOURCES = ("own_hip", "own_knee", "other_hip", "own_foot", "other_foot", "trunk_pitch")
_TYPE_OF = np.array([1, 0, 0, 1])  # joint -> index in TYPES
# observation columns: 0..3 joints in chain order, 4 left foot, 5 right foot, 6 trunk pitch
_OWN_HIP, _OWN_KNEE, _OTHER_HIP = (
    np.array([1, 1, 2, 2]),
    np.array([0, 0, 3, 3]),
    np.array([2, 2, 1, 1]),
)
_OWN_FOOT, _OTHER_FOOT = np.array([4, 4, 5, 5]), np.array([5, 5, 4, 4])
NEURONS = 2 * len(JOINTS)
_AIR, _STANCE = slice(2 * NEURONS, 2 * NEURONS + 2), 2 * NEURONS + 2  # phase-reset state columns
_HIP_MASK = np.array([0.0, 1.0, 1.0, 0.0])  # joints in chain order: the hips
# u and v columns with the legs exchanged: joint j <-> 3 - j, flexor and extensor kept
_NEURON_MIRROR = np.array([2 * (len(JOINTS) - 1 - j) + r for j in range(len(JOINTS)) for r in (0, 1)])
_MIRROR = np.concatenate([_NEURON_MIRROR, NEURONS + _NEURON_MIRROR])


@dataclass(frozen=True)
class OscillatorParams:
    """Batch-first constants; w is the full (n, 8, 8) connection matrix, rows receiving."""

    tau_u: np.ndarray  # (n, 8)
    tau_v: np.ndarray  # (n, 8)
    beta: np.ndarray  # (n, 8)
    tonic: np.ndarray  # (n, 8) u0
    w: np.ndarray  # (n, 8 receiving, 8 sending)
    feedback: np.ndarray  # (n, 4 joints, 6 sources)
    gain: np.ndarray  # (n, 4)
    torque_limit: np.ndarray  # (n, 1)
    initial_u: np.ndarray  # (n, 8)
    # drive = "servo": target = bias + amplitude * output, servo kp, kd; all (n, 4) per joint
    amplitude: np.ndarray | None = None
    bias: np.ndarray | None = None
    kp: np.ndarray | None = None
    kd: np.ndarray | None = None
    posture: np.ndarray | None = None  # (n, 3): k_p, k_d, phi0 of the posture reflex
    placement: np.ndarray | None = None  # (n, 2): c_d, c_v of the foot placement

    def take(self, rows: np.ndarray) -> OscillatorParams:
        values = {f: getattr(self, f) for f in self.__dataclass_fields__}
        return OscillatorParams(**{f: None if v is None else v[rows] for f, v in values.items()})  # type: ignore[arg-type]

    @property
    def system(self) -> np.ndarray:
        """(n, 24, 16) matrix S with d[u, v]/dt = [u, v, y] @ S + [u0 + FB, 0] / [tau_u, tau_v].

        Eq. 7-9 are linear in (u, v, y); one stacked product per derivative is
        far cheaper than the equations term by term.
        """
        n = self.tau_u.shape[0]
        s = np.zeros((n, 3 * NEURONS, 2 * NEURONS))
        eye = np.arange(NEURONS)
        s[:, eye, eye] = -1.0 / self.tau_u  # -u / tau_u
        s[:, NEURONS + eye, eye] = -self.beta / self.tau_u  # -beta v / tau_u
        s[:, NEURONS + eye, NEURONS + eye] = -1.0 / self.tau_v  # -v / tau_v
        s[:, 2 * NEURONS :, :NEURONS] = -self.w / self.tau_u[:, None, :]  # -sum_j w_ij y_j / tau_u
        s[:, 2 * NEURONS + eye, NEURONS + eye] = 1.0 / self.tau_v  # +y / tau_v
        return s


def connection_matrix(
    w_pair: np.ndarray,
    c_hips: np.ndarray,
    c_knees: np.ndarray,
    c_hip_knee: np.ndarray,
    c_knee_hip: np.ndarray,
) -> np.ndarray:
    """The (n, 8, 8) weights w[i, j] from neuron j to neuron i, from the per-type constants."""
    n = w_pair.shape[0]
    w = np.zeros((n, NEURONS, NEURONS))
    for j in range(len(JOINTS)):
        f, e = 2 * j, 2 * j + 1
        w[:, f, e] = w[:, e, f] = w_pair[:, _TYPE_OF[j]]
    lk, lh, rh, rk = range(4)
    for a, b, c in ((lh, rh, c_hips), (lk, rk, c_knees)):
        for role in (0, 1):
            w[:, 2 * a + role, 2 * b + role] = w[:, 2 * b + role, 2 * a + role] = c
    for hip, knee in ((lh, lk), (rh, rk)):
        for role in (0, 1):
            w[:, 2 * knee + role, 2 * hip + role] = c_hip_knee
            w[:, 2 * hip + role, 2 * knee + role] = c_knee_hip
    return w


class MatsuokaOscillator:
    kind = "oscillator"

    def __init__(self, cfg: OscillatorConfig, morph: Morphology):
        if morph.model != "B":
            raise ValueError(
                "the neural oscillator is defined for model B, whose hips are both joints "
                "(paper Sec. IV); use controller.kind = 'network' for model A"
            )
        self.cfg = cfg
        self.joints = morph.actuated_joints
        self.leg_length = morph.leg_length
        self._cached: tuple[OscillatorParams, np.ndarray] | None = None

    def genome_fields(self) -> list[GenomeField]:
        c, b = self.cfg, self.cfg.param_bits
        t = (len(TYPES),)
        return [
            GenomeField(
                "tau_u",
                b,
                *c.ranges.tau,
                t,
                "time constant of the inner state, per type (hip, knee), s",
            ),
            GenomeField("tau_v", b, *c.ranges.tau_adapt, t, "time constant of the adaptation, per type, s"),
            GenomeField("beta", b, *c.ranges.beta, t, "adaptation gain, per type"),
            GenomeField("tonic", b, *c.ranges.tonic, t, "constant external input u0, per type"),
            GenomeField("w_pair", b, *c.ranges.inhibition, t, "flexor-extensor mutual inhibition, per type"),
            GenomeField("c_hips", b, *c.ranges.coupling, (), "left-right hip coupling"),
            GenomeField("c_knees", b, *c.ranges.coupling, (), "left-right knee coupling"),
            GenomeField("c_hip_knee", b, *c.ranges.coupling, (), "hip -> knee coupling inside a leg"),
            GenomeField("c_knee_hip", b, *c.ranges.coupling, (), "knee -> hip coupling inside a leg"),
            GenomeField(
                "feedback",
                b,
                *c.ranges.feedback,
                (len(TYPES), len(SOURCES)),
                "feedback gains per type from: own hip, own knee, other hip angle, own, other foot "
                "force, trunk pitch",
            ),
            *(self._servo_fields() if c.drive == "servo" else [self._gain_field()]),
            *(self._posture_fields() if c.posture else []),
            *(self._placement_fields() if c.placement else []),
            GenomeField(
                "initial_u",
                c.state_bits,
                *c.ranges.initial_u,
                (NEURONS,),
                "inner state u of each neuron at t = 0 (v starts at 0)",
            ),
        ]

    def _gain_field(self) -> GenomeField:
        c = self.cfg
        return GenomeField(
            "gain",
            c.param_bits,
            *c.ranges.gain,
            (len(TYPES),),
            "torque per unit of (y_flexor - y_extensor), per type, N·m",
        )

    def _servo_fields(self) -> list[GenomeField]:
        c, b, t = self.cfg, self.cfg.param_bits, (len(TYPES),)
        frame = "thigh from the vertical" if c.thigh_angle == "absolute" else "hip angle"
        return [
            GenomeField("amplitude", b, *c.ranges.amplitude, t, "target rad per unit of y_flex - y_ext"),
            GenomeField("hip_bias", b, *c.ranges.hip_bias, (), f"hip target at zero output ({frame}), rad"),
            GenomeField("knee_bias", b, *c.ranges.knee_bias, (), "knee servo target at zero output, rad"),
            GenomeField("servo_kp", b, *c.ranges.servo_kp, t, "servo stiffness per type, N·m/rad"),
            GenomeField("hip_kd", b, *c.ranges.hip_kd, (), "hip servo damping, N·m·s/rad"),
            GenomeField("knee_kd", b, *c.ranges.knee_kd, (), "knee servo damping, N·m·s/rad"),
        ]

    def _placement_fields(self) -> list[GenomeField]:
        c, b = self.cfg, self.cfg.param_bits
        return [
            GenomeField(
                "placement_d", b, *c.ranges.placement_d, (), "hip target per m of hip ahead of the feet"
            ),
            GenomeField("placement_v", b, *c.ranges.placement_v, (), "hip target per m/s of forward speed"),
        ]

    def _posture_fields(self) -> list[GenomeField]:
        c, b = self.cfg, self.cfg.param_bits
        return [
            GenomeField("posture_kp", b, *c.ranges.posture_kp, (), "trunk posture stiffness, N·m/rad"),
            GenomeField("posture_kd", b, *c.ranges.posture_kd, (), "trunk posture damping, N·m·s/rad"),
            GenomeField("posture_pitch", b, *c.ranges.posture_pitch, (), "trunk pitch held, rad (forward +)"),
        ]

    def params(self, genes: dict[str, np.ndarray], torque_limit: np.ndarray) -> OscillatorParams:
        per_neuron = np.repeat(_TYPE_OF, 2)
        per_type = {k: np.asarray(genes[k], float) for k in ("tau_u", "tau_v", "beta", "tonic")}
        n = per_type["tau_u"].shape[0]
        servo_params: dict[str, np.ndarray | None] = {"amplitude": None, "bias": None, "kp": None, "kd": None}
        if self.cfg.drive == "servo":
            gain = np.zeros((n, len(TYPES)))
            by_type = lambda hip, knee: np.stack([hip, knee], axis=1)[:, _TYPE_OF]  # noqa: E731
            servo_params = {
                "amplitude": np.asarray(genes["amplitude"], float)[:, _TYPE_OF],
                "bias": by_type(genes["hip_bias"], genes["knee_bias"]),
                "kp": np.asarray(genes["servo_kp"], float)[:, _TYPE_OF],
                "kd": by_type(genes["hip_kd"], genes["knee_kd"]),
            }
        else:
            gain = np.asarray(genes["gain"], float)
        placement = None
        if self.cfg.placement:
            placement = np.stack([genes["placement_d"], genes["placement_v"]], axis=1).astype(float)
        posture = None
        if self.cfg.posture:
            posture = np.stack(
                [genes["posture_kp"], genes["posture_kd"], genes["posture_pitch"]], axis=1
            ).astype(float)
        w = connection_matrix(
            genes["w_pair"],
            genes["c_hips"],
            genes["c_knees"],
            genes["c_hip_knee"],
            genes["c_knee_hip"],
        )
        return OscillatorParams(
            tau_u=per_type["tau_u"][:, per_neuron],
            tau_v=per_type["tau_v"][:, per_neuron],
            beta=per_type["beta"][:, per_neuron],
            tonic=per_type["tonic"][:, per_neuron],
            w=np.ascontiguousarray(np.swapaxes(w, 1, 2)),  # stored sending-first for matvec
            feedback=np.asarray(genes["feedback"], float)[:, _TYPE_OF],
            gain=gain[:, _TYPE_OF],
            torque_limit=np.asarray(torque_limit, float).reshape(-1, 1),
            initial_u=np.asarray(genes["initial_u"], float),
            posture=posture,
            placement=placement,
            **servo_params,
        )

    def init_state(self, params: OscillatorParams, genes: dict[str, np.ndarray] | None = None) -> np.ndarray:
        """State columns: u of the 8 neurons, then v of the 8 neurons; with phase_reset also
        each foot's time in the air (left, right), s, and the stance foot the last touchdown
        chose (0 left, 1 right). With phase_reset the evolved u(0) is the state of a left
        stance: a robot that starts on its right foot (the lower one at t = 0, from the
        initial pose in genes) starts from its mirror image, as after a right touchdown."""
        z = np.concatenate([params.initial_u, np.zeros_like(params.initial_u)], axis=1)
        if not self.cfg.phase_reset:
            return z
        n = z.shape[0]
        right = self._starts_on_right_foot(genes) if genes is not None else np.zeros(n, bool)
        z[right] = z[right][:, _MIRROR]
        return np.concatenate([z, np.zeros((n, 2)), right[:, None].astype(float)], axis=1)

    def _starts_on_right_foot(self, genes: dict[str, np.ndarray]) -> np.ndarray:
        """Whether the right foot is the lower at t = 0 (level within 1 mm: the left, as the
        rollout's tie rule has it)."""
        shank = np.asarray(genes["shank_length"], float)
        thigh = self.leg_length - shank
        pitch = np.asarray(genes["init_root_pitch"], float)

        def depth(hip: np.ndarray, knee: np.ndarray) -> np.ndarray:
            a = hip - pitch  # the thigh from the vertical; the shank folds back by the knee angle
            return thigh * np.cos(a) + shank * np.cos(a - knee)

        left = depth(genes["init_angle_left_hip"], genes["init_angle_left_knee"])
        right = depth(genes["init_angle_right_hip"], genes["init_angle_right_knee"])
        return np.asarray(right > left + 1e-3)

    def _reset_at_touchdown(self, params: OscillatorParams, obs: np.ndarray, state: np.ndarray) -> np.ndarray:
        """The state with the neurons reset where a foot has just landed after a swing."""
        air, stance = state[:, _AIR], state[:, _STANCE]
        contact = obs[:, [servo.LEFT_FORCE, servo.RIGHT_FORCE]] > self.cfg.touch_threshold
        landed = contact & (air >= self.cfg.phase_reset_swing - 1e-12)
        out = state.copy()
        out[:, _AIR] = np.where(contact, 0.0, air)
        # a touchdown chooses the next stance foot (the left one if both land at once)
        stance = np.where(landed[:, 1], 1.0, stance)
        out[:, _STANCE] = np.where(landed[:, 0], 0.0, stance)
        if landed.any():
            start = np.concatenate([params.initial_u, np.zeros_like(params.initial_u)], axis=1)
            mirrored = start[:, _MIRROR]
            out[landed[:, 0], : 2 * NEURONS] = start[landed[:, 0]]
            right_only = landed[:, 1] & ~landed[:, 0]
            out[right_only, : 2 * NEURONS] = mirrored[right_only]
        return out

    @staticmethod
    def feedback_input(params: OscillatorParams, obs: np.ndarray) -> np.ndarray:
        """(n, 8) sum_k FB_k per neuron: + to a joint's flexor, - to its extensor."""
        g = params.feedback
        fb = (
            g[:, :, 0] * obs[:, _OWN_HIP]
            + g[:, :, 1] * obs[:, _OWN_KNEE]
            + g[:, :, 2] * obs[:, _OTHER_HIP]
            + g[:, :, 3] * obs[:, _OWN_FOOT]
            + g[:, :, 4] * obs[:, _OTHER_FOOT]
            + g[:, :, 5] * obs[:, 6:7]
        )
        return np.stack([fb, -fb], axis=2).reshape(obs.shape[0], NEURONS)

    @staticmethod
    def derivative(system: np.ndarray, z: np.ndarray, drive: np.ndarray) -> np.ndarray:
        """d[u, v]/dt for states z = [u, v] (n, 16); drive = [(u0 + FB) / tau_u, 0]."""
        y = np.maximum(z[:, :NEURONS], 0.0)
        return np.matmul(np.concatenate([z, y], axis=1)[:, None, :], system)[:, 0, :] + drive

    def act(
        self, params: OscillatorParams, obs: np.ndarray, state: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray]:
        system = self._system(params)
        if self.cfg.phase_reset:
            state = self._reset_at_touchdown(params, obs, state)
            gait, state = state[:, 2 * NEURONS :].copy(), state[:, : 2 * NEURONS]
            gait[:, :2] += dt  # each foot's time in the air, counted to the next step
        share = None  # each foot's stance weight: only the posture and placement paths read it
        if self.cfg.posture or self.cfg.placement:
            share = (
                servo.latched_shares(gait[:, 2], obs) if self.cfg.phase_reset else servo.stance_shares(obs)
            )
        sensed = obs
        if self.cfg.thigh_angle == "absolute":
            sensed = obs.copy()
            sensed[:, [servo.LEFT_HIP, servo.RIGHT_HIP]] = servo.absolute_thigh_angles(obs)
        drive = np.concatenate(
            [
                (params.tonic + self.feedback_input(params, sensed)) / params.tau_u,
                np.zeros_like(params.tau_u),
            ],
            axis=1,
        )
        z = state
        k1 = self.derivative(system, z, drive)
        k2 = self.derivative(system, z + (0.5 * dt) * k1, drive)
        k3 = self.derivative(system, z + (0.5 * dt) * k2, drive)
        k4 = self.derivative(system, z + dt * k3, drive)
        z = z + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        y = np.maximum(z[:, :NEURONS], 0.0)
        output = y[:, 0::2] - y[:, 1::2]
        if self.cfg.drive == "servo":
            target = params.bias + params.amplitude * output
            if params.placement is not None:
                assert share is not None  # computed above whenever placement is on
                target = target + servo.placement_offset(obs, params.placement, share) * _HIP_MASK
            absolute = self.cfg.thigh_angle == "absolute"
            torque = servo.servo_torque(target, obs, params.kp, params.kd, absolute)  # type: ignore[arg-type]
        else:
            torque = params.gain * output
        if params.posture is not None:
            assert share is not None  # computed above whenever posture is on
            torque = servo.with_posture(torque, obs, params.posture, share)
        if self.cfg.phase_reset:
            z = np.concatenate([z, gait], axis=1)
        return np.clip(torque, -params.torque_limit, params.torque_limit), z

    def _system(self, params: OscillatorParams) -> np.ndarray:
        # the matrix is a pure function of the parameters: build it once per parameter batch
        if self._cached is None or self._cached[0] is not params:
            self._cached = (params, params.system)
        return self._cached[1]

    def to_json(self, params: OscillatorParams, i: int) -> dict[str, Any]:
        neurons = [f"{j}_{role}" for j in JOINTS for role in ("flexor", "extensor")]
        return {
            "kind": self.kind,
            "joints": list(JOINTS),
            "neurons": neurons,
            "observation": [
                *(f"theta_{j}" for j in JOINTS),
                "ext1_left_foot",
                "ext2_right_foot",
                "trunk_pitch",
            ],
            "feedback_sources": list(SOURCES),
            "tau_u": params.tau_u[i].tolist(),
            "tau_v": params.tau_v[i].tolist(),
            "beta": params.beta[i].tolist(),
            "tonic": params.tonic[i].tolist(),
            "w": np.swapaxes(params.w[i], 0, 1).tolist(),  # w[receiving][sending]
            "feedback": params.feedback[i].tolist(),
            "gain": params.gain[i].tolist(),
            "initial_u": params.initial_u[i].tolist(),
            "initial_v": [0.0] * NEURONS,
            "torque_limit": float(params.torque_limit[i, 0]),
            "integration": "RK4 over each control step, feedback held for the step",
            "drive": self.cfg.drive,
            "thigh_angle": self.cfg.thigh_angle,
            # which of the servo paths run, and the phase reset's touchdown rule (docs/export.md)
            "mechanisms": {
                "posture": bool(self.cfg.posture),
                "phase_reset": bool(self.cfg.phase_reset),
                "placement": bool(self.cfg.placement),
            },
            "phase_reset_swing": float(self.cfg.phase_reset_swing),
            "touch_threshold": float(self.cfg.touch_threshold),
            **{
                k: getattr(params, k)[i].tolist()
                for k in ("amplitude", "bias", "kp", "kd", "posture", "placement")
                if getattr(params, k) is not None
            },
        }

    def from_json(self, data: dict[str, Any]) -> OscillatorParams:
        w = np.array([data["w"]], float)
        return OscillatorParams(
            tau_u=np.array([data["tau_u"]], float),
            tau_v=np.array([data["tau_v"]], float),
            beta=np.array([data["beta"]], float),
            tonic=np.array([data["tonic"]], float),
            w=np.ascontiguousarray(np.swapaxes(w, 1, 2)),
            feedback=np.array([data["feedback"]], float),
            gain=np.array([data["gain"]], float),
            torque_limit=np.array([[data["torque_limit"]]], float),
            initial_u=np.array([data["initial_u"]], float),
            **{
                k: np.array([data[k]], float)
                for k in ("amplitude", "bias", "kp", "kd", "posture", "placement")
                if k in data
            },
        )
