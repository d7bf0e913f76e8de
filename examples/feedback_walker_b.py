"""A reference feedback walker for model B: the body is walkable, whatever the oscillator does.

Not a preset and not part of the paper's method: a SIMBICON-style controller
(Yin, Loken & van de Panne 2007) with fixed parameters, used by the tests to
prove that the default model B can walk, so that a change that makes the body
unwalkable fails CI (issue: "the paper's second experiment walks").

Structure, per control step (5 ms):

- a two-state machine, left or right stance, switched when the swing foot
  lands after at least `min_swing` seconds in the air;
- the swing hip servoes the swing thigh's *absolute* angle (from the vertical)
  to theta0 + c_d * d + c_v * v, where d is the hip's distance ahead of the
  stance foot and v the hip's forward speed (SIMBICON's balance feedback);
- the stance hip holds the trunk: tau_trunk = k_p (phi_d - phi) - k_d phi_dot,
  applied as tau_stance = tau_trunk - tau_swing, so that the trunk receives
  exactly tau_trunk from the two hips together;
- both knees follow gentle PDs (the swing knee bent, the stance knee nearly
  straight): under the 5 ms hold a knee damping gain above ~0.05 N·m·s/rad
  destabilises a 40 g shank.

Run it: python examples/feedback_walker_b.py
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from bipedevo.config import SimConfig
from bipedevo.simulation.morphology import Morphology
from bipedevo.simulation.numpy_loop import rollout
from bipedevo.simulation.results import InitialState, RolloutResult

# observation columns of model B (bipedevo.simulation.readout.observation_names)
L_KNEE, L_HIP, R_HIP, R_KNEE = 0, 1, 2, 3
L_FORCE, R_FORCE, PITCH, PITCH_RATE = 4, 5, 6, 7
RATES = slice(8, 12)
SPEED, L_FOOT_X, R_FOOT_X = 12, 13, 14


@dataclass(frozen=True)
class WalkerGains:
    """The controller's constants, fixed: found by a random search around CMA-ES's gains for the
    soft floor, on the default model B and floor (config version 2's hard floor)."""

    theta0: float = -0.328  # swing thigh's target angle, rad forward of the vertical
    c_d: float = -2.134  # rad per m of hip ahead of the stance foot
    c_v: float = -0.537  # rad per m/s of forward speed
    hip_kp: float = 2.139  # N·m/rad
    hip_kd: float = 0.05  # N·m·s/rad
    trunk_pitch: float = 0.026  # target trunk pitch, rad (forward lean positive)
    trunk_kp: float = 6.582
    trunk_kd: float = 0.114
    swing_knee: float = 0.386  # rad
    stance_knee: float = 0.067
    knee_kp: float = 3.739
    knee_kd: float = 0.004
    min_swing: float = 0.055  # s

    def vector(self) -> np.ndarray:
        return np.array([getattr(self, f.name) for f in fields(self)])

    @classmethod
    def from_vector(cls, v: np.ndarray) -> WalkerGains:
        return cls(*(float(x) for x in v))


class FeedbackWalker:
    """The controller for a batch of robots, each with its own gains (rows of a (n, 13) array)."""

    def __init__(self, gains: np.ndarray, dt: float, torque_limit: float = 2.0):
        self.g = np.atleast_2d(np.asarray(gains, float))
        self.dt, self.limit = dt, torque_limit

    def init_state(self, n: int) -> np.ndarray:
        """State columns: stance foot (0 left, 1 right), time since the last switch."""
        return np.zeros((n, 2))

    def act(self, obs: np.ndarray, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        g = self.g
        theta0, c_d, c_v, hip_kp, hip_kd = (g[:, i] for i in range(5))
        trunk_pitch, trunk_kp, trunk_kd = g[:, 5], g[:, 6], g[:, 7]
        swing_knee, stance_knee, knee_kp, knee_kd, min_swing = (g[:, i] for i in range(8, 13))
        stance, timer = state[:, 0].copy(), state[:, 1] + self.dt
        # switch when the swing foot carries weight after a real swing
        swing_force = np.where(stance == 0, obs[:, R_FORCE], obs[:, L_FORCE])
        switch = (timer > min_swing) & (swing_force > 0.05)
        stance = np.where(switch, 1 - stance, stance)
        timer = np.where(switch, 0.0, timer)
        left = stance == 0
        pitch, pitch_rate, rates = obs[:, PITCH], obs[:, PITCH_RATE], obs[:, RATES]
        stance_foot_x = np.where(left, obs[:, L_FOOT_X], obs[:, R_FOOT_X])
        d, v = -stance_foot_x, obs[:, SPEED]  # hip ahead of the stance foot, hip speed
        swing_hip = np.where(left, obs[:, R_HIP], obs[:, L_HIP])
        swing_hip_rate = np.where(left, rates[:, 2], rates[:, 1])
        target = theta0 + c_d * d + c_v * v  # absolute thigh angle = hip angle - trunk pitch
        tau_swing = hip_kp * (target - (swing_hip - pitch)) - hip_kd * (swing_hip_rate - pitch_rate)
        tau_trunk = trunk_kp * (trunk_pitch - pitch) - trunk_kd * pitch_rate
        tau_stance = tau_trunk - tau_swing
        knee_target_l = np.where(left, stance_knee, swing_knee)
        knee_target_r = np.where(left, swing_knee, stance_knee)
        tau = np.empty((obs.shape[0], 4))
        tau[:, L_KNEE] = knee_kp * (knee_target_l - obs[:, L_KNEE]) - knee_kd * rates[:, 0]
        tau[:, R_KNEE] = knee_kp * (knee_target_r - obs[:, R_KNEE]) - knee_kd * rates[:, 3]
        tau[:, L_HIP] = np.where(left, tau_stance, tau_swing)
        tau[:, R_HIP] = np.where(left, tau_swing, tau_stance)
        return np.clip(tau, -self.limit, self.limit), np.stack([stance, timer], axis=1)


def start_state(n: int) -> InitialState:
    """Left foot in stance, right leg a little behind, walking speed 0.2 m/s."""
    angles = np.tile([0.05, 0.15, -0.15, 0.2], (n, 1))  # left knee, left hip, right hip, right knee
    return InitialState(np.zeros(n), angles, np.full(n, 0.2), np.zeros(n), np.zeros((n, 4)))


def walk(
    gains: np.ndarray,
    sim: SimConfig | None = None,
    morph: Morphology | None = None,
    trace: bool = False,
    threads: int = 0,
) -> RolloutResult:
    """Simulate the default model B (or morph) under each row of gains."""
    sim = sim or SimConfig()
    morph = morph or Morphology(model="B", shank_length=0.14, torque_limit=2.0)
    gains = np.atleast_2d(gains)
    n = gains.shape[0]
    walker = FeedbackWalker(gains, sim.control_dt, morph.torque_limit)
    return rollout([morph] * n, start_state(n), walker.act, walker.init_state(n), sim, threads, trace)


def main() -> None:
    result = walk(WalkerGains().vector())
    steps = len(result.step_lengths[0])
    print(
        f"model B, reference feedback walker: {result.distance[0]:.2f} m in {result.end_time[0]:.2f} s, "
        f"{steps} steps, ended: {result.reason[0]}"
    )


if __name__ == "__main__":
    main()
