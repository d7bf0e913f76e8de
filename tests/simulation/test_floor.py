"""The hard floor and the geometric touch rule (sim.physics.contact_timeconst, sim.detection.touch_margin)."""

from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np
import pytest

from bipedevo.config import ConfigError, Detection, Physics, SimConfig
from bipedevo.simulation.morphology import Morphology, compile_model, to_mjcf
from bipedevo.simulation.numpy_loop import EpisodeStepper, rollout
from bipedevo.simulation.results import InitialState
from bipedevo.simulation.status import Status
from tests.simulation.test_numpy_loop import constant

HARD = SimConfig(
    episode_seconds=1.0, physics=Physics(contact_timeconst=0.002), detection=Detection(touch_margin=0.0005)
)
# MuJoCo's default floor
SOFT = SimConfig(
    episode_seconds=1.0, physics=Physics(contact_timeconst=0.02), detection=Detection(touch_margin=0.0)
)


def test_every_geom_carries_the_floor_time_constant_and_the_soft_mjcf_is_unchanged() -> None:
    # MuJoCo mixes the two geoms' solref of a contact: the floor's alone would be averaged away
    model = compile_model(Morphology("B", 0.14), HARD)
    assert np.all(model.geom_solref[:, 0] == 0.002)
    assert 'solref="' not in to_mjcf(Morphology("B", 0.14), SOFT)


def test_the_floor_and_the_margin_are_checked() -> None:
    with pytest.raises(ConfigError, match="contact_timeconst"):
        SimConfig(
            timestep=0.002,
            control_dt=0.004,
            physics=Physics(contact_timeconst=0.002, joint_limit_timeconst=0.004),
        )._check()
    with pytest.raises(ConfigError, match="touch_margin"):
        SimConfig(
            detection=Detection(touch_margin=0.002)
        )._check()  # the foot reaches 2 mm below its shank's end


def test_link_clearance_is_the_lowest_point_of_a_part_other_than_a_foot(rng: np.random.Generator) -> None:
    n = 40
    init = replace(
        InitialState.standing(n, 4),
        root_pitch=rng.uniform(-1.0, 1.0, n),
        joint_angles=np.column_stack(
            [rng.uniform(0, 1.5, n), rng.uniform(-1.5, 1.5, (n, 2)), rng.uniform(0, 1.5, n)]
        ),
    )
    models = [compile_model(Morphology("B", s), HARD) for s in rng.uniform(0.05, 0.25, n)]
    out = EpisodeStepper(models, init, HARD, 1, False).out
    clearance = out.link_clearance()
    data = mujoco.MjData(models[0])
    for i in range(n):  # MuJoCo's own signed distance of each link to the floor
        data.qpos[:] = out.qpos[i]
        mujoco.mj_kinematics(models[i], data)
        want = min(mujoco.mj_geomDistance(models[i], data, int(g), 0, 1.0, None) for g in out.link_ids)
        assert clearance[i] == pytest.approx(want, abs=1e-9)
    straight = EpisodeStepper(models[:1], InitialState.standing(1, 4), HARD, 1, False).out
    # straight legs on the floor: a shank's end sits foot radius - link radius above it
    assert straight.link_clearance()[0] == pytest.approx(
        HARD.physics.foot_radius - HARD.physics.link_radius, abs=1e-6
    )


def test_a_split_stance_stands_on_the_hard_floor_but_touches_the_soft_one_with_a_shank() -> None:
    # the fault: a foot sinks ~2 mm into MuJoCo's soft floor, and the shank, 2 mm above
    # the foot's lowest point, "touches"; on the hard floor the stance is what it is: it stands
    init = replace(
        InitialState.standing(1, 3), joint_angles=np.array([[0.0, 0.5, 0.0]]), root_pitch=np.array([0.4])
    )
    morphs, still = [Morphology("A", 0.14)], constant(np.zeros(3))
    soft = rollout(morphs, init, still, np.zeros((1, 0)), SOFT)
    assert Status(int(soft.status[0])) is Status.FELL and soft.end_time[0] < 0.2
    hard = rollout(morphs, init, still, np.zeros((1, 0)), HARD)
    assert Status(int(hard.status[0])) is Status.TIME_LIMIT


def test_without_the_margin_a_foot_resting_on_the_hard_floor_flickers_off_it() -> None:
    # crouched, torque-free: the knees buckle onto the floor. With no margin the loaded feet lose
    # MuJoCo's contact for control steps at a time and the fall reads as "both feet off the floor"
    morphs = [Morphology("A", 0.14)]
    init = replace(InitialState.standing(1, 3), joint_angles=np.array([[0.3, 0.0, 0.3]]))
    still = constant(np.zeros(3))
    flicker = rollout(
        morphs,
        init,
        still,
        np.zeros((1, 0)),
        replace(HARD, detection=replace(HARD.detection, touch_margin=0.0)),
    )
    assert Status(int(flicker.status[0])) is Status.AIRBORNE
    fell = rollout(morphs, init, still, np.zeros((1, 0)), HARD)
    assert Status(int(fell.status[0])) is Status.FELL
    assert fell.reason[0] == "a part other than a foot touched the floor"


def test_a_foot_within_the_margin_is_on_the_floor() -> None:
    init = InitialState.standing(1, 3)
    models = [compile_model(Morphology("A", 0.14), HARD)]
    stepper = EpisodeStepper(models, init, HARD, 1, False)
    out = stepper.out
    out.qpos[0, 1] += 0.0003  # lift the robot 0.3 mm: no contact, but within 0.5 mm
    stepper.b.forward()
    assert not (out.sensordata[0, [0, 4]] > 0).any()
    assert out.foot_contact()[0].all()
    out.qpos[0, 1] += 0.0005  # 0.8 mm: off the floor
    stepper.b.forward()
    assert not out.foot_contact()[0].any()


# the preferred robot of `bipedevo run --preset quick --seed 0` on the hard floor (studies/LOG.md)
QUICK_SEED0_PREFERRED = "a811283d87ae89607468c03433dcc8b036246554138e276730"


@pytest.mark.parametrize("divisor", [2, 4])
def test_the_quick_seed0_walker_keeps_its_gait_at_a_finer_timestep(divisor: int) -> None:
    from bipedevo import config, genome
    from bipedevo.evaluation.evaluators import simulate
    from bipedevo.evaluation.phenotype import Blueprint

    cfg = config.load(preset="quick")
    bits = genome.from_hex(QUICK_SEED0_PREFERRED, Blueprint(cfg).layout.total_bits)[None]
    nominal = simulate(cfg, bits, threads=1)
    fine = replace(cfg, sim=replace(cfg.sim, timestep=cfg.sim.timestep / divisor))
    finer = simulate(fine, bits, threads=1)
    assert len(nominal.step_lengths[0]) == 16 and nominal.end_time[0] == 5.0
    assert len(finer.step_lengths[0]) == 16 and finer.end_time[0] == 5.0
    assert finer.distance[0] >= 0.9 * nominal.distance[0]


# the preferred robot of `bipedevo run --preset paper-oscillator --seed 2` (studies/LOG.md): its
# fastest landing sinks 2.06 mm at one physics step, which brings its shank's end within the
# touch margin between two control steps
PAPER_OSCILLATOR_SEED2_PREFERRED = (
    "30d6b8564ecb8a8df9875f23f2a5a3ecc162e9c5c678381da9845f887f72e2251d9163adad3b96c65b9e5cbdc403ef5080"
)


@pytest.mark.parametrize("loop", ["compiled", "python"])
def test_a_shank_that_skims_the_floor_between_two_control_steps_ends_the_episode_at_every_physics_step(
    loop: str,
) -> None:
    from bipedevo import config, genome
    from bipedevo.evaluation.evaluators import simulate
    from bipedevo.evaluation.phenotype import Blueprint

    cfg = config.load(preset="paper-oscillator", overrides={"sim": {"loop": loop}})
    bits = genome.from_hex(PAPER_OSCILLATOR_SEED2_PREFERRED, Blueprint(cfg).layout.total_bits)[None]
    control = simulate(cfg, bits, threads=1)
    assert len(control.step_lengths[0]) == 41 and control.end_time[0] == 5.0
    physics_step = replace(cfg.sim.detection, touch_check="physics_step")
    every = simulate(replace(cfg, sim=replace(cfg.sim, detection=physics_step)), bits, threads=1)
    assert Status(int(every.status[0])) is Status.FELL
    assert every.end_time[0] == pytest.approx(1.105)
    assert every.reason[0] == "a part other than a foot touched the floor"


def test_checking_every_physics_step_only_ends_episodes_sooner_and_both_loops_agree() -> None:
    from bipedevo import config
    from bipedevo.evaluation.evaluators import simulate
    from bipedevo.evaluation.phenotype import Blueprint

    ends = {}
    for loop in ("python", "compiled"):
        for check in ("control_step", "physics_step"):
            cfg = config.load(
                preset="quick-oscillator",
                overrides={
                    "sim": {"loop": loop, "detection": {"touch_check": check}, "episode_seconds": 2.0}
                },
            )
            bits = Blueprint(cfg).layout.random(200, np.random.default_rng(3))
            r = simulate(cfg, bits, threads=2)
            ends[loop, check] = (r.status, r.end_time)
    for check in ("control_step", "physics_step"):
        assert np.array_equal(ends["python", check][0], ends["compiled", check][0])
        assert np.array_equal(ends["python", check][1], ends["compiled", check][1])
    before, after = ends["compiled", "control_step"][1], ends["compiled", "physics_step"][1]
    assert np.all(after <= before) and np.sum(after < before) >= 2


# the preferred robot of the quick preset evolved under perturbation (studies/LOG.md, "Three
# episodes at every timestep"): seed 1 of `bipedevo sweep --preset quick --seeds 0-4 --set
# robustness.episodes=3 --set 'robustness.combine="worst-in-phase-2"' --set
# 'robustness.timesteps="cycled"' --set robustness.floor_step=0.005`
QUICK_ROBUST_SEED1_PREFERRED = "36c9f5d60b735aae70fdbc703fab40c220254fd36815d1d710"


@pytest.mark.parametrize("divisor", [2, 4])
def test_a_walker_evolved_at_every_timestep_keeps_its_steps_and_distance_at_finer_ones(divisor: int) -> None:
    from bipedevo import config, genome
    from bipedevo.evaluation.evaluators import simulate
    from bipedevo.evaluation.phenotype import Blueprint

    cfg = config.load(preset="quick")  # the nominal episode: the [robustness] keys change no robot
    bits = genome.from_hex(QUICK_ROBUST_SEED1_PREFERRED, Blueprint(cfg).layout.total_bits)[None]
    nominal = simulate(cfg, bits, threads=1)
    finer = simulate(replace(cfg, sim=replace(cfg.sim, timestep=cfg.sim.timestep / divisor)), bits, threads=1)
    assert len(nominal.step_lengths[0]) == 24 and nominal.end_time[0] == 5.0
    assert len(finer.step_lengths[0]) == 24 and finer.end_time[0] == 5.0
    assert finer.distance[0] >= 0.95 * nominal.distance[0]
