"""The controllers as compiled per-robot kernels, and their parameters packed for them.

Each kernel computes one robot's torques for one control step from its
observation, exactly the arithmetic of the NumPy controller (controllers/) in
the same order, so that the two loops differ only where NumPy's vectorised
tanh and matmul round differently from scalar code (an ulp; docs/engine.md).

Every controller and option the presets can use has a kernel: the layered
network, and the neural oscillator with each of its paths (torque or servo
drive, absolute thigh angles, posture reflex, phase reset, foot placement).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np

from bipedevo.controllers import oscillator3d
from bipedevo.controllers.network import MirroredNetwork, NetworkParams
from bipedevo.controllers.oscillator import (
    _MIRROR,
    _OTHER_FOOT,
    _OTHER_HIP,
    _OWN_FOOT,
    _OWN_HIP,
    _OWN_KNEE,
    NEURONS,
    MatsuokaOscillator,
    OscillatorParams,
)
from bipedevo.controllers.oscillator3d import Oscillator3d
from bipedevo.controllers.pattern import MIN_SWING, NAMES, PhasePattern
from bipedevo.engine import native  # noqa: F401  (names the cache folder before the decorators below)

NETWORK, OSCILLATOR, PATTERN, OSCILLATOR_3D = 1, 2, 3, 4
WORK_ROWS = 9  # scratch rows the kernels use (network 6, oscillator 9)


@dataclass(frozen=True)
class Kernel:
    """What the compiled loop needs of a controller: its kind and its arrays, every one
    batch-first where it is per robot (empty arrays for the other kind's slots)."""

    kind: int
    arrays: tuple[np.ndarray, ...]  # the slots, in act()'s order
    width: int  # scratch columns the kernel needs
    flags: np.ndarray  # int64 switches of the oscillator: absolute, servo, posture, phase reset, placement


def _empty(ndim: int) -> np.ndarray:
    return np.zeros((0,) * ndim)


def unsupported_reason(controller: Any) -> str | None:
    """Why a controller has no compiled kernel, or None when it has one."""
    if isinstance(controller, (MirroredNetwork, MatsuokaOscillator, PhasePattern, Oscillator3d)):
        return None
    return f"the {getattr(controller, 'kind', type(controller).__name__)} controller has no compiled kernel"


def pack(controller: Any, params: Any) -> Kernel:
    """The kernel of a supported controller (unsupported_reason() is None) with its parameters.

    Slots 0-8 are the network's, 9-24 the oscillator's, 25-27 the pattern generator's, 28-30 the
    3-D oscillator's; the other kinds' slots hold empty arrays of the right types, so that one
    compiled loop serves all."""
    if isinstance(controller, MirroredNetwork):
        p: NetworkParams = params
        network: tuple[np.ndarray, ...] = (
            np.ascontiguousarray(p.w_hidden, float),
            np.ascontiguousarray(p.w_out, float),
            np.ascontiguousarray(p.torque_limit[:, 0], float),
            np.ascontiguousarray(controller.obs_scale, float),
            np.ascontiguousarray(controller.obs_perm, np.int64),
            np.ascontiguousarray(controller.obs_sign, float),
            np.ascontiguousarray(controller.tau_perm, np.int64),
            np.ascontiguousarray(controller.tau_sign, float),
            np.ascontiguousarray(controller.obs_columns, np.int64),
        )
        width = max(p.w_hidden.shape[1], p.w_hidden.shape[2], p.w_out.shape[2])
        slots = network + _NO_OSCILLATOR + _NO_PATTERN + _NO_OSCILLATOR_3D
        return Kernel(NETWORK, slots, width, np.zeros(5, np.int64))
    if isinstance(controller, Oscillator3d):
        three_d = (
            np.ascontiguousarray(params.values, float),
            np.ascontiguousarray(controller.roles, np.int64),
            np.ascontiguousarray(controller.columns, np.int64),
        )
        slots = _NO_NETWORK + _NO_OSCILLATOR + _NO_PATTERN + three_d
        return Kernel(OSCILLATOR_3D, slots, 2 * oscillator3d.NEURONS, np.zeros(5, np.int64))
    if isinstance(controller, PhasePattern):
        pattern = (
            np.ascontiguousarray(params.values, float),
            np.array([_ROLES[j.split("_", 1)[1]] for j in controller.joints], np.int64),
            np.array(
                [
                    controller.roll,
                    controller.roll_rate,
                    controller.pitch,
                    controller.pitch_rate,
                    controller.feet[0],
                    controller.feet[1],
                ],
                np.int64,
            ),
        )
        slots = _NO_NETWORK + _NO_OSCILLATOR + pattern + _NO_OSCILLATOR_3D
        return Kernel(PATTERN, slots, 1, np.zeros(5, np.int64))
    q: OscillatorParams = params
    c, n = controller.cfg, q.tau_u.shape[0]

    def per_robot(value: np.ndarray | None, width: int) -> np.ndarray:
        return np.ascontiguousarray(value if value is not None else np.zeros((n, width)), float)

    oscillator = (
        np.ascontiguousarray(q.system, float),
        np.ascontiguousarray(q.tonic, float),
        np.ascontiguousarray(q.tau_u, float),
        np.ascontiguousarray(q.feedback, float),
        np.ascontiguousarray(q.gain, float),
        np.ascontiguousarray(q.torque_limit[:, 0], float),
        _OSC_SOURCES,
        per_robot(q.amplitude, 4),
        per_robot(q.bias, 4),
        per_robot(q.kp, 4),
        per_robot(q.kd, 4),
        per_robot(q.posture, 3),
        per_robot(q.placement, 2),
        np.ascontiguousarray(q.initial_u, float),
        _OSC_MIRROR,
        np.array([c.phase_reset_swing, c.touch_threshold]),
    )
    switches = (c.thigh_angle == "absolute", c.drive == "servo", c.posture, c.phase_reset, c.placement)
    # the neurons' state (16) and the observation (15) are the widest rows
    slots = _NO_NETWORK + oscillator + _NO_PATTERN + _NO_OSCILLATOR_3D
    return Kernel(OSCILLATOR, slots, 2 * NEURONS + 16, np.array(switches, np.int64))


@numba.njit(cache=True, nogil=True, inline="always")
def _sigmoid(a: float) -> float:
    return 0.5 + 0.5 * math.tanh(0.5 * a)


@numba.njit(cache=True, nogil=True, inline="always")
def _placement_feedback(
    g_d: float,
    g_v: float,
    share_l: float,
    share_r: float,
    x_l: float,
    x_r: float,
    speed: float,
) -> float:
    """servo.placement_feedback for one robot: c_d d + c_v v in metres."""
    d = -(share_l * x_l + share_r * x_r)
    return g_d * d + g_v * speed


@numba.njit(cache=True, nogil=True)
def network_act(
    i: int,
    obs: np.ndarray,
    torque: np.ndarray,
    w_hidden: np.ndarray,
    w_out: np.ndarray,
    limit: np.ndarray,
    scale: np.ndarray,
    perm: np.ndarray,
    sign: np.ndarray,
    tau_perm: np.ndarray,
    tau_sign: np.ndarray,
    columns: np.ndarray,
    work: np.ndarray,
) -> None:
    """MirroredNetwork.act for robot i: the two hidden layers on the state and its mirror
    (columns: the observation column of each input; work: scratch rows, so that a control step
    allocates nothing)."""
    n_in = scale.shape[0]
    hidden = w_hidden.shape[2]
    nj = w_out.shape[2]
    x, m = work[0, : n_in + 1], work[1, : n_in + 1]
    for j in range(n_in):
        x[j] = obs[columns[j]] * scale[j]
    for j in range(n_in):
        m[j] = x[perm[j]] * sign[j]
    x[n_in] = 1.0
    m[n_in] = 1.0
    h1, h2 = work[2, :hidden], work[3, :hidden]
    for h in range(hidden):
        a1 = 0.0
        a2 = 0.0
        for j in range(n_in + 1):
            a1 += x[j] * w_hidden[i, j, h]
            a2 += m[j] * w_hidden[i, j, h]
        h1[h] = _sigmoid(a1)
        h2[h] = _sigmoid(a2)
    u1, u2 = work[4, :nj], work[5, :nj]
    for o in range(nj):
        s1 = 0.0
        s2 = 0.0
        for h in range(hidden):
            s1 += h1[h] * w_out[i, h, o]
            s2 += h2[h] * w_out[i, h, o]
        u1[o] = s1
        u2[o] = s2
    for o in range(nj):
        a = u1[o] + u2[tau_perm[o]] * tau_sign[o]
        torque[o] = limit[i] * math.tanh(0.5 * a)


# (5 sources, 4 joints): the observation column each feedback source reads for each joint
_OSC_SOURCES = np.stack([_OWN_HIP, _OWN_KNEE, _OTHER_HIP, _OWN_FOOT, _OTHER_FOOT]).astype(np.int64)
_NO_SOURCES = np.zeros((0, 0), np.int64)
_OSC_MIRROR = _MIRROR.astype(np.int64)
_INDEX = np.zeros(0, np.int64)
# the empty slots of the kind not running: the dtypes and dimensions of the real ones
_NO_NETWORK = (_empty(3), _empty(3), _empty(1), _empty(1), _INDEX, _empty(1), _INDEX, _empty(1), _INDEX)
_NO_OSCILLATOR: tuple[np.ndarray, ...] = (_empty(3), _empty(2), _empty(2), _empty(3), _empty(2), _empty(1))
_NO_OSCILLATOR += (_NO_SOURCES, *(_empty(2),) * 6, _empty(2), _INDEX, _empty(1))
# observation columns (readout.observation_names) of model B
_PITCH, _PITCH_RATE, _RATES, _SPEED, _LEFT_FOOT_X, _RIGHT_FOOT_X = 6, 7, 8, 12, 13, 14


@numba.njit(cache=True, nogil=True, inline="always")
def _relu(x: float) -> float:
    """max(x, 0) as np.maximum has it: NaN stays NaN, so a diverging state is caught."""
    return x if (x > 0.0 or x != x) else 0.0


@numba.njit(cache=True, nogil=True)
def _derivative(system: np.ndarray, i: int, z: np.ndarray, drive: np.ndarray, out: np.ndarray) -> None:
    """out = [z, max(u, 0)] @ S_i + drive (oscillator.MatsuokaOscillator.derivative)."""
    nz = z.shape[0]
    for c in range(nz):
        s = 0.0
        for r in range(nz):
            s += z[r] * system[i, r, c]
        for r in range(NEURONS):
            s += _relu(z[r]) * system[i, nz + r, c]
        out[c] = s + drive[c]


@numba.njit(cache=True, nogil=True)
def _rk4(
    system: np.ndarray, i: int, z: np.ndarray, drive: np.ndarray, dt: float, out: np.ndarray, work: np.ndarray
) -> None:
    """out = one classical RK4 step of the neurons' ODE from z, in MatsuokaOscillator.act's order."""
    nz = z.shape[0]
    k1, k2, k3, k4, tmp = work[0, :nz], work[1, :nz], work[2, :nz], work[3, :nz], work[4, :nz]
    _derivative(system, i, z, drive, k1)
    for c in range(nz):
        tmp[c] = z[c] + (0.5 * dt) * k1[c]
    _derivative(system, i, tmp, drive, k2)
    for c in range(nz):
        tmp[c] = z[c] + (0.5 * dt) * k2[c]
    _derivative(system, i, tmp, drive, k3)
    for c in range(nz):
        tmp[c] = z[c] + dt * k3[c]
    _derivative(system, i, tmp, drive, k4)
    for c in range(nz):
        out[c] = z[c] + (dt / 6.0) * (((k1[c] + 2.0 * k2[c]) + 2.0 * k3[c]) + k4[c])


@numba.njit(cache=True, nogil=True)
def _reset_at_touchdown(
    i: int,
    obs: np.ndarray,
    state: np.ndarray,
    initial_u: np.ndarray,
    mirror: np.ndarray,
    swing: float,
    threshold: float,
    start: np.ndarray,
) -> None:
    """MatsuokaOscillator._reset_at_touchdown for robot i, in place: the neurons restart from
    u(0) (or its mirror image) where a foot lands (its force above `threshold` body weights)
    after a swing of at least `swing` s."""
    nz = 2 * NEURONS
    contact_l = obs[4] > threshold
    contact_r = obs[5] > threshold
    landed_l = contact_l and state[nz] >= swing - 1e-12
    landed_r = contact_r and state[nz + 1] >= swing - 1e-12
    if contact_l:
        state[nz] = 0.0
    if contact_r:
        state[nz + 1] = 0.0
    if landed_r:
        state[nz + 2] = 1.0
    if landed_l:  # a touchdown chooses the next stance foot (the left one if both land at once)
        state[nz + 2] = 0.0
    if landed_l or landed_r:
        for r in range(NEURONS):
            start[r] = initial_u[i, r]
            start[NEURONS + r] = 0.0
        for c in range(nz):
            state[c] = start[c] if landed_l else start[mirror[c]]


@numba.njit(cache=True, nogil=True)
def _shares(obs: np.ndarray, stance: float, latched: bool) -> tuple[float, float]:
    """Each foot's stance weight (servo.latched_shares / servo.stance_shares)."""
    if latched and stance >= 0.0:
        return (1.0 if stance == 0.0 else 0.0), (1.0 if stance == 1.0 else 0.0)
    total = obs[4] + obs[5]
    if total > 1e-9:
        return obs[4] / total, obs[5] / total
    return 0.0, 0.0


@numba.njit(cache=True, nogil=True)
def oscillator_act(
    i: int,
    obs: np.ndarray,
    state: np.ndarray,
    torque: np.ndarray,
    dt: float,
    flags: np.ndarray,
    system: np.ndarray,
    tonic: np.ndarray,
    tau_u: np.ndarray,
    feedback: np.ndarray,
    gain: np.ndarray,
    limit: np.ndarray,
    sources: np.ndarray,
    amplitude: np.ndarray,
    bias: np.ndarray,
    kp: np.ndarray,
    kd: np.ndarray,
    posture: np.ndarray,
    placement: np.ndarray,
    initial_u: np.ndarray,
    mirror: np.ndarray,
    touchdown: np.ndarray,  # the swing a touchdown needs (s), its force threshold (body weights)
    work: np.ndarray,
) -> None:
    """MatsuokaOscillator.act for robot i: RK4 over one control step with the feedback held,
    then torque or servo drive, foot placement and the posture reflex as configured; the
    state (u, v, and with phase reset each foot's time in the air and the stance foot) is
    updated in place."""
    absolute, servo, with_posture = flags[0] != 0, flags[1] != 0, flags[2] != 0
    phase_reset, with_placement = flags[3] != 0, flags[4] != 0
    nz = 2 * NEURONS
    if phase_reset:
        _reset_at_touchdown(i, obs, state, initial_u, mirror, touchdown[0], touchdown[1], work[5, :nz])
        state[nz] += dt  # each foot's time in the air, counted to the next step
        state[nz + 1] += dt
    share_l, share_r = 0.0, 0.0
    if with_posture or with_placement:
        share_l, share_r = _shares(obs, state[nz + 2] if phase_reset else -1.0, phase_reset)
    sensed = work[6, : obs.shape[0]]
    sensed[:] = obs
    if absolute:  # each thigh from the vertical (hip angle - trunk pitch)
        sensed[1] = obs[1] - obs[_PITCH]
        sensed[2] = obs[2] - obs[_PITCH]
    drive = work[7, :nz]
    for j in range(4):
        fb = feedback[i, j, 0] * sensed[sources[0, j]]
        fb = fb + feedback[i, j, 1] * sensed[sources[1, j]]
        fb = fb + feedback[i, j, 2] * sensed[sources[2, j]]
        fb = fb + feedback[i, j, 3] * sensed[sources[3, j]]
        fb = fb + feedback[i, j, 4] * sensed[sources[4, j]]
        fb = fb + feedback[i, j, 5] * sensed[_PITCH]
        drive[2 * j] = (tonic[i, 2 * j] + fb) / tau_u[i, 2 * j]
        drive[2 * j + 1] = (tonic[i, 2 * j + 1] + -fb) / tau_u[i, 2 * j + 1]
    z = work[8, :nz]
    z[:] = state[:nz]
    _rk4(system, i, z, drive, dt, state[:nz], work)
    z = state[:nz]
    for j in range(4):
        output = _relu(z[2 * j]) - _relu(z[2 * j + 1])
        if servo:
            target = bias[i, j] + amplitude[i, j] * output
            if with_placement:
                x_l, x_r, speed = obs[_LEFT_FOOT_X], obs[_RIGHT_FOOT_X], obs[_SPEED]
                offset = _placement_feedback(
                    placement[i, 0], placement[i, 1], share_l, share_r, x_l, x_r, speed
                )
                target = target + offset * (1.0 if j == 1 or j == 2 else 0.0)
            angle, rate = obs[j], obs[_RATES + j]
            if absolute and (j == 1 or j == 2):
                angle = obs[j] - obs[_PITCH]
                rate = rate - obs[_PITCH_RATE]
            torque[j] = kp[i, j] * (target - angle) - kd[i, j] * rate
        else:
            torque[j] = gain[i, j] * output
    if with_posture:
        trunk = -(posture[i, 0] * (obs[_PITCH] - posture[i, 2]) + posture[i, 1] * obs[_PITCH_RATE])
        left, right = torque[1], torque[2]
        # a hip in stance gives the trunk what it needs, less what the other hip already gives it
        torque[1] = (1 - share_l) * left + share_l * (trunk - (1 - share_r) * right)
        torque[2] = (1 - share_r) * right + share_r * (trunk - (1 - share_l) * left)
    for j in range(4):
        t = torque[j]
        torque[j] = t if t != t else min(max(t, -limit[i]), limit[i])


# the pattern generator's joints by what they do (controllers/pattern.py), and its constants' columns
_ROLES = {"hip_roll": 0, "hip_pitch": 1, "knee": 2, "ankle_pitch": 3, "ankle_roll": 4, "hip_yaw": 5}
_NO_PATTERN = (_empty(2), _INDEX, _INDEX)
_NO_OSCILLATOR_3D = (_empty(2), _INDEX, _INDEX)
(
    _FREQUENCY,
    _ROLL_AMPLITUDE,
    _HIP_OFFSET,
    _HIP_AMPLITUDE,
    _HIP_PHASE,
    _KNEE_OFFSET,
    _KNEE_AMPLITUDE,
    _KNEE_PHASE,
    _ANKLE_OFFSET,
    _ROLL_GAIN,
    _ROLL_RATE_GAIN,
    _PITCH_GAIN,
    _PITCH_RATE_GAIN,
    _ANKLE_ROLL_GAIN,
    _RESET_PHASE,
    _BALANCE_KNEE,
    _BALANCE_HIP,
) = range(len(NAMES) + 2)
_TWO_PI = 2 * math.pi


@numba.njit(cache=True, nogil=True)
def pattern_act(
    i: int,
    obs: np.ndarray,
    state: np.ndarray,
    torque: np.ndarray,
    dt: float,
    values: np.ndarray,
    roles: np.ndarray,
    columns: np.ndarray,
) -> None:
    """PhasePattern.act for robot i, in its order: the phase reset, the phase's advance, then each
    joint's target (columns: roll, roll rate, pitch, pitch rate, left and right foot force)."""
    p = values[i]
    phase = state[0]
    loaded_left = obs[columns[4]] > 0.0
    loaded_right = obs[columns[5]] > 0.0
    left = p[_RESET_PHASE] + math.pi if (loaded_left and state[1] >= MIN_SWING) else phase
    reset = p[_RESET_PHASE] if (loaded_right and state[2] >= MIN_SWING) else left
    state[1] = 0.0 if loaded_left else state[1] + dt
    state[2] = 0.0 if loaded_right else state[2] + dt
    phase = (reset + _TWO_PI * p[_FREQUENCY] * dt) % _TWO_PI
    state[0] = phase
    roll = obs[columns[0]] + p[_ROLL_RATE_GAIN] * obs[columns[1]]
    pitch = obs[columns[2]] + p[_PITCH_RATE_GAIN] * obs[columns[3]]
    half = torque.shape[0] // 2
    for side in range(2):  # each leg's targets once, then its joints (the left leg's come first)
        s = 1.0 if side == 0 else -1.0
        leg = phase + (math.pi if side == 0 else 0.0)
        hip_roll = p[_ROLL_AMPLITUDE] * math.sin(leg) + p[_ROLL_GAIN] * s * roll
        hip = p[_HIP_OFFSET] + p[_HIP_AMPLITUDE] * math.sin(leg + p[_HIP_PHASE]) - p[_PITCH_GAIN] * pitch
        knee = p[_KNEE_OFFSET] + p[_KNEE_AMPLITUDE] * max(0.0, math.sin(leg + p[_KNEE_PHASE]))
        for j in range(side * half, (side + 1) * half):
            role = roles[j]
            if role == 0:
                torque[j] = hip_roll
            elif role == 1:
                torque[j] = hip
            elif role == 2:
                torque[j] = knee
            elif role == 3:
                torque[j] = p[_BALANCE_KNEE] * knee - p[_BALANCE_HIP] * hip + p[_ANKLE_OFFSET]
            elif role == 4:
                torque[j] = -hip_roll + p[_ANKLE_ROLL_GAIN] * s * obs[columns[0]]
            else:
                torque[j] = 0.0


@numba.njit(cache=True, nogil=True)
def act(
    kind: int,
    i: int,
    obs: np.ndarray,
    state: np.ndarray,
    torque: np.ndarray,
    dt: float,
    flags: np.ndarray,
    slots: Any,
    work: np.ndarray,
) -> None:
    """Dispatch to robot i's controller kernel (work: a (WORK_ROWS, width) scratch array)."""
    if kind == PATTERN:
        pattern_act(i, obs, state, torque, dt, slots[25], slots[26], slots[27])
    elif kind == OSCILLATOR_3D:
        oscillator3d.step(slots[28][i], obs, state, torque, dt, slots[29], slots[30], work)
    elif kind == NETWORK:
        network_act(
            i,
            obs,
            torque,
            slots[0],
            slots[1],
            slots[2],
            slots[3],
            slots[4],
            slots[5],
            slots[6],
            slots[7],
            slots[8],
            work,
        )
    else:
        oscillator_act(
            i, obs, state, torque, dt, flags, slots[9], slots[10], slots[11], slots[12], slots[13],
            slots[14], slots[15], slots[16], slots[17], slots[18], slots[19], slots[20], slots[21],
            slots[22], slots[23], slots[24], work,
        )  # fmt: skip


@numba.njit(cache=True, nogil=True)
def act_rows(
    kind: int,
    obs: np.ndarray,
    state: np.ndarray,
    torque: np.ndarray,
    dt: float,
    flags: np.ndarray,
    slots: Any,
    width: int,
) -> None:
    """act() for every row of a batch: obs (n, columns), state (n, k) updated in place, torque
    (n, joints) written."""
    work = np.zeros((WORK_ROWS, width))
    for i in range(obs.shape[0]):
        act(kind, i, obs[i], state[i], torque[i], dt, flags, slots, work)


def batch_act(controller: Any, params: Any, dt: float) -> Any:
    """A controller as the NumPy loop calls it, act(obs, state) -> (torque, state), computed by
    its kernel: the very arithmetic of the compiled loop, so that every consumer that steps a
    robot in Python (the NumPy loop, the Gymnasium environment, the viewer) gives the episode the
    run gave it, bit for bit (docs/engine.md)."""
    kernel = pack(controller, params)
    joints = len(controller.joints)

    def step(obs: np.ndarray, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        observed = np.ascontiguousarray(obs, float)
        new = np.array(state, float, order="C", copy=True).reshape(observed.shape[0], -1)
        torque = np.zeros((observed.shape[0], joints))
        act_rows(kernel.kind, observed, new, torque, dt, kernel.flags, kernel.arrays, kernel.width)
        return torque, new

    return step
