"""The episode loop compiled: whole episodes per call, no Python per control step.

sim.EpisodeStepper is the reference: this loop sets up the same batch, places
the robots with it, and fills the same arrays in the same order, so that
EpisodeStepper.result() assembles the result as it does for the NumPy loop.
Per robot, compiled code without the GIL runs

    observe -> controller kernel -> clip -> mj_step x substeps -> integrals
    -> divergence -> record contacts and feet -> termination rules

on the robot's own MjData (a copy of its batch row after placement), calling
MuJoCo's mj_step directly: the derived fields it reads after a control step are
those of the last substep's forward pass, exactly what Batch.step leaves, so
every read-out is the NumPy loop's by construction. A robot that stops simply
leaves the loop. Robots are independent, so the result of each is the same at
any thread count and in any batch; Python threads share the robots out in
chunks.
"""

from __future__ import annotations

import math
import os
import queue
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import mujoco
import numba
import numpy as np

from bipedevo.config import SimConfig
from bipedevo.engine import kernels, native
from bipedevo.simulation import frames
from bipedevo.simulation.disturbance import NO_DISTURBANCE, Disturbance, gait_push_steps
from bipedevo.simulation.morphology import SENSOR_LAYOUT
from bipedevo.simulation.numpy_loop import EpisodeStepper
from bipedevo.simulation.readout import (
    _BAD_WARNINGS,
    COS_TILT,
    MAX_SPEED,
    SPATIAL_COLUMNS,
    SPEED_REASON,
    observation_width,
)
from bipedevo.simulation.results import InitialState, RolloutResult
from bipedevo.simulation.status import FELL_REASON, TILT_REASON, Status

# why a robot stopped, as the loop reports it (Python turns codes into sentences)
RUNNING, NOT_FINITE_TORQUE, NON_FINITE_STATE, SPEED, FELL, AIRBORNE, TILTED = range(7)
CHUNKS_PER_THREAD = 25
WARNING_BASE = 64  # + one bit per MuJoCo instability warning raised (readout._BAD_WARNINGS)

_AIRBORNE, _FELL, _UNSTABLE = int(Status.AIRBORNE), int(Status.FELL), int(Status.UNSTABLE)
_LEFT, _RIGHT, _ANY = (SENSOR_LAYOUT[k].start for k in ("left_foot", "right_foot", "any_contact"))
N_SPATIAL = len(SPATIAL_COLUMNS)
_SENSORS = np.array([_LEFT, _RIGHT, _LEFT + 3, _RIGHT + 3, _ANY], np.int64)  # found L/R, force z L/R, any


@numba.njit(cache=True, nogil=True, inline="always")
def _touches(
    sensordata: np.ndarray,
    sensors: np.ndarray,
    geom_xpos: np.ndarray,
    geom_xmat: np.ndarray,
    link_ids: np.ndarray,
    link_reach: np.ndarray,
    i: int,
    touch_margin: float,
) -> bool:
    """Readout.non_foot_contact() for robot i: MuJoCo found a contact other than a foot's, or
    (touch_margin > 0) a link's lowest point is within the margin of the floor."""
    found = sensordata[sensors[0]] + sensordata[sensors[1]]
    touching = sensordata[sensors[4]] > found + 0.5
    if touch_margin > 0:  # readout.Readout.link_clearance(), link by link
        for g in range(link_ids.shape[0]):
            gid = link_ids[g]
            axis_z = abs(geom_xmat[gid, 8])
            lowest = geom_xpos[gid, 2] - axis_z * link_reach[i, g, 0] - link_reach[i, g, 1]
            if lowest < touch_margin:
                touching = True
    return touching


@numba.njit(cache=True, nogil=True, inline="always")
def _pressure_centre(force_left: float, force_right: float, left: float, right: float) -> float:
    """readout.centre_of_pressure() for one robot and one axis."""
    total = force_left + force_right
    weighted = force_left * left + force_right * right
    return weighted / total if total > 0 else 0.0


@numba.njit(cache=True, nogil=True)
def _episodes(
    lo: int,
    hi: int,
    models: np.ndarray,  # (n,) int64: each robot's mjModel
    pointers: np.ndarray,  # int64 addresses in one MjData: itself, then the fields of _pointers()
    initial_state: int,  # address of the (n, nstate) placed integration states
    nstate: int,
    # int64: nq, nv, nu, root body, left foot geom, right foot geom, nwarning, ngeom, and whether
    # the base is free (model C), the actuators servos, the feet box plates
    layout: np.ndarray,
    qadr: np.ndarray,
    vadr: np.ndarray,
    sensors: np.ndarray,
    bad_warnings: np.ndarray,
    weight: np.ndarray,
    ctrl_lo: np.ndarray,  # (n, nu): each actuator's command range
    ctrl_hi: np.ndarray,
    emf: np.ndarray,  # (n, nu): each servo's back-EMF (readout.back_emf)
    link_ids: np.ndarray,  # the geoms other than the feet (readout.link_geometry)
    link_reach: np.ndarray,  # (n, links, 2): each one's half length and radius
    foot_reach: np.ndarray,  # (n, 2): each foot's radius
    foot_half: np.ndarray,  # (n, 2, 3): each box plate's half sizes
    timing: np.ndarray,  # float64: control dt, flight tolerance, max speed, touch margin, push force
    noise: np.ndarray,  # (control steps, observation columns) added to the observations, or (0, 0)
    held: np.ndarray,  # (delay, nu): the torques on their way to the motors
    push_on: np.ndarray,  # int8 (control steps,): 1 where the step carries a push; (0,) for none
    push_arm: np.ndarray,  # int64 (pushes,): gait-timed pushes' arming steps; (0,) for clock-timed
    push_phase: np.ndarray,  # float64 (pushes,): where in the step each gait-timed push falls
    # int64: substeps, control steps, terminate, trace, touch at every physics step, and for
    # gait-timed pushes (disturbance.GaitPushes) the touchdown's swing and the longest step, in steps,
    # and the pushes' axis
    options: np.ndarray,
    kind: int,
    flags: np.ndarray,
    slots: Any,
    width: int,
    state0: np.ndarray,
    status: np.ndarray,
    code: np.ndarray,
    steps: np.ndarray,
    contacts: np.ndarray,
    foot_x: np.ndarray,
    joint_torque: np.ndarray,
    abs_work: np.ndarray,
    com_end: np.ndarray,
    com_y_end: np.ndarray,
    final_qpos: np.ndarray,
    final_qvel: np.ndarray,
    qpos_trace: np.ndarray,
    torque_trace: np.ndarray,
    force_trace: np.ndarray,
    com_trace: np.ndarray,
) -> None:
    nq, nv, nu, root, left_foot, right_foot, nwarn, ngeom = (
        layout[0],
        layout[1],
        layout[2],
        layout[3],
        layout[4],
        layout[5],
        layout[6],
        layout[7],
    )
    free, servo, box_feet = layout[8] != 0, layout[9] != 0, layout[10] != 0
    dt, flight_tolerance, max_speed, touch_margin, push_force = (
        timing[0],
        timing[1],
        timing[2],
        timing[3],
        timing[4],
    )
    delay = held.shape[0]
    noisy = noise.shape[0] > 0
    substeps, nsteps, terminate, trace = options[0], options[1], options[2] != 0, options[3] != 0
    touch_every_step = terminate and options[4] != 0
    swing, longest, push_axis = options[5], options[6], options[7]
    gait = push_arm.shape[0] > 0
    due = np.full(push_arm.shape[0], -1, np.int64)
    # readout.observation_names(): the columns Readout.observation() has
    obs = np.zeros(2 * nu + 7 + (N_SPATIAL if free else 0))
    torque = np.zeros(nu)
    given = np.zeros(nu)  # the torque each actuator gives (Readout.applied_torque())
    work = np.zeros((kernels.WORK_ROWS, width))  # the kernels' scratch: no allocation per step
    data = pointers[0]
    qpos = numba.carray(native.float_pointer(pointers[1]), (nq,))
    qvel = numba.carray(native.float_pointer(pointers[2]), (nv,))
    ctrl = numba.carray(native.float_pointer(pointers[3]), (nu,))
    sensordata = numba.carray(native.float_pointer(pointers[4]), (sensors.max() + 1,))
    geom_xpos = numba.carray(native.float_pointer(pointers[5]), (ngeom, 3))
    geom_xmat = numba.carray(native.float_pointer(pointers[8]), (ngeom, 9))
    subtree_com = numba.carray(native.float_pointer(pointers[6]), (root + 1, 3))
    warnings = numba.carray(native.int_pointer(pointers[7]), (2 * nwarn,))  # (lastinfo, number) pairs
    xfrc_applied = numba.carray(native.float_pointer(pointers[9]), (root + 1, 6))
    actuator_force = numba.carray(native.float_pointer(pointers[10]), (nu,))
    in_transit = held.copy()  # this call's own: one robot's torques at a time
    for i in range(lo, hi):
        # a fresh MjData in robot i's placed state, as a batch row is loaded for a call
        model = models[i]
        native.mj_resetData(model, data)
        native.mj_setState(model, data, initial_state + 8 * nstate * i, native.STATE_INTEGRATION)
        native.mj_forward(model, data)  # the derived fields of the placement
        state = state0[i].copy()
        airborne = 0.0
        in_transit[:] = 0.0  # disturbance.delayed(): no torque arrives before the first
        # the observation of t = 0 reads the forward pass of the placement
        force_left = abs(sensordata[sensors[2]]) / weight[i]
        force_right = abs(sensordata[sensors[3]]) / weight[i]
        air_left, air_right, last_touchdown = 0, 0, -1  # disturbance.GaitPushes, for this robot
        due[:] = -1
        # a free base's attitude: of the placement now, then after each control step's physics,
        # read by the tilt rule and by the next step's observation
        roll, pitch, upright = 0.0, 0.0, 1.0
        if free:
            roll, pitch, upright = frames.attitude(qpos[3], qpos[4], qpos[5], qpos[6])
        for k in range(nsteps):
            for j in range(nu):
                obs[j] = qpos[qadr[j]]
            obs[nu] = force_left
            obs[nu + 1] = force_right
            if free:  # Readout.observation() of a free base
                obs[nu + 2] = pitch
                obs[nu + 3] = qvel[4]
            else:
                obs[nu + 2] = qpos[2]
                obs[nu + 3] = qvel[2]
            for j in range(nu):
                obs[nu + 4 + j] = qvel[vadr[j]]
            obs[2 * nu + 4] = qvel[0]
            obs[2 * nu + 5] = geom_xpos[left_foot, 0] - qpos[0]
            obs[2 * nu + 6] = geom_xpos[right_foot, 0] - qpos[0]
            if free:
                base = 2 * nu + 7
                obs[base] = roll
                obs[base + 1] = qvel[3]
                obs[base + 2] = qvel[1]
                obs[base + 3] = geom_xpos[left_foot, 1] - qpos[1]
                obs[base + 4] = geom_xpos[right_foot, 1] - qpos[1]
                obs[base + 5] = _pressure_centre(force_left, force_right, obs[2 * nu + 5], obs[2 * nu + 6])
                obs[base + 6] = _pressure_centre(force_left, force_right, obs[base + 3], obs[base + 4])
            if noisy:
                for j in range(obs.shape[0]):
                    obs[j] = obs[j] + noise[k, j]
            kernels.act(kind, i, obs, state, torque, dt, flags, slots, work)
            if delay > 0:  # the oldest held torque goes to the motors, this step's joins the others
                for j in range(nu):
                    arriving = in_transit[0, j]
                    for d in range(delay - 1):
                        in_transit[d, j] = in_transit[d + 1, j]
                    in_transit[delay - 1, j] = torque[j]
                    torque[j] = arriving
            finite = True
            for j in range(nu):
                if not math.isfinite(torque[j]):
                    finite = False
            if not finite:
                status[i] = _UNSTABLE
                code[i] = NOT_FINITE_TORQUE
                break
            for j in range(nu):
                ctrl[j] = min(max(torque[j], ctrl_lo[i, j]), ctrl_hi[i, j])
            if push_on.shape[0] > 0:
                xfrc_applied[root, push_axis] = push_force if push_on[k] != 0 else 0.0
            if gait:
                pushed = False
                for p in range(due.shape[0]):
                    if due[p] == k:
                        pushed = True
                xfrc_applied[root, push_axis] = push_force if pushed else 0.0
            touched = False  # sim.detection.touch_check = "physics_step": seen between two control steps
            for sub in range(substeps):
                native.mj_step(model, data)
                if touch_every_step and sub < substeps - 1:  # the last is the control step's own
                    touched |= _touches(
                        sensordata, sensors, geom_xpos, geom_xmat, link_ids, link_reach, i, touch_margin
                    )
            steps[i] += 1
            if free:
                roll, pitch, upright = frames.attitude(qpos[3], qpos[4], qpos[5], qpos[6])
            step_work = 0.0
            for j in range(nu):
                given[j] = actuator_force[j] - emf[i, j] * qvel[vadr[j]] if servo else ctrl[j]
            for j in range(nu):
                applied = abs(given[j]) * (dt * 1.0)
                joint_torque[i, j] += applied
                if j == 0:  # summed in row_sum's order
                    step_work = applied * abs(qvel[vadr[j]])
                else:
                    step_work += applied * abs(qvel[vadr[j]])
            abs_work[i] += step_work

            # numerical failure first: nothing read from a diverged state means anything
            why = RUNNING
            for j in range(nq):
                if not math.isfinite(qpos[j]):
                    why = NON_FINITE_STATE
            for j in range(nv):
                if not math.isfinite(qvel[j]):
                    why = NON_FINITE_STATE
            if why == RUNNING:
                raised = 0
                for b in range(bad_warnings.shape[0]):
                    if warnings[2 * bad_warnings[b] + 1] > 0:
                        raised |= 1 << b
                if raised:
                    why = WARNING_BASE + raised
            if why == RUNNING:
                for j in range(nv):
                    if not abs(qvel[j]) <= max_speed:
                        why = SPEED
            if why == RUNNING:
                com_end[i] = subtree_com[root, 0]
                if free:
                    com_y_end[i] = subtree_com[root, 1]
            force_left = abs(sensordata[sensors[2]]) / weight[i]
            force_right = abs(sensordata[sensors[3]]) / weight[i]
            left_contact = sensordata[sensors[0]] > 0
            right_contact = sensordata[sensors[1]] > 0
            if touch_margin > 0:  # readout.Readout.foot_contact()
                left_low = geom_xpos[left_foot, 2] - foot_reach[i, 0]
                right_low = geom_xpos[right_foot, 2] - foot_reach[i, 1]
                if box_feet:  # Readout.foot_lowest()
                    for a in range(3):
                        left_low = left_low - abs(geom_xmat[left_foot, 6 + a]) * foot_half[i, 0, a]
                        right_low = right_low - abs(geom_xmat[right_foot, 6 + a]) * foot_half[i, 1, a]
                left_contact |= left_low < touch_margin
                right_contact |= right_low < touch_margin
            contacts[k, i, 0] = left_contact
            contacts[k, i, 1] = right_contact
            if gait:  # GaitPushes.update(), for robot i
                landed = (left_contact and air_left >= swing) or (right_contact and air_right >= swing)
                air_left = 0 if left_contact else air_left + 1
                air_right = 0 if right_contact else air_right + 1
                step_length = min(k - last_touchdown, longest)
                for p in range(due.shape[0]):
                    if due[p] < 0 and k + 1 >= push_arm[p] and landed:
                        due[p] = k + 1 + np.int64(math.floor(push_phase[p] * step_length))
                if landed:
                    last_touchdown = k
                for p in range(due.shape[0]):
                    if due[p] < 0 and k + 1 >= push_arm[p] + longest:
                        due[p] = k + 1
            foot_x[k, i, 0] = geom_xpos[left_foot, 0]
            foot_x[k, i, 1] = geom_xpos[right_foot, 0]
            if trace:
                for j in range(nq):
                    qpos_trace[k, i, j] = qpos[j]
                for j in range(nu):
                    torque_trace[k, i, j] = given[j]
                force_trace[k, i, 0] = force_left
                force_trace[k, i, 1] = force_right
                com_trace[k, i] = subtree_com[root, 0]
            if why != RUNNING:
                status[i] = _UNSTABLE
                code[i] = why
                break
            if terminate:
                touching = touched or _touches(
                    sensordata, sensors, geom_xpos, geom_xmat, link_ids, link_reach, i, touch_margin
                )
                if touching:
                    status[i] = _FELL
                    code[i] = FELL
                    break
                if free and upright < COS_TILT:
                    status[i] = _FELL
                    code[i] = TILTED
                    break
                airborne = 0.0 if (left_contact or right_contact) else airborne + dt
                if airborne > flight_tolerance + 1e-12:
                    status[i] = _AIRBORNE
                    code[i] = AIRBORNE
                    break
        xfrc_applied[root, push_axis] = 0.0  # the MjData goes on to the next robot
        for j in range(nq):
            final_qpos[i, j] = qpos[j]
        for j in range(nv):
            final_qvel[i, j] = qvel[j]


def _threads(threads: int) -> int:
    return (os.cpu_count() or 1) if threads <= 0 else threads


def rollout_models(
    models: Sequence[mujoco.MjModel],
    initial: InitialState,
    kernel: kernels.Kernel,
    controller_state: np.ndarray,
    sim: SimConfig,
    threads: int = 0,
    trace: bool = False,
    terminate: bool = True,
    disturbance: Disturbance = NO_DISTURBANCE,
) -> RolloutResult:
    """sim.rollout_models() with the controller compiled: the same result, to the kernels' ulps."""
    stepper = EpisodeStepper(models, initial, sim, 1, trace, terminate)
    disturbance.check(sim.control_steps, observation_width(models[0].nu, stepper.out.free))
    push_force = disturbance.push_impulse / sim.control_dt
    gait_timed = disturbance.gait_timed
    n, out = stepper.n, stepper.out
    placed = np.ascontiguousarray(stepper.b.state, float)  # (n, nstate) integration states
    m0 = models[0]
    layout = np.array(
        [
            m0.nq,
            m0.nv,
            m0.nu,
            out.root_id,
            out.foot_ids[0],
            out.foot_ids[1],
            stepper.b.warning.shape[1],
            m0.ngeom,
            int(out.free),
            int(out.servo),
            int(out.box_feet),
        ],
        np.int64,
    )
    status = np.zeros(n, np.int8)
    code = np.zeros(n, np.int64)
    steps = np.zeros(n, np.int64)
    dummy2, dummy3 = np.zeros((0, 0)), np.zeros((0, 0, 0))
    traces = (
        (stepper.qpos_trace, stepper.torque_trace, stepper.force_trace, stepper.com_trace)
        if trace
        else (dummy3, dummy3, dummy3, dummy2)
    )
    final_qpos, final_qvel = np.zeros((n, m0.nq)), np.zeros((n, m0.nv))
    args = (
        layout,
        out.qadr.astype(np.int64),
        out.vadr.astype(np.int64),
        _SENSORS,
        _BAD_WARNINGS.astype(np.int64),
        np.ascontiguousarray(out.weight, float),
        np.ascontiguousarray(stepper.ctrl_lo, float),
        np.ascontiguousarray(stepper.ctrl_hi, float),
        np.ascontiguousarray(out.back_emf, float),
        out.link_ids,
        np.ascontiguousarray(out.link_reach, float),
        np.ascontiguousarray(out.foot_reach, float),
        np.ascontiguousarray(out.foot_half, float),
        np.array(
            [
                sim.control_dt,
                sim.detection.flight_tolerance,
                MAX_SPEED,
                sim.detection.touch_margin,
                push_force,
            ]
        ),
        np.zeros((0, 0)) if disturbance.noise is None else np.ascontiguousarray(disturbance.noise, float),
        np.zeros((disturbance.delay, m0.nu)),
        np.zeros(0, np.int8) if gait_timed else disturbance.push_mask(sim.control_dt, sim.control_steps),
        disturbance.arm_steps(sim.control_dt) if gait_timed else np.zeros(0, np.int64),
        np.array(disturbance.push_phases if gait_timed else (), float),
        np.array(
            [
                sim.substeps,
                sim.control_steps,
                int(terminate),
                int(trace),
                int(sim.detection.touch_check == "physics_step"),
                *gait_push_steps(sim.control_dt),
                disturbance.push_axis,
            ],
            np.int64,
        ),
        kernel.kind,
        kernel.flags,
        kernel.arrays,
        kernel.width,
        np.ascontiguousarray(controller_state, float).reshape(n, -1),
        status,
        code,
        steps,
        stepper.contacts,
        stepper.foot_x,
        stepper.joint_torque,
        stepper.abs_work,
        stepper.com_end,
        stepper.com_y_end,
        final_qpos,
        final_qvel,
        *traces,
    )
    model_addresses = np.array([m._address for m in models], np.int64)
    workers = min(_threads(threads), n)
    spare: queue.SimpleQueue[mujoco.MjData] = queue.SimpleQueue()
    for _ in range(workers):
        spare.put(mujoco.MjData(m0))  # one per thread: a robot's state is loaded into it in turn

    def run(lo: int, hi: int) -> None:
        data = spare.get()
        try:
            pointers = _pointers(data)
            _episodes(lo, hi, model_addresses, pointers, native.address(placed), placed.shape[1], *args)
        finally:
            spare.put(data)

    if workers <= 1:
        run(0, n)
    else:
        # small chunks, taken in turn: a generation's few walkers run 5 s, its fallers a fraction of
        # a second, and whichever thread is free takes the next chunk
        chunk = max(1, math.ceil(n / (CHUNKS_PER_THREAD * workers)))
        with ThreadPoolExecutor(workers) as pool:
            for job in [pool.submit(run, lo, min(n, lo + chunk)) for lo in range(0, n, chunk)]:
                job.result()
    _finish(stepper, final_qpos, final_qvel, status, code, steps)
    return stepper.result()


def _pointers(data: mujoco.MjData) -> np.ndarray:
    """The addresses the loop reads and writes of one MjData, from the bindings' own views."""
    return np.array(
        [
            data._address,
            native.address(data.qpos),
            native.address(data.qvel),
            native.address(data.ctrl),
            native.address(data.sensordata),
            native.address(data.geom_xpos),
            native.address(data.subtree_com),
            native.address(native.warning_counts(data)) - 4,  # the struct array: lastinfo first
            native.address(data.geom_xmat),
            native.address(data.xfrc_applied),
            native.address(data.actuator_force),
        ],
        np.int64,
    )


def _finish(
    stepper: EpisodeStepper,
    final_qpos: np.ndarray,
    final_qvel: np.ndarray,
    status: np.ndarray,
    code: np.ndarray,
    steps: np.ndarray,
) -> None:
    """Hand the loop's endings and final states to the stepper, as its own loop would leave them."""
    episode, out = stepper.episode, stepper.out
    episode.steps[:] = steps
    out.qpos[:] = final_qpos
    out.qvel[:] = final_qvel
    for i in np.flatnonzero(code != RUNNING):
        episode.status[i] = status[i]
        episode.active[i] = False
        episode.reason[i] = _reason(int(code[i]), stepper.sim)


def _reason(code: int, sim: SimConfig) -> str:
    if code == NOT_FINITE_TORQUE:
        return "controller output is not finite"
    if code == NON_FINITE_STATE:
        return "non-finite state"
    if code >= WARNING_BASE:  # the bad warnings raised, one bit each
        names = [mujoco.mjtWarning(int(w)).name for b, w in enumerate(_BAD_WARNINGS) if code >> b & 1]
        return f"MuJoCo instability warning ({', '.join(names)})"
    if code == SPEED:
        return SPEED_REASON
    if code == FELL:
        return FELL_REASON
    if code == TILTED:
        return TILT_REASON
    if code == AIRBORNE:
        return "both feet off the floor"
    raise AssertionError(f"unknown stop code {code}")
