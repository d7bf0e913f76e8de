"""Joint servos and the stance-gated trunk posture reflex of model B's oscillator controller.

Two mechanisms the paper does not describe and the literature it cites uses
(docs/paper.md, docs/controllers.md):

- **A servo per joint.** PINO's joints are hobby servos: position-controlled
  actuators that take a target angle, not a torque. With `drive = "servo"` the
  oscillator's output sets a target angle, and a digital PD servo, updated once
  per control period and limited to the torque limit, turns it into torque. The
  servo's damping reads its own joint's speed, as a real servo does; the
  oscillator itself still sees no velocity (paper Sec. IV).
- **Foot placement** (SIMBICON's balance feedback): the hip targets move
  with the hip's distance ahead of the stance foot and its forward speed, so
  that a robot falling forward reaches further with its swing leg.
- **A posture reflex** (Taga 1995's posture controller beside the rhythm
  generator): the stance hip holds the trunk at a pitch phi0 with
  tau_trunk = -(k_p (phi - phi0) + k_d phi_dot), from a trunk angle sensor and
  a gyro. As in SIMBICON, the stance hip applies tau_trunk minus the swing hip's
  torque, so that the trunk receives tau_trunk from the two hips together; the
  stance weight of each hip is its foot's share of the floor force, so double
  support blends and a robot in flight has no posture torque at all.
"""

from __future__ import annotations

import numpy as np

# observation columns (bipedevo.simulation.readout.observation_names) of model B
PITCH, PITCH_RATE = 6, 7
RATES = slice(8, 12)
LEFT_FORCE, RIGHT_FORCE = 4, 5
LEFT_HIP, RIGHT_HIP = 1, 2
SPEED, LEFT_FOOT_X, RIGHT_FOOT_X = 12, 13, 14


def absolute_thigh_angles(obs: np.ndarray) -> np.ndarray:
    """(n, 2) each thigh's angle from the vertical, forward positive (hip angle - trunk pitch)."""
    return obs[:, [LEFT_HIP, RIGHT_HIP]] - obs[:, PITCH : PITCH + 1]


def servo_torque(
    target: np.ndarray, obs: np.ndarray, kp: np.ndarray, kd: np.ndarray, absolute_hips: bool
) -> np.ndarray:
    """(n, 4) PD torque toward target angles; hips in the thigh's absolute frame if asked."""
    angle = obs[:, :4].copy()
    rate = obs[:, RATES].copy()
    if absolute_hips:
        angle[:, [LEFT_HIP, RIGHT_HIP]] = absolute_thigh_angles(obs)
        rate[:, [LEFT_HIP, RIGHT_HIP]] -= obs[:, PITCH_RATE : PITCH_RATE + 1]
    return kp * (target - angle) - kd * rate


def stance_shares(obs: np.ndarray) -> np.ndarray:
    """(n, 2) each foot's share of the floor's normal force; (0, 0) in flight."""
    force = obs[:, [LEFT_FORCE, RIGHT_FORCE]]
    total = force.sum(axis=1, keepdims=True)
    return np.divide(force, total, out=np.zeros_like(force), where=total > 1e-9)


def latched_shares(stance: np.ndarray, obs: np.ndarray) -> np.ndarray:
    """(n, 2) one-hot of the stance foot a touchdown last chose (0 left, 1 right); the floor
    force shares while no touchdown has chosen one (stance -1). Contacts chatter for a few
    milliseconds at an impact: a latched stance does not flip the hips' roles with them."""
    onehot = np.stack([stance == 0, stance == 1], axis=1).astype(float)
    return np.where((stance >= 0)[:, None], onehot, stance_shares(obs))


def with_posture(torque: np.ndarray, obs: np.ndarray, posture: np.ndarray, share: np.ndarray) -> np.ndarray:
    """torque with the hips' share of holding the trunk; posture rows are (k_p, k_d, phi0),
    share the (n, 2) stance weight of each foot."""
    kp, kd, phi0 = posture[:, 0], posture[:, 1], posture[:, 2]
    trunk = -(kp * (obs[:, PITCH] - phi0) + kd * obs[:, PITCH_RATE])
    left, right = torque[:, LEFT_HIP], torque[:, RIGHT_HIP]
    out = torque.copy()
    # a hip in stance gives the trunk what it needs, less what the other hip already gives it
    out[:, LEFT_HIP] = (1 - share[:, 0]) * left + share[:, 0] * (trunk - (1 - share[:, 1]) * right)
    out[:, RIGHT_HIP] = (1 - share[:, 1]) * right + share[:, 1] * (trunk - (1 - share[:, 0]) * left)
    return out


def placement_feedback(
    gains: np.ndarray, share: np.ndarray, foot_x: np.ndarray, speed: np.ndarray
) -> np.ndarray:
    """(n,) SIMBICON's c_d d + c_v v, in metres: d the hip's distance ahead of the stance feet
    (each foot's distance ahead of the hip, foot_x (n, 2), weighted by its stance share), v the
    hip's forward speed; gains rows are (c_d, c_v)."""
    d = -(share[:, 0] * foot_x[:, 0] + share[:, 1] * foot_x[:, 1])
    return gains[:, 0] * d + gains[:, 1] * speed


def placement_offset(obs: np.ndarray, placement: np.ndarray, share: np.ndarray) -> np.ndarray:
    """(n, 1) the servo targets' placement_feedback, from model B's observation; rows are (c_d, c_v)."""
    return placement_feedback(placement, share, obs[:, [LEFT_FOOT_X, RIGHT_FOOT_X]], obs[:, SPEED])[:, None]
