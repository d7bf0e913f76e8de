"""How deep feet go into the floor (studies/tools/landing.py): the hard floor's drop test and the
soft-floor walker's deepest landing, the figures docs/paper.md ("The floor") gives."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Literal

import pytest

from bipedevo.config import Detection, Physics, SimConfig
from bipedevo.interop.robot import load_robot
from landing import drop_depth, episode_depth

HARD = SimConfig(
    episode_seconds=1.0, physics=Physics(contact_timeconst=0.002), detection=Detection(touch_margin=0.0005)
)
# MuJoCo's default floor
SOFT = SimConfig(
    episode_seconds=1.0, physics=Physics(contact_timeconst=0.02), detection=Detection(touch_margin=0.0)
)

SOFT_FLOOR_WALKER = Path(__file__).resolve().parents[2] / "tests" / "data" / "soft-floor-walker"


def _drop(model_name: Literal["A", "B"], sim: SimConfig, height: float) -> float:
    """Deepest penetration of a foot when the robot, standing straight, falls from height."""
    return drop_depth(model_name, sim, height, seconds=0.2)


@pytest.mark.parametrize("model_name", ["A", "B"])
def test_a_landing_sinks_under_a_third_of_a_millimetre_into_the_hard_floor(
    model_name: Literal["A", "B"],
) -> None:
    # a 5 mm drop lands at 0.31 m/s, a brisk touchdown of these robots' feet
    assert _drop(model_name, HARD, 0.005) < 0.0003
    assert _drop(model_name, SOFT, 0.005) > 0.002  # MuJoCo's default floor: over 2 mm


@pytest.mark.parametrize("divisor", [2, 4])
def test_the_hard_floor_is_the_same_floor_at_a_finer_timestep(divisor: int) -> None:
    fine = replace(HARD, timestep=HARD.timestep / divisor)
    assert _drop("B", fine, 0.005) == pytest.approx(_drop("B", HARD, 0.005), abs=0.0001)


def test_the_shipped_walker_sinks_1_9_mm_into_the_soft_floor_seen_at_every_physics_step() -> None:
    # the measurement, from the robot's own episode: 1.9 mm at its first landing (the
    # walker that shipped then, kept in tests/data)
    robot = load_robot(SOFT_FLOOR_WALKER)
    depth = episode_depth(robot)
    assert depth["deepest_landing_m"] == pytest.approx(0.0019, abs=0.00005)
    assert depth["steps"] == 23
    assert depth["distance_m"] == pytest.approx(float(robot.rollout().distance[0]), abs=1e-6)
