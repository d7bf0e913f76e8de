"""The presets: the quick preset's body and network let a phase-1 walker exist (issue 4)."""

from __future__ import annotations

import pytest

from bipedevo import config, genome
from bipedevo.evaluation.evaluators import simulate
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.simulation import objectives
from bipedevo.simulation.status import Status

# the best phase-1 robot of `bipedevo run --preset quick --seed 0` on the hard floor (studies/LOG.md)
QUICK_SEED0_WALKER = "aa1328bd83a68d603468c2a5b37cc0b225748efc5798a7ef38"


def _walk(damping: float) -> tuple[int, float, float, Status]:
    cfg = config.load(preset="quick", overrides={"sim": {"physics": {"joint_damping": damping}}})
    bits = genome.from_hex(QUICK_SEED0_WALKER, Blueprint(cfg).layout.total_bits)[None]
    r = simulate(cfg, bits, threads=1)
    return len(r.step_lengths[0]), float(r.distance[0]), float(r.end_time[0]), Status(int(r.status[0]))


def test_the_quick_preset_is_the_small_network_on_the_damped_body() -> None:
    cfg = config.load(preset="quick")
    assert cfg.sim.physics.joint_damping == pytest.approx(0.02)
    assert Blueprint(cfg).layout.total_bits == 197
    assert Blueprint(config.load(preset="paper-nn")).layout.total_bits == 962


def test_quick_seed0s_phase1_best_walks_the_whole_episode() -> None:
    steps, distance, end, status = _walk(0.02)
    assert status is Status.TIME_LIMIT and end == pytest.approx(5.0)
    # 21 steps and 2.6680 m here; a little slack for other CPUs' rounding
    assert steps >= 18 and distance == pytest.approx(2.6680, abs=0.05)


def test_the_same_robot_falls_at_once_on_near_frictionless_joints() -> None:
    # why the damping default is 0.02 (docs/paper.md): the gait lives on the servo's friction
    steps, distance, end, status = _walk(0.002)
    assert status is not Status.TIME_LIMIT and end < 0.1 and steps == 0 and distance < 0.05


# the preferred robots of `bipedevo run --preset paper-oscillator --seed S --set
# 'sim.step_length="absolute"'` on the hard floor (studies/LOG.md): seed 0's holds a split stance
# and lifts each foot in turn, seed 1's walks 6.32 m
SPLIT_STANCE = (
    "005027d16ca588b8b6965e006adf8324de0b7eb9d9d7995223e65eaaabd8f03319eb1a800398bd32dd558b888c16a3f0e0"
)
WALKER_TOWARD_MINUS_X = (
    "083011efa0202c75363a026d4abc2cef9a95f30a64131f11f55c526b9a9aa9356c2fb0320b6b9d29a03e5dcfd73a2f2560"
)


def _movability(hex_genome: str, step_length: str | None) -> tuple[float, float]:
    overrides = {} if step_length is None else {"sim": {"step_length": step_length}}
    cfg = config.load(preset="paper-oscillator", overrides=overrides)
    bits = genome.from_hex(hex_genome, Blueprint(cfg).layout.total_bits)[None]
    values = objectives.evaluate(simulate(cfg, bits, threads=1))
    return float(values["movability"][0]), float(values["distance"][0])


def test_every_preset_scores_signed_steps_and_a_version_1_config_absolute_ones() -> None:
    for name in config.PRESETS:
        assert config.load(preset=name).sim.step_length == "signed"
    assert config.load(preset="quick", overrides={"version": 1}).sim.step_length == "absolute"
    assert config.loads("seed = 0\n").sim.step_length == "absolute"  # a version-1 file: its default


def test_signed_steps_give_a_split_stance_no_regularity_and_a_walker_all_of_it() -> None:
    # why the oscillator presets score signed steps (docs/paper.md, "a step"): the split stance was
    # the front's best f_movability with absolute lengths, 8.494; the walker's score does not move
    split_absolute, split_distance = _movability(SPLIT_STANCE, "absolute")
    split_signed, _ = _movability(SPLIT_STANCE, None)
    assert split_absolute == pytest.approx(8.494, abs=0.01) and split_distance < 0.5
    assert split_signed < 1.0
    walker_absolute, walker_distance = _movability(WALKER_TOWARD_MINUS_X, "absolute")
    walker_signed, _ = _movability(WALKER_TOWARD_MINUS_X, None)
    assert walker_distance > 6.0 and walker_signed == walker_absolute == pytest.approx(5.764, abs=0.01)


# the planar presets' seed-0 run ids just before they took the two-timestep plan (a6ef9ee): one
# key gives back the runs they made, whose first generations main's golden digests held
BEFORE_THE_PLAN = {
    "quick": "250770a5fe56",
    "quick-oscillator": "64c958052930",
    "paper-nn": "8eb71812abb2",
    "paper-oscillator": "4fbc436d9acc",
}


@pytest.mark.parametrize("name", list(BEFORE_THE_PLAN))
def test_the_planar_presets_select_on_two_timesteps_and_their_earlier_runs_are_one_key_away(
    name: str,
) -> None:
    from bipedevo.config.versions import run_id

    preset = config.load(preset=name)
    assert preset.robustness.plan == "timestep-v1"
    earlier = config.load(preset=name, overrides={"robustness": {"plan": "nominal"}})
    assert run_id(config.to_dict(earlier)) == BEFORE_THE_PLAN[name]
    assert run_id(config.to_dict(preset)) != BEFORE_THE_PLAN[name]
