"""Model C, the 3-D biped, and the servo joint: structure, physics and the two episode loops."""

from __future__ import annotations

import dataclasses
import math
import runpy
from pathlib import Path

import mujoco
import numpy as np
import pytest

from bipedevo.config import SimConfig
from bipedevo.simulation import body, numpy_loop
from bipedevo.simulation.morphology import Morphology, MorphologyError, Servo, compile_model
from bipedevo.simulation.results import InitialState
from bipedevo.simulation.status import TILT_REASON, Status

SERVO = Servo(stall_torque=2.0, no_load_speed=6.0, kp=10.0, armature=0.005)


def _c(shank: float = 0.14, **kw: object) -> Morphology:
    return Morphology("C", shank, torque_limit=2.0, **kw)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("shank", "hip", "foot"), [(0.05, 0.06, 0.08), (0.14, 0.09, 0.12), (0.23, 0.12, 0.16)]
)
def test_model_c_keeps_the_papers_leg_and_its_genes_dimensions(shank: float, hip: float, foot: float) -> None:
    morph = _c(shank, hip_width=hip, foot_length=foot, servo=SERVO)
    model = compile_model(morph, SimConfig())
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    anchor = {model.joint(j).name: data.xanchor[j] for j in range(model.njnt)}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        hip_point, ankle = anchor[f"{side}_hip_pitch"], anchor[f"{side}_ankle_pitch"]
        # hip pitch to ankle pitch is the paper's 0.28 m leg, split as the gene says
        assert np.linalg.norm(hip_point - ankle) == pytest.approx(0.28, abs=1e-6)
        assert np.linalg.norm(hip_point - anchor[f"{side}_knee"]) == pytest.approx(0.28 - shank, abs=1e-6)
        assert hip_point[1] == pytest.approx(sign * hip / 2, abs=1e-6)
        plate = model.geom(f"{side}_foot")
        assert 2 * plate.size[0] == pytest.approx(foot, abs=1e-6)
        assert 2 * plate.size[1] == pytest.approx(body.FOOT_WIDTH, abs=1e-6)
    # both plates flat on the floor at the start
    for side in ("left", "right"):
        g = model.geom(f"{side}_foot").id
        assert data.geom_xpos[g, 2] - body.SOLE_THICKNESS / 2 == pytest.approx(0.0, abs=1e-9)
    assert morph.total_mass == pytest.approx(float(model.body_mass.sum()), rel=1e-6)
    # twelve servos of 45 g beside the upper body's 1 kg and the legs' 0.314 kg/m
    assert morph.total_mass == pytest.approx(1.0 + 12 * 0.045 + 0.314 * (0.56 + hip + 2 * foot), rel=1e-9)


def test_model_c_joints_mirror_across_the_legs() -> None:
    morph = _c(servo=SERVO)
    joints = morph.actuated_joints
    assert len(joints) == 12 and joints[:6] == tuple(f"left_{j}" for j in body._C_LEG)
    assert [j.replace("left_", "right_") for j in joints[:6]] == list(reversed(joints[6:]))
    assert len(_c(lock_hip_yaw=True).actuated_joints) == 10
    model = compile_model(morph, SimConfig())
    # the same angle on each leg (mirror sign +1) is the mirror image of the other leg's pose
    rng = np.random.default_rng(0)
    data = mujoco.MjData(model)
    data.qpos[3] = 1.0
    angles = rng.uniform(-0.3, 0.3, 6)
    for k, j in enumerate(body._C_LEG):
        lo, hi = model.joint(f"left_{j}").range
        value = float(np.clip(angles[k], lo, hi))
        data.qpos[model.joint(f"left_{j}").qposadr[0]] = value
        data.qpos[model.joint(f"right_{j}").qposadr[0]] = value
    mujoco.mj_forward(model, data)
    left, right = data.geom_xpos[model.geom("left_foot").id], data.geom_xpos[model.geom("right_foot").id]
    np.testing.assert_allclose(left * [1, -1, 1], right, atol=1e-12)


def test_a_servo_follows_its_torque_speed_line() -> None:
    sim = SimConfig()
    morph = _c(servo=SERVO)
    model = compile_model(
        morph, dataclasses.replace(sim, physics=dataclasses.replace(sim.physics, gravity=0.0))
    )
    knee = model.joint("left_knee")
    emf = SERVO.stall_torque / SERVO.no_load_speed
    assert model.dof_damping[knee.dofadr[0]] == pytest.approx(sim.physics.joint_damping + emf, rel=1e-6)
    assert model.dof_armature[knee.dofadr[0]] == pytest.approx(SERVO.armature)
    actuator = model.actuator("left_knee")
    np.testing.assert_allclose(actuator.forcerange, [-2.0, 2.0])
    np.testing.assert_allclose(actuator.ctrlrange, knee.range)
    assert actuator.user[0] == pytest.approx(emf, rel=1e-6)
    # a full command: the torque saturates at the stall torque, and the speed runs up the line to
    # where the torque left equals the joint's damping, stall / (back-EMF + friction)
    data = mujoco.MjData(model)
    data.qpos[3] = 1.0
    data.ctrl[model.actuator("left_knee").id] = math.pi / 2
    speeds = []
    for _ in range(250):  # 0.25 s: the knee reaches its top speed before its stop
        mujoco.mj_step(model, data)
        speeds.append(data.qvel[knee.dofadr[0]])
    assert data.actuator_force[actuator.id] == pytest.approx(2.0)
    terminal = 2.0 / (emf + sim.physics.joint_damping)
    assert max(speeds) == pytest.approx(terminal, rel=0.01)
    assert speeds[20] < 0.6 * terminal  # it runs up there through the rotor's inertia


def test_model_c_stands_on_servos_and_falls_without_them() -> None:
    sim = SimConfig()
    standing = InitialState.standing(2, 12)
    models = [compile_model(_c(servo=SERVO), sim), compile_model(_c(), sim)]

    def hold(obs: np.ndarray, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros((obs.shape[0], 12)), state  # the servos' target 0; the torque sources' 0 N·m

    r = numpy_loop.rollout_models(models[:1], standing.take([0]), hold, np.zeros((1, 0)), sim, threads=1)
    assert r.status[0] == Status.TIME_LIMIT and abs(r.com_end[0] - r.com_start[0]) < 1e-3
    r = numpy_loop.rollout_models(models[1:], standing.take([1]), hold, np.zeros((1, 0)), sim, threads=1)
    assert r.status[0] == Status.FELL and r.end_time[0] < 3.0


def test_a_tilting_upper_body_ends_the_episode_before_it_lands() -> None:
    sim = SimConfig()
    model = compile_model(_c(servo=SERVO), sim)
    # leaning 40 degrees forward on servos that hold the legs straight: it tips over past 45
    pitched = dataclasses.replace(InitialState.standing(1, 12), root_pitch=np.array([0.7]))

    def hold(obs: np.ndarray, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros((1, 12)), state

    r = numpy_loop.rollout_models([model], pitched, hold, np.zeros((1, 0)), sim, threads=1, trace=True)
    assert r.reason[0] == TILT_REASON and r.status[0] == Status.FELL


def test_model_c_distance_pays_for_drift() -> None:
    r = numpy_loop.RolloutResult(
        status=np.array([1, 1, 1]),
        reason=["", "", ""],
        end_time=np.ones(3),
        com_start=np.zeros(3),
        com_end=np.array([1.0, -1.0, 0.1]),
        torque_integral=np.zeros(3),
        joint_torque_integral=np.zeros((3, 1)),
        abs_work=np.zeros(3),
        mass=np.ones(3),
        touchdowns=[np.zeros((0, 3))] * 3,
        step_lengths=[np.zeros(0)] * 3,
        lateral=np.array([0.25, -0.25, 0.3]),
    )
    np.testing.assert_allclose(r.distance, [0.75, 0.0, 0.0])  # forward only: backward earns nothing


def test_bad_model_c_bodies_are_clear_errors() -> None:
    with pytest.raises(MorphologyError, match="hip_width"):
        compile_model(_c(hip_width=0.0), SimConfig())
    with pytest.raises(MorphologyError, match="servo"):
        compile_model(_c(servo=dataclasses.replace(SERVO, no_load_speed=0.0)), SimConfig())


def test_a_sideways_push_moves_model_c_sideways() -> None:
    from bipedevo.simulation.disturbance import Disturbance

    sim = SimConfig()
    model = compile_model(_c(servo=SERVO), sim)

    def hold(obs: np.ndarray, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros((1, 12)), state

    def pushed(axis: int, impulse: float) -> numpy_loop.RolloutResult:
        push = Disturbance(push_times=(0.5,), push_impulse=impulse, push_axis=axis)
        standing = InitialState.standing(1, 12)
        return numpy_loop.rollout_models([model], standing, hold, np.zeros((1, 0)), sim, 1, disturbance=push)

    left, right, ahead = pushed(1, 0.5), pushed(1, -0.5), pushed(0, 0.5)
    assert left.lateral is not None and right.lateral is not None and ahead.lateral is not None
    assert left.lateral[0] > 1e-3 and right.lateral[0] < -1e-3  # a push to the left moves it left
    assert abs(ahead.lateral[0]) < 1e-6 < abs(ahead.com_end[0] - ahead.com_start[0])


def test_model_c_runs_end_to_end_and_its_gym_episode_is_its_replay(tmp_path: Path) -> None:
    """A cut-short model-C run with the pattern generator: export, replay, gait (Froude number,
    sideways sway) and the Gymnasium environment driven by the evolved policy agree."""
    from bipedevo import runner
    from bipedevo.assess import gait_metrics
    from bipedevo.config import io
    from bipedevo.interop.export import export, replay
    from bipedevo.interop.gym_env import BipedEnv
    from bipedevo.interop.robot import load_robot

    overrides = {
        "body": {"model": "C", "actuator": "servo"},
        "controller": {"kind": "pattern"},
        "phase1": {"population": 8, "generations": 2, "elites": 1},
        "phase2": {"population": 8, "generations": 1, "seeds_from_phase1": 4},
        "sim": {"episode_seconds": 1.0},
    }
    cfg = io.load(preset="quick", overrides=overrides)
    runner.run(cfg, tmp_path / "run", workers=1)
    folder = export(tmp_path / "run", tmp_path / "robot")
    replayed = replay(folder)
    env = BipedEnv(robot=folder)
    policy = env.evolved_policy()
    obs, info = env.reset(seed=0)
    assert env.observation_space.shape == (2 * 12 + 5 + 3,)
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs, info))
        if terminated or truncated:
            break
    end = info["episode_result"]
    assert (end["distance"], end["n_steps"], end["sim_time"]) == (
        replayed["distance"],
        replayed["n_steps"],
        replayed["sim_time"],
    )
    gait = gait_metrics.of_robot(load_robot(folder))
    assert gait["froude_number"] == pytest.approx(gait["speed_m_s"] ** 2 / (9.81 * 0.28))
    assert gait["lateral_sway_m"] >= 0.0 and "lateral_drift_m" in gait


def _random_genes(
    constants: dict[str, tuple[float, float, str]], rng: np.random.Generator, n: int
) -> dict[str, np.ndarray]:
    """n robots' genes: every constant drawn in its range, the body genes in theirs."""
    genes = {name: rng.uniform(lo, hi, n) for name, (lo, hi, _) in constants.items()}
    return {**genes, "shank_length": rng.uniform(0.03, 0.25, n), "hip_width": rng.uniform(0.06, 0.12, n)}


def _stand(shank: float, hip: float, knee: float) -> Status:
    """Model C held by the pattern generator in one posture (no rhythm, no feedback) for 5 s."""
    from bipedevo.controllers.pattern import CONSTANTS

    still = {name: 0.0 for name in CONSTANTS} | {"hip_offset": hip, "knee_offset": knee}
    walker = runpy.run_path(str(Path(__file__).parents[2] / "examples" / "feedback_walker_c.py"))
    return Status(walker["episode"](_c(shank, servo=SERVO), still, SimConfig()).status[0])


@pytest.mark.parametrize(("shank", "hip", "knee"), [(0.05, 0.3, 0.0), (0.14, -0.25, 0.6), (0.22, 0.2, 0.5)])
def test_the_stance_balance_makes_a_crouch_or_a_lean_stand(
    shank: float, hip: float, knee: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The ankle that holds the centre of mass over the plates (controllers.base.stance_balance)
    keeps a posture far from straight legs standing, where keeping the plates level under an
    upright upper body (b_knee = b_hip = 1) tips the robot over."""
    from bipedevo.controllers import base

    b_knee, b_hip = base.stance_balance(_c(shank, servo=SERVO))
    assert 0.3 < b_knee < 0.9 and 0.2 < b_hip < 0.35  # the statics of this body, by hand
    assert _stand(shank, hip, knee) == Status.TIME_LIMIT
    monkeypatch.setattr(base, "stance_balance", lambda morph: (1.0, 1.0))  # level plates
    assert _stand(shank, hip, knee) != Status.TIME_LIMIT


def test_the_pattern_generator_is_mirror_symmetric() -> None:
    """The same state with the legs exchanged (and the roll, sideways quantities negated) gives
    the same targets on the other leg, once the phase is shifted by half a period."""
    from bipedevo.controllers import mirror_maps
    from bipedevo.controllers.pattern import CONSTANTS, PhasePattern

    morph = _c(servo=SERVO)
    controller = PhasePattern(morph)
    rng = np.random.default_rng(1)
    params = controller.params(_random_genes(CONSTANTS, rng, 16), np.full(16, 2.0))
    obs = rng.normal(0.0, 0.3, (16, 2 * 12 + 14))
    obs[:, 12:14] = 0.0  # no foot loaded: no reset
    perm, sign, tau_perm, tau_sign = mirror_maps(morph)
    state = np.zeros((16, 3))
    state[:, 0] = rng.uniform(0.0, 2 * math.pi, 16)
    mirrored_state = state.copy()
    mirrored_state[:, 0] = np.mod(state[:, 0] + math.pi, 2 * math.pi)
    targets, _ = controller.act(params, obs, state, 0.005)
    mirrored, _ = controller.act(params, obs[:, perm] * sign, mirrored_state, 0.005)
    np.testing.assert_allclose(mirrored, targets[:, tau_perm] * tau_sign, atol=1e-12)
    assert not np.allclose(mirrored, targets)


def test_the_3d_oscillator_is_mirror_symmetric() -> None:
    """The legs exchanged in the observation and in the neurons (the left leg's pairs for the
    right's, the lateral pair's two neurons swapped) give the same targets on the other leg."""
    from bipedevo.controllers import mirror_maps
    from bipedevo.controllers.oscillator3d import CONSTANTS, NEURONS, Oscillator3d

    morph = _c(servo=SERVO)
    controller = Oscillator3d(morph)
    rng = np.random.default_rng(2)
    params = controller.params(_random_genes(CONSTANTS, rng, 16), np.full(16, 2.0))
    obs = rng.normal(0.0, 0.3, (16, 2 * 12 + 14))
    obs[:, 12:14] = rng.uniform(0.0, 1.0, (16, 2))
    state = rng.normal(0.0, 0.5, (16, 2 * NEURONS))
    neuron = np.r_[np.arange(6, 12), np.arange(0, 6), 13, 12]
    swap = np.r_[neuron, NEURONS + neuron]
    perm, sign, tau_perm, tau_sign = mirror_maps(morph)
    targets, after = controller.act(params, obs, state, 0.005)
    mirrored, mirrored_after = controller.act(params, obs[:, perm] * sign, state[:, swap], 0.005)
    np.testing.assert_allclose(mirrored, targets[:, tau_perm] * tau_sign, atol=1e-12)
    np.testing.assert_allclose(mirrored_after, after[:, swap], atol=1e-12)
    assert not np.allclose(mirrored, targets)


def test_a_weaker_servo_is_a_lower_stall_torque_not_a_narrower_range() -> None:
    from bipedevo.simulation.disturbance import perturbed_model

    model = compile_model(_c(servo=SERVO), SimConfig())
    weaker = perturbed_model(model, torque_limit=0.9)
    np.testing.assert_allclose(weaker.actuator_forcerange, 0.9 * model.actuator_forcerange)
    np.testing.assert_array_equal(weaker.actuator_ctrlrange, model.actuator_ctrlrange)
    torque = compile_model(_c(), SimConfig())
    np.testing.assert_allclose(
        perturbed_model(torque, torque_limit=0.9).actuator_ctrlrange, 0.9 * torque.actuator_ctrlrange
    )
