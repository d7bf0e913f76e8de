"""The compiled episode loop against the NumPy loop (the reference), robot for robot.

Tolerances (docs/engine.md): the kernels round differently from NumPy's vectorised
tanh and BLAS products by an ulp, so trajectories agree to ~1e-12 over 1 s; over a
whole 5 s episode a chaotic gait can amplify that (the shipped network walker's
final pose moves by up to 4 cm), while its step count stays the same. A robot stepped in
Python with a compiled run's arithmetic (engine.python_act) lives its episode bit for bit.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

from bipedevo import config as config_mod
from bipedevo import engine
from bipedevo.engine import kernels, verify
from bipedevo.evaluation.evaluators import simulate
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.interop.robot import EXAMPLE_WALKER, load_robot
from bipedevo.simulation import objectives

VARIANTS = {
    "network (model A)": ("quick", {}),
    "network (model B)": ("quick", {"body": {"model": "B", "torque_limit": 2.0}}),
    "the paper's torque oscillator (model B)": (
        "quick-oscillator",
        {"controller": {"oscillator": {"variant": "paper"}}, "sim": {"planted_start": False}},
    ),
    "the servo oscillator, every path": ("quick-oscillator", {}),
    "the servo oscillator, a touch threshold": (
        "quick-oscillator",
        {"controller": {"oscillator": {"touch_threshold": 0.05}}},
    ),
    "network (model C, servo joints)": ("quick", {"body": {"model": "C", "actuator": "servo"}}),
    "network (model C, torque joints)": ("quick", {"body": {"model": "C"}}),
    "network (model C, servos with backlash)": (
        "quick",
        {"body": {"model": "C", "actuator": "servo", "servo": {"backlash": 0.03}}},
    ),
    "the pattern generator (model C)": ("quick-3d", {}),
    "the 3-D oscillator (model C)": ("quick-3d", {"controller": {"kind": "oscillator-3d"}}),
}


def _config(preset: str, overrides: dict, loop: str, seconds: float = 1.0) -> config_mod.Config:
    merged = {**overrides, "sim": {**overrides.get("sim", {}), "loop": loop, "episode_seconds": seconds}}
    return config_mod.load(preset=preset, overrides=merged)


def _both(preset: str, overrides: dict, n: int = 120, seed: int = 3, seconds: float = 1.0, threads: int = 2):
    out = []
    for loop in ("python", "compiled"):
        cfg = _config(preset, overrides, loop, seconds)
        bits = Blueprint(cfg).layout.random(n, np.random.default_rng(seed))
        out.append(simulate(cfg, bits, threads))
    return out


def test_the_self_check_passes_here():
    assert verify.problem() is None


SECONDS: dict[str, float] = {}


PLANAR = [name for name in VARIANTS if "model C" not in name]


@pytest.mark.parametrize("name", PLANAR)
def test_random_robots_end_alike_and_objectives_agree(name):
    preset, overrides = VARIANTS[name]
    reference, compiled = _both(preset, overrides, seconds=SECONDS.get(name, 1.0))
    assert np.array_equal(reference.status, compiled.status)
    assert reference.reason == compiled.reason
    assert np.array_equal(reference.end_time, compiled.end_time)
    assert [len(s) for s in reference.step_lengths] == [len(s) for s in compiled.step_lengths]
    want, got = objectives.evaluate(reference), objectives.evaluate(compiled)
    for key in ("distance", "efficiency", "movability"):
        np.testing.assert_allclose(got[key], want[key], rtol=1e-6, atol=1e-12, err_msg=key)
    np.testing.assert_allclose(compiled.final_qpos, reference.final_qpos, atol=1e-9)


@pytest.mark.parametrize("name", list(VARIANTS))
def test_a_robot_stepped_in_python_lives_its_compiled_episode(name):
    """engine.python_act: the NumPy loop with a compiled run's arithmetic (what the Gymnasium
    environment and the viewer step) gives every robot its compiled episode, bit for bit."""
    preset, overrides = VARIANTS[name]
    cfg = _config(preset, overrides, "compiled")
    bp = Blueprint(cfg)
    ph = bp.decode(bp.layout.random(60, np.random.default_rng(3)))
    models = [engine.dispatch.numpy_loop.compile_model(m, cfg.sim) for m in ph.morphologies]
    act = engine.python_act(bp.controller, ph.params, cfg.sim)
    python = engine.dispatch.numpy_loop.rollout_models(
        models, ph.initial, act, ph.controller_state, cfg.sim, 2
    )
    compiled = engine.rollout_models(
        models, ph.initial, bp.controller, ph.params, ph.controller_state, cfg.sim, 2
    )
    assert python.reason == compiled.reason
    for field in ("status", "end_time", "com_end", "torque_integral", "abs_work", "final_qpos"):
        np.testing.assert_array_equal(getattr(python, field), getattr(compiled, field), err_msg=field)
    assert [s.tolist() for s in python.step_lengths] == [s.tolist() for s in compiled.step_lengths]


def test_the_shipped_walker_walks_alike():
    robot = load_robot(EXAMPLE_WALKER)
    one_second = dataclasses.replace(robot.sim, episode_seconds=1.0)
    reference = robot.rollout(sim=one_second)
    compiled = robot.rollout(sim=dataclasses.replace(one_second, loop="compiled"))
    np.testing.assert_allclose(compiled.distance, reference.distance, rtol=1e-9)
    np.testing.assert_allclose(compiled.abs_work, reference.abs_work, rtol=1e-9)
    whole = robot.rollout(sim=dataclasses.replace(robot.sim, loop="compiled"), trace=True)
    assert len(whole.step_lengths[0]) == len(robot.rollout().step_lengths[0]) == 24
    assert whole.end_time[0] == 5.0


def test_traces_agree():
    robot = load_robot(EXAMPLE_WALKER)
    sim = dataclasses.replace(robot.sim, episode_seconds=0.5)
    reference = robot.rollout(sim=sim, trace=True).trace
    compiled = robot.rollout(sim=dataclasses.replace(sim, loop="compiled"), trace=True).trace
    assert reference is not None and compiled is not None
    np.testing.assert_allclose(compiled.qpos, reference.qpos, atol=1e-10)
    np.testing.assert_allclose(compiled.torque, reference.torque, atol=1e-10)
    np.testing.assert_allclose(compiled.com_x, reference.com_x, atol=1e-10)
    assert np.array_equal(compiled.foot_contact, reference.foot_contact)


def test_bit_identical_at_any_thread_count_and_in_any_batch():
    preset, overrides = VARIANTS["the servo oscillator, every path"]
    cfg = _config(preset, overrides, "compiled", seconds=0.5)
    bits = Blueprint(cfg).layout.random(40, np.random.default_rng(5))
    one, two = simulate(cfg, bits, 1), simulate(cfg, bits, 2)
    for name in ("status", "end_time", "com_end", "abs_work", "final_qpos", "joint_torque_integral"):
        assert np.array_equal(getattr(one, name), getattr(two, name)), name
    alone = simulate(cfg, bits[7:8], 1)
    assert alone.com_end[0] == one.com_end[7] and alone.abs_work[0] == one.abs_work[7]


def test_divergence_and_speed_rules_stop_robots_alike(monkeypatch: pytest.MonkeyPatch):
    # a speed limit that many random robots break at once, in both loops
    monkeypatch.setattr("bipedevo.simulation.readout.MAX_SPEED", 3.0)
    monkeypatch.setattr("bipedevo.engine.loop.MAX_SPEED", 3.0)
    reference, compiled = _both("quick", {}, n=60)
    assert any("sim.max_speed" in r for r in reference.reason)
    assert reference.reason == compiled.reason
    assert np.array_equal(reference.end_time, compiled.end_time)


def test_non_finite_torque_stops_robots_alike():
    cfg = _config("quick", {}, "compiled")
    bp = Blueprint(cfg)
    ph = bp.decode(bp.layout.random(4, np.random.default_rng(0)))
    params = dataclasses.replace(ph.params, w_out=ph.params.w_out.copy())
    params.w_out[1] = np.nan
    results = [
        engine.rollout(
            ph.morphologies,
            ph.initial,
            bp.controller,
            params,
            ph.controller_state,
            dataclasses.replace(cfg.sim, loop=loop),
            1,
        )
        for loop in ("python", "compiled")
    ]
    assert results[0].reason[1] == results[1].reason[1] == "controller output is not finite"
    assert results[0].end_time[1] == results[1].end_time[1] == 0.0
    assert results[0].reason == results[1].reason


def test_a_controller_without_a_kernel_runs_on_the_numpy_loop_with_a_warning(monkeypatch):
    monkeypatch.setattr(kernels, "unsupported_reason", lambda controller: "a test says no")
    cfg = _config("quick", {}, "compiled", seconds=0.3)
    bits = Blueprint(cfg).layout.random(6, np.random.default_rng(1))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fallback = simulate(cfg, bits, 1)
    assert any("a test says no" in str(w.message) for w in caught)
    reference = simulate(_config("quick", {}, "python", seconds=0.3), bits, 1)
    assert np.array_equal(fallback.final_qpos, reference.final_qpos)  # the NumPy loop itself


def test_the_loop_is_part_of_the_run_identity():
    from bipedevo.store.directory import run_id

    python = config_mod.load(preset="quick", overrides={"sim": {"loop": "python"}})
    compiled = config_mod.load(preset="quick", overrides={"sim": {"loop": "compiled"}})
    assert run_id(python) != run_id(compiled)


def test_the_cache_folder_is_named_by_the_engine_sources(tmp_path, monkeypatch):
    """Numba invalidates a cached function when its own file changes, not a callee's: the
    folder, named by a digest of every engine source, changes with any of them."""
    import numba

    from bipedevo.engine import native

    assert native._cache_dir() == numba.config.CACHE_DIR
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    here = native._cache_dir()
    assert here.startswith(str(tmp_path)) and "engine-" in here


@pytest.mark.parametrize("name", list(VARIANTS))
def test_the_numpy_controllers_compute_what_the_kernels_compute(name):
    """The NumPy controllers (controllers/) are the readable reference the kernels are held to:
    on a random robot's observations, the same torques and states to the ulps of NumPy's
    vectorised tanh and products."""
    preset, overrides = VARIANTS[name]
    cfg = _config(preset, overrides, "python")
    bp = Blueprint(cfg)
    ph = bp.decode(bp.layout.random(40, np.random.default_rng(5)))
    rng = np.random.default_rng(6)
    spatial = bp.prototype.spatial
    width = len(bp.joints) * 2 + 7 + (7 if spatial else 0)
    obs = rng.normal(0.0, 0.5, (40, width))
    obs[:, len(bp.joints) : len(bp.joints) + 2] = rng.uniform(0.0, 1.5, (40, 2))  # foot forces
    compiled = engine.python_act(bp.controller, ph.params, dataclasses.replace(cfg.sim, loop="compiled"))
    state_n, state_k = ph.controller_state, ph.controller_state
    for _ in range(20):
        torque_n, state_n = bp.controller.act(ph.params, obs, state_n, cfg.sim.control_dt)
        torque_k, state_k = compiled(obs, state_k)
        np.testing.assert_allclose(torque_k, torque_n, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(state_k, state_n, rtol=1e-12, atol=1e-12)
        obs = obs + rng.normal(0.0, 0.05, obs.shape)
