"""The NumPy episode loop (the reference): N robots, each on its own model, a controller call a step.

Physics runs on mujoco.batch.Batch (bit-identical at any thread count, failures
isolated per simulation); the controller and every read-out are NumPy over the
batch axis and strictly row-wise, so a robot's result does not depend on which
robots share its batch or where it sits in it. Physics read-outs live in
readout.py, touchdowns and steps in steps.py; this module holds the loop, which only
steps, accumulates, records and terminates.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import mujoco
import numpy as np
from mujoco import batch as mjbatch

from bipedevo.config import SimConfig
from bipedevo.simulation import steps
from bipedevo.simulation.disturbance import NO_DISTURBANCE, Disturbance, GaitPushes, delayed
from bipedevo.simulation.morphology import Morphology, compile_model
from bipedevo.simulation.readout import ROOT_BODY_ID, Readout, actuated_joint_ids, observation_width
from bipedevo.simulation.results import InitialState, RolloutResult, Trace, row_sum
from bipedevo.simulation.status import FELL_REASON, TILT_REASON, Status

# act(observation, controller state) -> (torque, controller state), all batch-first
Act = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]

__all__ = ["Act", "EpisodeStepper", "InitialState", "RolloutResult", "Trace", "rollout", "rollout_models"]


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
    disturbance: Disturbance = NO_DISTURBANCE,
) -> RolloutResult:
    """Simulate every robot until it terminates or the episode ends.

    threads=0 uses every core. terminate=False runs every robot for the whole
    episode whatever it does (benchmarks); a numerical failure still stops the
    robot it happens to.
    """
    models = compile_batch(morphologies, sim)
    return rollout_models(models, initial, act, controller_state, sim, threads, trace, terminate, disturbance)


def compile_batch(morphologies: Sequence[Morphology], sim: SimConfig) -> list[mujoco.MjModel]:
    """One compiled model per robot of a batch: at least one robot, all of one body model."""
    if len(morphologies) == 0:
        raise ValueError("rollout needs at least one robot")
    if len({m.model for m in morphologies}) != 1:
        raise ValueError("one rollout runs one body model (A, B or C), not a mix")
    return [compile_model(m, sim) for m in morphologies]


def rollout_models(
    models: Sequence[mujoco.MjModel],
    initial: InitialState,
    act: Act,
    controller_state: np.ndarray,
    sim: SimConfig,
    threads: int = 0,
    trace: bool = False,
    terminate: bool = True,
    disturbance: Disturbance = NO_DISTURBANCE,
) -> RolloutResult:
    """rollout() on compiled models (one per robot, all of one layout), e.g. loaded from MJCF;
    disturbance: sensor noise, a delay or a push, the same for every robot."""
    episode = EpisodeStepper(models, initial, sim, threads, trace, terminate)
    state = controller_state
    noise, delay = disturbance.noise, disturbance.delay
    disturbance.check(sim.control_steps, observation_width(len(episode.out.qadr), episode.out.free))
    gait = GaitPushes(disturbance, sim.control_dt, episode.n) if disturbance.gait_timed else None
    push_steps = set() if gait else {int(k) for k in disturbance.push_steps(sim.control_dt)}
    # the steps at which the force changes: each push's, and the one after it (off again)
    push_edges = push_steps | {k + 1 for k in push_steps}
    push = episode.b.bind("xfrc_applied") if push_steps or gait else None
    push_force = disturbance.push_impulse / sim.control_dt
    held: list[np.ndarray] = []
    with np.errstate(all="ignore"):  # a diverging robot is caught by its status, not by warnings
        for k in range(sim.control_steps):
            obs = episode.observation()
            if noise is not None:
                obs = obs + noise[k]
            torque, state = act(obs, state)
            torque = delayed(torque, held, delay)
            axis = disturbance.push_axis
            if push is not None and k in push_edges:  # each push on for one control period
                push[:, ROOT_BODY_ID, axis] = push_force if k in push_steps else 0.0
            if push is not None and gait is not None:  # each robot's own step, each push on for one
                push[:, ROOT_BODY_ID, axis] = np.where(gait.pushed(k), push_force, 0.0)
            if not episode.step(torque):
                break
            if gait is not None:
                gait.update(k, episode.contacts[k])
    return episode.result()


class EpisodeStepper:
    """A batch of robots one control step at a time: the loop of rollout(), and of anything that
    must step exactly as it does (the Gymnasium environment).

    step() applies one torque per robot for one control period, accumulates the
    integrals, records contacts and applies the paper's termination rules, in
    that order; result() gives the named per-robot quantities.
    """

    def __init__(
        self,
        models: Sequence[mujoco.MjModel],
        initial: InitialState,
        sim: SimConfig,
        threads: int = 0,
        trace: bool = False,
        terminate: bool = True,
    ):
        n = len(models)
        self.models, self.sim, self.n, self.trace, self.terminate = list(models), sim, n, trace, terminate
        self.b = b = mjbatch.Batch(models[0], n, threads)
        b.set_models(list(models))
        self.out = out = Readout(b, models, sim)
        self.support = out.place(initial)
        self.episode = _Episode(n)
        # each actuator's command range: +-torque_limit for a torque source, the joint's range
        # for a servo's target
        ranges = np.stack([m.actuator_ctrlrange for m in models])  # (n, nu, 2)
        self.ctrl_lo, self.ctrl_hi = ranges[:, :, 0].copy(), ranges[:, :, 1].copy()
        nsteps = sim.control_steps
        self.k = 0  # control steps taken
        self.times = sim.control_dt * np.arange(1, nsteps + 1)
        self.contacts = np.zeros((nsteps, n, 2), bool)
        self.foot_x = np.zeros((nsteps, n, 2))
        self.qpos_trace = np.zeros((nsteps, n, b.model.nq)) if trace else None
        self.torque_trace = np.zeros((nsteps, n, len(out.qadr))) if trace else None
        self.force_trace = np.zeros((nsteps, n, 2)) if trace else None
        self.com_trace = np.zeros((nsteps, n)) if trace else None
        self.joint_torque = np.zeros((n, len(out.qadr)))
        self.abs_work = np.zeros(n)
        self.airborne = np.zeros(n)
        self.com_start = out.com_x().copy()
        self.com_end = self.com_start.copy()
        self.com_y_start = out.com_y().copy()
        self.com_y_end = self.com_y_start.copy()
        self.running = np.ones(n)  # 1.0 for the robots stepped this step: masks the integrals exactly
        self.ids: np.ndarray | None = None
        self.force = out.foot_force()

    @property
    def active(self) -> np.ndarray:
        """(n,) the robots whose episode goes on."""
        return self.episode.active

    def observation(self) -> np.ndarray:
        return self.out.observation(self.force)

    def step(self, torque: np.ndarray) -> bool:
        """One control period; False once no robot is left to step (nothing was stepped)."""
        episode, out, sim, k = self.episode, self.out, self.sim, self.k
        if k >= sim.control_steps:
            return False
        dt = sim.control_dt
        with np.errstate(all="ignore"):
            if not np.isfinite(torque.sum()):
                bad = episode.active & ~np.isfinite(torque).all(axis=1)
                episode.stop(bad, Status.UNSTABLE, "controller output is not finite")
                torque = np.where(np.isfinite(torque), torque, 0.0)
            np.clip(torque, self.ctrl_lo, self.ctrl_hi, out=out.ctrl)
            if self.ids is not None or not episode.active.all():
                self.ids = np.flatnonzero(episode.active).astype(np.int32)
                self.running = episode.active.astype(float)
                if self.ids.size == 0:
                    return False
            touched = self._physics(
                sim.substeps, self.terminate and sim.detection.touch_check == "physics_step"
            )
            running = self.running
            episode.steps += running.astype(np.int64)
            given = out.applied_torque()
            applied = np.abs(given) * (dt * running[:, None])
            self.joint_torque += applied
            self.abs_work += row_sum(applied * np.abs(out.joint_rates()))

            # numerical failure first: nothing read from a diverged state means anything
            diverged = out.diverged(episode.active)
            if diverged.any():
                episode.stop(diverged, Status.UNSTABLE, out.divergence_reasons(diverged))
            np.copyto(self.com_end, out.com_x(), where=episode.active)
            if out.free:
                np.copyto(self.com_y_end, out.com_y(), where=episode.active)
            contact = out.foot_contact()
            self.force = out.foot_force()
            self.contacts[k] = contact
            self.foot_x[k] = out.foot_x()
            if self.trace:
                self.qpos_trace[k], self.torque_trace[k] = out.qpos, given  # type: ignore[index]
                self.force_trace[k] = self.force  # type: ignore[index]
                self.com_trace[k] = out.com_x()  # type: ignore[index]
            if self.terminate:
                fell = episode.active & (out.non_foot_contact() | touched)
                if fell.any():
                    episode.stop(fell, Status.FELL, FELL_REASON)
                if out.free:
                    tilted = episode.active & out.tilted()
                    if tilted.any():
                        episode.stop(tilted, Status.FELL, TILT_REASON)
                self.airborne = np.where(contact[:, 0] | contact[:, 1], 0.0, self.airborne + dt)
                flying = episode.active & (self.airborne > sim.detection.flight_tolerance + 1e-12)
                if flying.any():
                    episode.stop(flying, Status.AIRBORNE, "both feet off the floor")
        self.k = k + 1
        return True

    def _physics(self, substeps: int, touch_every_step: bool) -> np.ndarray:
        """The control period's physics steps; with touch_every_step, which robots had a part
        other than a foot touch the floor at one of them before the last (the control step
        reads the last itself)."""
        touched = np.zeros(self.n, bool)
        chunks = [1] * substeps if touch_every_step else [substeps]
        for c, nstep in enumerate(chunks):
            try:
                self.b.step(self.ids, nstep=nstep)
            except mjbatch.SimulationError as exc:  # those kept their state; the others ran
                rows = np.isin(np.arange(self.n), exc.ids)
                reasons = [f"MuJoCo error: {self.b.error(int(i))}" for i in exc.ids]
                self.episode.stop(rows, Status.UNSTABLE, reasons)
                self.running = self.episode.active.astype(float)
                if c < len(chunks) - 1:  # the rest of the period steps the others only
                    self.ids = np.flatnonzero(self.episode.active).astype(np.int32)
                    if self.ids.size == 0:
                        break
            if c < len(chunks) - 1:
                touched |= self.episode.active & self.out.non_foot_contact()
        return touched

    def result(self) -> RolloutResult:
        """The named per-robot quantities; robots still running end at the time limit."""
        episode, sim, n = self.episode, self.sim, self.n
        episode.stop(episode.active.copy(), Status.TIME_LIMIT, "episode time limit")
        end_time = episode.steps * sim.control_dt
        events, step_lengths = [], []
        times, contacts, foot_x = self.times, self.contacts, self.foot_x
        signed = sim.step_length == "signed"
        for i in range(n):
            m = int(episode.steps[i])
            support = int(self.support[i])
            ev = steps.touchdowns(
                contacts[:m, i], foot_x[:m, i], times[:m], support, sim.detection.min_swing_time
            )
            events.append(ev)
            # a planar robot may walk either way; model C's forward is +x, as its f_distance's, so
            # that phase 2's regular steps backwards score below none
            direction = 1.0 if self.out.free else float(self.com_end[i] - self.com_start[i])
            step_lengths.append(steps.steps(ev, foot_x[:m, i], times[:m], support, signed, direction))
        result_trace = None
        if self.trace:
            result_trace = Trace(
                time=times,
                qpos=np.swapaxes(self.qpos_trace, 0, 1),  # type: ignore[arg-type]
                torque=np.swapaxes(self.torque_trace, 0, 1),  # type: ignore[arg-type]
                foot_contact=np.swapaxes(contacts, 0, 1),
                foot_force=np.swapaxes(self.force_trace, 0, 1),  # type: ignore[arg-type]
                com_x=np.swapaxes(self.com_trace, 0, 1),  # type: ignore[arg-type]
            )
        out = self.out
        return RolloutResult(
            status=episode.status,
            reason=episode.reason,
            end_time=end_time,
            com_start=self.com_start,
            com_end=self.com_end,
            torque_integral=row_sum(self.joint_torque),
            joint_torque_integral=self.joint_torque,
            abs_work=self.abs_work,
            mass=out.weight / sim.physics.gravity if sim.physics.gravity > 0 else out.weight,
            touchdowns=events,
            step_lengths=step_lengths,
            final_qpos=out.qpos.copy(),
            lateral=self.com_y_end - self.com_y_start if out.free else None,
            trace=result_trace,
            joints=tuple(self.models[0].joint(j).name for j in actuated_joint_ids(self.models[0])),
        )
