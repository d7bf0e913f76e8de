"""The batched rollout: N robots, each on its own model, one controller call per control step.

Physics runs on mujoco.batch.Batch (bit-identical at any thread count, failures
isolated per simulation); the controller and every read-out are NumPy over the
batch axis and strictly row-wise, so a robot's result does not depend on which
robots share its batch or where it sits in it. Physics read-outs live in
readout.py, gait events in gait.py; this module holds the loop, which only
steps, accumulates, records and terminates.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import mujoco
import numpy as np
from mujoco import batch as mjbatch

from bipedevo import gait
from bipedevo.config import SimConfig
from bipedevo.morphology import Morphology, compile_model
from bipedevo.readout import Readout, actuated_joint_ids
from bipedevo.results import InitialState, RolloutResult, Trace, row_sum
from bipedevo.status import Status

# act(observation, controller state) -> (torque, controller state), all batch-first
Act = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]

__all__ = ["Act", "InitialState", "RolloutResult", "Trace", "rollout", "rollout_models"]


class _Episode:
    """Per-robot status bookkeeping: who is still running, and why the others stopped."""

    def __init__(self, n: int):
        self.status = np.full(n, Status.RUNNING, np.int8)
        self.reason = [""] * n
        self.active = np.ones(n, bool)
        self.steps = np.zeros(n, np.int64)  # control steps each robot has run

    def stop(self, rows: np.ndarray, code: Status, why: str | Sequence[str]) -> None:
        for j, i in enumerate(np.flatnonzero(rows)):
            self.status[i] = code
            self.reason[i] = why if isinstance(why, str) else why[j]
        self.active[rows] = False


def rollout(
    morphologies: Sequence[Morphology],
    initial: InitialState,
    act: Act,
    controller_state: np.ndarray,
    sim: SimConfig,
    threads: int = 0,
    trace: bool = False,
    terminate: bool = True,
) -> RolloutResult:
    """Simulate every robot until it terminates or the episode ends.

    threads=0 uses every core. terminate=False runs every robot for the whole
    episode whatever it does (benchmarks); a numerical failure still stops the
    robot it happens to.
    """
    n = len(morphologies)
    if n == 0:
        raise ValueError("rollout needs at least one robot")
    if len({m.model for m in morphologies}) != 1:
        raise ValueError("one rollout runs one body model (A or B), not a mix")
    models = [compile_model(m, sim) for m in morphologies]
    return rollout_models(models, initial, act, controller_state, sim, threads, trace, terminate)


def rollout_models(
    models: Sequence[mujoco.MjModel],
    initial: InitialState,
    act: Act,
    controller_state: np.ndarray,
    sim: SimConfig,
    threads: int = 0,
    trace: bool = False,
    terminate: bool = True,
) -> RolloutResult:
    """rollout() on compiled models (one per robot, all of one layout), e.g. loaded from MJCF."""
    n = len(models)
    b = mjbatch.Batch(models[0], n, threads)
    b.set_models(list(models))
    out = Readout(b, models, sim)
    support = out.place(initial)
    episode = _Episode(n)
    limit = np.array([m.actuator_ctrlrange[:, 1].min() for m in models])[:, None]
    nsteps, dt = sim.control_steps, sim.control_dt
    times = dt * np.arange(1, nsteps + 1)
    contacts = np.zeros((nsteps, n, 2), bool)
    foot_x = np.zeros((nsteps, n, 2))
    qpos_trace = np.zeros((nsteps, n, b.model.nq)) if trace else None
    torque_trace = np.zeros((nsteps, n, len(out.qadr))) if trace else None
    force_trace = np.zeros((nsteps, n, 2)) if trace else None
    com_trace = np.zeros((nsteps, n)) if trace else None
    joint_torque = np.zeros((n, len(out.qadr)))
    abs_work = np.zeros(n)
    airborne = np.zeros(n)
    com_start = out.com_x().copy()
    com_end = com_start.copy()
    running = np.ones(n)  # 1.0 for the robots stepped this step: masks the integrals exactly
    state, ids, force = controller_state, None, out.foot_force()

    with np.errstate(all="ignore"):  # a diverging robot is caught by its status, not by warnings
        for k in range(nsteps):
            torque, state = act(out.observation(force), state)
            if not np.isfinite(torque.sum()):
                bad = episode.active & ~np.isfinite(torque).all(axis=1)
                episode.stop(bad, Status.UNSTABLE, "controller output is not finite")
                torque = np.where(np.isfinite(torque), torque, 0.0)
            np.clip(torque, -limit, limit, out=out.ctrl)
            if ids is not None or not episode.active.all():
                ids = np.flatnonzero(episode.active).astype(np.int32)
                running = episode.active.astype(float)
                if ids.size == 0:
                    break
            try:
                b.step(ids, nstep=sim.substeps)
            except mjbatch.SimulationError as exc:  # those kept their state; the others ran
                rows = np.isin(np.arange(n), exc.ids)
                episode.stop(rows, Status.UNSTABLE, [f"MuJoCo error: {b.error(int(i))}" for i in exc.ids])
                running = episode.active.astype(float)
            episode.steps += running.astype(np.int64)
            applied = np.abs(out.ctrl) * (dt * running[:, None])
            joint_torque += applied
            abs_work += row_sum(applied * np.abs(out.joint_rates()))

            # numerical failure first: nothing read from a diverged state means anything
            diverged = out.diverged(episode.active)
            if diverged.any():
                episode.stop(diverged, Status.UNSTABLE, out.divergence_reasons(diverged))
            np.copyto(com_end, out.com_x(), where=episode.active)
            contact = out.foot_contact()
            force = out.foot_force()
            contacts[k] = contact
            foot_x[k] = out.foot_x()
            if trace:
                qpos_trace[k], torque_trace[k], force_trace[k] = out.qpos, out.ctrl, force  # type: ignore[index]
                com_trace[k] = out.com_x()  # type: ignore[index]
            if terminate:
                fell = episode.active & out.non_foot_contact()
                if fell.any():
                    episode.stop(fell, Status.FELL, "a part other than a foot touched the floor")
                airborne = np.where(contact[:, 0] | contact[:, 1], 0.0, airborne + dt)
                flying = episode.active & (airborne > sim.flight_tolerance + 1e-12)
                if flying.any():
                    episode.stop(flying, Status.AIRBORNE, "both feet off the floor")
    episode.stop(episode.active.copy(), Status.TIME_LIMIT, "episode time limit")

    end_time = episode.steps * dt
    events, step_lengths = [], []
    for i in range(n):
        m = int(episode.steps[i])
        ev = gait.touchdowns(contacts[:m, i], foot_x[:m, i], times[:m], int(support[i]), sim.min_swing_time)
        events.append(ev)
        step_lengths.append(gait.steps(ev, foot_x[:m, i], times[:m], int(support[i])))
    result_trace = None
    if trace:
        result_trace = Trace(
            time=times,
            qpos=np.swapaxes(qpos_trace, 0, 1),  # type: ignore[arg-type]
            torque=np.swapaxes(torque_trace, 0, 1),  # type: ignore[arg-type]
            foot_contact=np.swapaxes(contacts, 0, 1),
            foot_force=np.swapaxes(force_trace, 0, 1),  # type: ignore[arg-type]
            com_x=np.swapaxes(com_trace, 0, 1),  # type: ignore[arg-type]
        )
    return RolloutResult(
        status=episode.status,
        reason=episode.reason,
        end_time=end_time,
        com_start=com_start,
        com_end=com_end,
        torque_integral=row_sum(joint_torque),
        joint_torque_integral=joint_torque,
        abs_work=abs_work,
        mass=out.weight / sim.gravity if sim.gravity > 0 else out.weight,
        touchdowns=events,
        step_lengths=step_lengths,
        final_qpos=out.qpos.copy(),
        trace=result_trace,
        joints=tuple(models[0].joint(j).name for j in actuated_joint_ids(models[0])),
    )
