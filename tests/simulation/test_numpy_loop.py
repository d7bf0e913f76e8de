from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import numpy as np
import pytest

from bipedevo.config import Physics, SimConfig
from bipedevo.simulation.morphology import Morphology, add_link, compile_model
from bipedevo.simulation.numpy_loop import rollout
from bipedevo.simulation.results import InitialState
from bipedevo.simulation.status import Status


def constant(torque: np.ndarray):
    torque = np.asarray(torque, float)

    def act(obs: np.ndarray, state: np.ndarray):
        return np.broadcast_to(torque, (obs.shape[0], torque.shape[-1])).copy(), state

    return act


def sinusoid(amplitude: np.ndarray, omega: np.ndarray, dt: float):
    def act(obs: np.ndarray, state: np.ndarray):
        return amplitude * np.sin(omega * state), state + dt

    return act


# -- physics against analytic results ------------------------------------------------------------


def test_free_fall_follows_z0_minus_half_g_t_squared() -> None:
    sim = SimConfig()
    model = compile_model(Morphology("A", 0.14), sim)
    data = mujoco.MjData(model)
    data.qpos[1] = 1.0  # a metre above the floor: nothing touches for the first 0.3 s
    z0 = data.qpos[1]
    g, dt = sim.physics.gravity, sim.timestep
    for k in range(1, 301):
        mujoco.mj_step(model, data)
        t = k * dt
        # semi-implicit Euler is exact for the discrete sum, and within g t dt of the continuum
        assert data.qpos[1] == pytest.approx(z0 - g * dt * dt * k * (k + 1) / 2, abs=1e-12)
        assert abs(data.qpos[1] - (z0 - g * t * t / 2)) <= g * t * dt
    assert data.ncon == 0


def test_pinned_link_swings_with_the_compound_pendulum_period() -> None:
    sim = replace(SimConfig(), physics=Physics(joint_damping=0.0, armature=0.0))
    length, mass = 0.14, 0.314 * 0.14
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    spec.option.timestep = 1e-4
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_RK4
    body = spec.worldbody.add_body(name="link", pos=[0, 0, 1])
    body.add_joint(name="pin", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0])
    add_link(body, "left_link", length, mass, sim)
    model = spec.compile()
    data = mujoco.MjData(model)
    data.qpos[0] = 0.02  # small swing: the linear pendulum
    angles = []
    for _ in range(int(2.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
        angles.append(data.qpos[0])
    a = np.array(angles)
    t = model.opt.timestep * np.arange(1, len(a) + 1)
    down = np.flatnonzero((a[:-1] > 0) & (a[1:] <= 0))
    crossings = t[down] - a[down] * (t[down + 1] - t[down]) / (a[down + 1] - a[down])
    period = float(np.mean(np.diff(crossings)))
    d = length / 2
    pivot_inertia = model.body_inertia[1, 1] + mass * d * d
    exact = 2 * math.pi * math.sqrt(pivot_inertia / (mass * sim.physics.gravity * d))
    thin_rod = 2 * math.pi * math.sqrt((length**2 / 3) / (sim.physics.gravity * d))
    assert period == pytest.approx(exact, rel=2e-3)
    # the capsule spreads the same mass over its rounded ends too: a little more inertia
    assert thin_rod < period < 1.05 * thin_rod


def test_joint_limits_hold_under_maximal_torque(sim: SimConfig) -> None:
    morphs = [Morphology("A", 0.14)] * 2
    init = InitialState.standing(2, 3)
    torque = np.array([[1.0, 1.0, 1.0], [1.0, -1.0, 1.0]])  # fold both knees; swing the hip both ways
    result = rollout(morphs, init, constant(torque), np.zeros((2, 0)), sim, trace=True, terminate=False)
    q = result.trace.qpos[:, :, 3:]
    knees, hip = q[:, :, [0, 2]], q[:, :, 1]
    # soft constraints: a brief overshoot at the impact on the stop, then the stop holds
    assert knees.min() >= -0.08 and knees.max() <= math.pi / 2 + 0.08
    assert np.abs(hip).max() <= math.pi / 2 + 0.08
    late = q[:, q.shape[1] // 2 :]
    assert (
        late[:, :, [0, 2]].max() <= math.pi / 2 + 0.01 and np.abs(late[:, :, 1]).max() <= math.pi / 2 + 0.01
    )
    assert q[:, :, 0].max() > math.pi / 2 - 0.05  # the torque did drive the knee to its stop


# -- determinism and isolation -------------------------------------------------------------------


def _varied(
    n: int, rng: np.random.Generator
) -> tuple[list[Morphology], InitialState, np.ndarray, np.ndarray]:
    morphs = [Morphology("A", float(s)) for s in rng.uniform(0.05, 0.23, n)]
    init = InitialState(
        root_pitch=rng.uniform(-0.2, 0.2, n),
        joint_angles=np.column_stack(
            [rng.uniform(0, 0.5, n), rng.uniform(-0.4, 0.4, n), rng.uniform(0, 0.5, n)]
        ),
        forward_speed=rng.uniform(-0.2, 0.2, n),
        pitch_rate=rng.uniform(-1, 1, n),
        joint_rates=rng.uniform(-1, 1, (n, 3)),
    )
    return morphs, init, rng.uniform(0.05, 0.3, (n, 3)), rng.uniform(5, 20, (n, 3))


def _row(result, i: int) -> dict:
    row = result.row(i)
    row["final_qpos"] = result.final_qpos[i].tolist()
    return row


def test_a_robot_is_bit_identical_alone_in_any_batch_and_at_any_thread_count(sim, rng) -> None:
    n = 200
    morphs, init, amp, omega = _varied(n, rng)
    state0 = np.zeros((n, 1))

    def run(rows: np.ndarray, threads: int):
        return rollout(
            [morphs[i] for i in rows],
            init.take(rows),
            sinusoid(amp[rows], omega[rows], sim.control_dt),
            state0[rows],
            sim,
            threads=threads,
        )

    full2 = run(np.arange(n), 2)
    full1 = run(np.arange(n), 1)
    shuffled = rng.permutation(n)
    mixed = run(shuffled, 2)
    for i in (0, 17, 123, 199):
        alone = run(np.array([i]), 1)
        expected = _row(alone, 0)
        assert _row(full2, i) == expected
        assert _row(full1, i) == expected
        assert _row(mixed, int(np.flatnonzero(shuffled == i)[0])) == expected
    assert len({r["status"] for r in (full2.row(i) for i in range(n))}) >= 2  # a varied batch


def test_a_diverging_robot_fails_alone_and_leaves_the_others_untouched(sim, rng) -> None:
    n = 12
    morphs, init, amp, omega = _varied(n, rng)
    bad = 5
    rates = init.joint_rates.copy()
    rates[bad] = 1e12  # absurd: MuJoCo flags the velocity as unstable at once
    init_bad = replace(init, joint_rates=rates)
    batch = rollout(morphs, init_bad, sinusoid(amp, omega, sim.control_dt), np.zeros((n, 1)), sim)
    assert batch.status[bad] == Status.UNSTABLE
    assert "MuJoCo" in batch.reason[bad] or "non-finite" in batch.reason[bad] or "speed" in batch.reason[bad]
    for i in range(n):
        if i == bad:
            continue
        rows = np.array([i])
        alone = rollout(
            [morphs[i]],
            init.take(rows),
            sinusoid(amp[rows], omega[rows], sim.control_dt),
            np.zeros((1, 1)),
            sim,
        )
        assert _row(batch, i) == _row(alone, 0)


def test_a_controller_gone_wild_is_a_failure_not_a_silent_zero(sim) -> None:
    morphs = [Morphology("A", 0.14)] * 3

    def act(obs: np.ndarray, state: np.ndarray):
        torque = np.zeros((obs.shape[0], 3))
        torque[1] = np.nan
        return torque, state

    result = rollout(morphs, InitialState.standing(3, 3), act, np.zeros((3, 0)), sim)
    assert [Status(int(s)) for s in result.status] == [
        Status.TIME_LIMIT,
        Status.UNSTABLE,
        Status.TIME_LIMIT,
    ]
    assert result.reason[1] == "controller output is not finite"
    assert result.end_time[1] == 0.0


# -- termination ---------------------------------------------------------------------------------


def test_termination_knee_fall_jump_and_standing(sim: SimConfig) -> None:
    morphs = [Morphology("A", 0.14)] * 3
    angles = np.array([[0.6, 0.0, 0.6], [1.2, 0.0, 1.2], [0.0, 0.0, 0.0]])
    init = replace(InitialState.standing(3, 3), joint_angles=angles)
    torque = np.array(
        [
            [0.0, 0.0, 0.0],  # bent knees, no torque: they buckle and the robot lands on them
            [-1.0, 0.0, -1.0],  # straighten crouched knees at full torque: it leaves the floor
            [0.0, 0.0, 0.0],  # do nothing: it stands
        ]
    )
    result = rollout(morphs, init, constant(torque), np.zeros((3, 0)), sim, trace=True)
    assert Status(int(result.status[0])) is Status.FELL
    model = compile_model(morphs[0], sim)
    data = mujoco.MjData(model)
    data.qpos[:] = result.trace.qpos[0, round(result.end_time[0] / sim.control_dt) - 1]
    mujoco.mj_forward(model, data)
    touching = {model.geom(int(g)).name for c in data.contact[: data.ncon] for g in c.geom}
    assert {"left_thigh", "left_shank"} <= touching  # the knee, where thigh and shank meet
    assert Status(int(result.status[1])) is Status.AIRBORNE
    assert Status(int(result.status[2])) is Status.TIME_LIMIT
    assert result.end_time[2] == pytest.approx(sim.episode_seconds)
    assert 0 < result.end_time[0] < sim.episode_seconds
    assert 0 < result.end_time[1] < 0.2


def test_standing_robot_starts_with_a_foot_on_the_floor(sim: SimConfig) -> None:
    init = replace(
        InitialState.standing(2, 3),
        root_pitch=np.array([0.0, 0.3]),
        joint_angles=np.array([[0.0, 0.0, 0.0], [0.0, 0.5, 0.3]]),
    )
    result = rollout(
        [Morphology("A", 0.14)] * 2,
        init,
        constant(np.zeros(3)),
        np.zeros((2, 0)),
        sim,
        trace=True,
        terminate=False,
    )
    model = compile_model(Morphology("A", 0.14), sim)
    data = mujoco.MjData(model)
    for i in range(2):
        data.qpos[:] = result.trace.qpos[i, 0]
        mujoco.mj_kinematics(model, data)
        feet = [data.geom(g).xpos[2] - sim.physics.foot_radius for g in ("left_foot", "right_foot")]
        assert min(feet) == pytest.approx(0.0, abs=1e-3)  # after one control step of settling


def test_a_planted_start_holds_the_supporting_foot_still_vertically(sim: SimConfig) -> None:
    from mujoco import batch as mjbatch

    from bipedevo.simulation.readout import Readout

    init = InitialState(
        np.array([0.1, -0.2, 0.0]),
        np.array([[0.3, 0.2, -0.3, 0.1]] * 3),
        np.array([0.2, 0.0, -0.3]),
        np.array([1.0, -2.0, 0.5]),
        np.array([[1.0, -1.0, 2.0, 0.5]] * 3),
    )
    morph = Morphology("B", 0.14, torque_limit=2.0)
    speeds = {}
    for planted in (False, True):
        cfg = replace(sim, planted_start=planted)
        model = compile_model(morph, cfg)
        b = mjbatch.Batch(model, 3, 1)
        out = Readout(b, [model] * 3, cfg)
        support = out.place(init)
        foot_speed = []
        for i in range(3):
            d = b.get_data(i)
            mujoco.mj_forward(model, d)
            v = np.zeros(6)
            foot = out.foot_ids[max(int(support[i]), 0)]
            mujoco.mj_objectVelocity(model, d, mujoco.mjtObj.mjOBJ_GEOM, foot, v, 0)
            foot_speed.append(v[5])  # world-frame vertical speed of the foot's centre
        speeds[planted] = np.array(foot_speed)
        if planted:  # the rates and the forward speed are the genome's, only the root's vertical speed moves
            np.testing.assert_array_equal(out.qvel[:, 2], init.pitch_rate)
            np.testing.assert_array_equal(out.qvel[:, 0], init.forward_speed)
    np.testing.assert_allclose(speeds[True], 0.0, atol=1e-12)
    assert np.abs(speeds[False]).max() > 0.1  # the free start lifts or drives its foot


# -- the named quantities add up -----------------------------------------------------------------


def test_named_quantities_add_up(sim: SimConfig) -> None:
    torque = np.array([0.02, -0.01, 0.03])
    morphs = [Morphology("A", 0.14)]
    result = rollout(
        morphs,
        InitialState.standing(1, 3),
        constant(torque),
        np.zeros((1, 0)),
        sim,
        terminate=False,
        trace=True,
    )
    t = result.end_time[0]
    assert t == pytest.approx(sim.episode_seconds)
    np.testing.assert_allclose(result.joint_torque_integral[0], np.abs(torque) * t, rtol=1e-9)
    assert result.torque_integral[0] == pytest.approx(result.joint_torque_integral[0].sum(), rel=1e-12)
    assert result.distance[0] == pytest.approx(abs(result.com_end[0] - result.com_start[0]))
    assert result.com_end[0] == pytest.approx(result.trace.com_x[0, -1], abs=1e-3)
    assert len(result.step_lengths[0]) <= len(result.touchdowns[0])
    assert result.mass[0] == pytest.approx(0.17584)
