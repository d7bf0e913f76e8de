"""The presets: the quick preset's body and network let a phase-1 walker exist (issue 4)."""

from __future__ import annotations

import pytest

from bipedevo import config
from bipedevo.evolution import genome
from bipedevo.evolution.evaluators import simulate
from bipedevo.evolution.phenotype import Blueprint
from bipedevo.simulation.status import Status

# the best phase-1 robot of `bipedevo run --preset quick --seed 0` on the hard floor (docs/results.md)
QUICK_SEED0_WALKER = "aa1328bd83a68d603468c2a5b37cc0b225748efc5798a7ef38"


def _walk(damping: float) -> tuple[int, float, float, Status]:
    cfg = config.load(preset="quick", overrides={"sim": {"joint_damping": damping}})
    bits = genome.from_hex(QUICK_SEED0_WALKER, Blueprint(cfg).layout.total_bits)[None]
    r = simulate(cfg, bits, threads=1)
    return len(r.step_lengths[0]), float(r.distance[0]), float(r.end_time[0]), Status(int(r.status[0]))


def test_the_quick_preset_is_the_small_network_on_the_damped_body() -> None:
    cfg = config.load(preset="quick")
    assert cfg.sim.joint_damping == pytest.approx(0.02)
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
