"""A perturbed episode: the model's changes, and what the loop adds (noise, delay, push)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from bipedevo import config as config_mod
from bipedevo import engine
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.interop.robot import EXAMPLE_WALKER, load_robot
from bipedevo.simulation import objectives
from bipedevo.simulation.disturbance import (
    LONGEST_STEP_S,
    Disturbance,
    GaitPushes,
    delayed,
    perturbed_model,
)
from bipedevo.simulation.morphology import Morphology, compile_model
from bipedevo.simulation.numpy_loop import compile_batch
from bipedevo.simulation.results import RolloutResult


def test_perturbed_model_scales_a_copy_and_leaves_the_cached_model_alone() -> None:
    cfg = config_mod.load(preset="quick-oscillator")
    model = compile_model(Morphology("B", 0.14), cfg.sim)
    mass, friction = model.body_mass.copy(), model.geom_friction.copy()
    limit = model.actuator_ctrlrange.copy()
    out = perturbed_model(model, 1.05, 0.9, 0.7, 0.9, 0.0005)
    upper = model.body("upper_body").id
    assert out.body_mass[upper] == pytest.approx(mass[upper] * 1.05 * 0.9)
    assert out.body_mass[2] == pytest.approx(mass[2] * 1.05)
    assert np.allclose(out.geom_friction[:, 0], friction[:, 0] * 0.7)
    assert np.allclose(out.actuator_ctrlrange, limit * 0.9)
    assert out.opt.timestep == 0.0005
    assert np.array_equal(model.body_mass, mass) and model.opt.timestep == cfg.sim.timestep


def test_a_delayed_torque_arrives_that_many_steps_late() -> None:
    held: list[np.ndarray] = []
    sent = [np.full((1, 2), float(k + 1)) for k in range(5)]
    applied = [delayed(t, held, 2)[0, 0] for t in sent]
    assert applied == [0.0, 0.0, 1.0, 2.0, 3.0]
    assert delayed(sent[0], [], 0) is sent[0]


def test_a_noise_table_of_the_wrong_shape_is_refused() -> None:
    with pytest.raises(ValueError, match="sensor noise of shape"):
        Disturbance(noise=np.zeros((3, 4))).check(200, 13)
    with pytest.raises(ValueError, match="delay"):
        Disturbance(delay=-1).check(200, 13)


def _random(
    preset: str,
    n: int,
    seed: int,
    loop: str,
    disturbance: Disturbance,
    seconds: float = 1.0,
    terminate: bool = True,
) -> RolloutResult:
    """n random robots of a preset on either loop; terminate False: never ended by the rules."""
    sim = {"loop": loop, "episode_seconds": seconds, "terminate": terminate}
    cfg = config_mod.load(preset=preset, overrides={"sim": sim})
    bp = Blueprint(cfg)
    ph = bp.decode(bp.layout.random(n, np.random.default_rng(seed)))
    models = compile_batch(ph.morphologies, cfg.sim)
    return engine.rollout_models(
        models,
        ph.initial,
        bp.controller,
        ph.params,
        ph.controller_state,
        cfg.sim,
        2,
        False,
        terminate,
        disturbance,
    )


@pytest.mark.parametrize("preset", ["quick", "quick-oscillator"])
def test_both_loops_apply_noise_delay_and_push_alike(preset: str) -> None:
    columns = 2 * (3 if preset == "quick" else 4) + 7
    noise = np.random.default_rng(1).normal(0.0, 0.01, (200, columns))
    disturbance = Disturbance(noise=noise, delay=1, push_times=(0.3,), push_impulse=0.02)
    reference = _random(preset, 60, 4, "python", disturbance)
    compiled = _random(preset, 60, 4, "compiled", disturbance)
    assert np.array_equal(reference.status, compiled.status)
    assert reference.reason == compiled.reason
    want, got = objectives.evaluate(reference), objectives.evaluate(compiled)
    for key in objectives.NAMES:
        np.testing.assert_allclose(got[key], want[key], rtol=1e-6, atol=1e-12, err_msg=key)
    # and the disturbance changed the episodes: it is applied, not ignored
    calm = _random(preset, 60, 4, "compiled", Disturbance())
    assert not np.allclose(calm.com_end, compiled.com_end)


def _pushed(loop: str, disturbance: Disturbance) -> RolloutResult:
    """One random quick robot's first 0.1 s, never ended by the rules: a push's whole effect."""
    return _random("quick", 1, 0, loop, disturbance, seconds=0.1, terminate=False)


def test_a_push_moves_the_robot_by_its_impulse() -> None:
    # a forward push of J N·s on a robot of mass m adds J / m to its centre of mass's speed
    runs = {
        (impulse, loop): _pushed(loop, Disturbance(push_times=(0.05,), push_impulse=impulse))
        for impulse in (0.0, 0.01)
        for loop in ("python", "compiled")
    }
    for loop in ("python", "compiled"):
        moved = runs[0.01, loop].com_end[0] - runs[0.0, loop].com_end[0]
        mass = float(runs[0.0, loop].mass[0])
        # pushed at 0.05 s, for 0.05 s more (less what the feet's friction takes back)
        assert 0.3 * 0.01 / mass * 0.05 < moved < 1.2 * 0.01 / mass * 0.05


def test_a_train_of_pushes_gives_each_its_impulse_in_both_loops() -> None:
    # two pushes of J N·s add 2 J / m to the free-floating robot's momentum where one adds J / m,
    # and both loops apply them at the same steps
    ends = {
        (times, loop): float(_pushed(loop, Disturbance(push_times=times, push_impulse=0.01)).com_end[0])
        for times in ((), (0.05,), (0.05, 0.07))
        for loop in ("python", "compiled")
    }
    for loop in ("python", "compiled"):
        one = ends[(0.05,), loop] - ends[(), loop]
        two = ends[(0.05, 0.07), loop] - ends[(), loop]
        # the second push comes 0.02 s later, so it has 0.02 s less to move the robot: 0.05 s
        # against 0.03 s of 0.01 / m m/s each, less what friction takes back
        assert one > 0 and 1.3 * one < two < 1.9 * one, (loop, one, two)
    for times in ((0.05,), (0.05, 0.07)):
        assert abs(ends[times, "python"] - ends[times, "compiled"]) < 1e-9


def test_push_steps_and_the_compiled_loops_mask_agree() -> None:
    d = Disturbance(push_times=(0.05, 0.5, 0.05), push_impulse=0.01)
    assert d.push_steps(0.005).tolist() == [10, 100]
    mask = d.push_mask(0.005, 50)  # a push after the last control step is none
    assert mask.shape == (50,) and np.flatnonzero(mask).tolist() == [10]
    assert Disturbance().push_mask(0.005, 50).shape == (0,)
    with pytest.raises(ValueError, match="push time"):
        Disturbance(push_times=(-0.1,)).check(200, 13)


def _floor_height(model, x: float) -> float:
    """The floor's height at x, from a ray cast straight down onto the world body's geoms."""
    import mujoco

    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    geomid = np.zeros(1, np.int32)
    start, down = np.array([x, 0.0, 1.0]), np.array([0.0, 0.0, -1.0])
    # bodyexclude = the robot's root body: only the world's geoms (the floor and its steps) count
    return 1.0 - mujoco.mj_ray(model, data, start, down, None, 1, 1, geomid)


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_a_staircase_rises_by_the_step_height_at_each_of_its_places(direction: float) -> None:
    from bipedevo.simulation.disturbance import stepped_model
    from bipedevo.simulation.morphology import to_mjcf

    cfg = config_mod.load(preset="quick")
    xml = to_mjcf(Morphology("A", 0.14), cfg.sim)
    model = stepped_model(xml, direction * 0.1, direction, 0.005, more=[direction * 0.25, direction * 0.4])
    heights = [_floor_height(model, direction * x) for x in (0.05, 0.15, 0.3, 0.45, 2.0)]
    assert heights == pytest.approx([0.0, 0.005, 0.010, 0.015, 0.015], abs=1e-9)
    one = stepped_model(xml, direction * 0.1, direction, 0.005)
    assert [_floor_height(one, direction * x) for x in (0.05, 0.3)] == pytest.approx([0.0, 0.005], abs=1e-9)


def test_a_gait_timed_push_comes_its_phase_of_the_last_step_after_the_touchdown() -> None:
    # one robot, 5 ms steps: the right foot touches at step 9 after 9 steps off the floor (short
    # of TOUCHDOWN_SWING_S: no touchdown), lifts, and lands at step 29 after 15 off; its step is
    # then the 30 since the episode's start (a touchdown at step -1), and the pushes armed at
    # 0.1 s (step 20) come at once (phase 0) and half that step, 15 steps, after the touchdown
    d = Disturbance(push_times=(0.1, 0.1), push_impulse=0.01, push_phases=(0.5, 0.0))
    gait = GaitPushes(d, 0.005, 1)
    contact = np.zeros((60, 1, 2), bool)
    contact[:, 0, 0] = True  # the left foot stays down: no touchdown of its own
    contact[9:14, 0, 1] = True
    contact[29:, 0, 1] = True
    pushed = []
    for k in range(60):
        pushed.append(bool(gait.pushed(k)[0]))
        gait.update(k, contact[k])
    assert np.flatnonzero(pushed).tolist() == [30, 45]
    # one that takes no step is pushed LONGEST_STEP_S after its push is armed, as by the clock
    stands = GaitPushes(Disturbance(push_times=(0.1,), push_impulse=0.01, push_phases=(0.3,)), 0.005, 1)
    down = np.ones((1, 2), bool)
    times = []
    for k in range(300):
        if stands.pushed(k)[0]:
            times.append(k)
        stands.update(k, down)
    assert times == [20 + round(LONGEST_STEP_S / 0.005)]
    with pytest.raises(ValueError, match="push phases"):
        Disturbance(push_times=(0.1,), push_impulse=0.01, push_phases=(1.0,)).check(200, 13)
    assert not Disturbance(push_times=(0.1,), push_phases=(0.2,)).gait_timed  # no impulse: no push


def test_both_loops_time_a_walkers_push_by_its_gait_alike() -> None:
    from bipedevo.assess.robustness import Perturbation, run_perturbed

    walker = load_robot(EXAMPLE_WALKER)
    runs = {}
    for loop in ("python", "compiled"):
        robot = dataclasses.replace(walker, sim=dataclasses.replace(walker.sim, loop=loop))
        for phases in ((), (0.0,), (0.5,)):
            push = Perturbation("push", push=(1.0, 0.01), push_phase=phases[0] if phases else None)
            runs[loop, phases] = run_perturbed(robot, push, trace=True)
    for phases in ((), (0.0,), (0.5,)):
        a, b = runs["python", phases], runs["compiled", phases]
        assert a.trace is not None and b.trace is not None
        np.testing.assert_allclose(b.trace.com_x, a.trace.com_x, rtol=0, atol=1e-9)
    # by the gait the push comes after 1 s, at the touchdown (phase 0) or half a step later: the
    # episodes part from the clock's, and from each other, after 1 s and not before
    com = {phases: runs["compiled", phases].trace.com_x[0] for phases in ((), (0.0,), (0.5,))}
    at_one = round(1.0 / walker.sim.control_dt)
    for x, y in (((), (0.0,)), ((0.0,), (0.5,))):
        assert np.array_equal(com[x][:at_one], com[y][:at_one])
        assert not np.allclose(com[x], com[y])
