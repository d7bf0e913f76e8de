"""A gait in numbers, on the shipped walker (24 alternating steps, 2.45 m in 5 s)."""

from __future__ import annotations

import json

import pytest

from bipedevo.assess.gait_metrics import DRAG_HEIGHT, characterize, foot_drag, of_robot
from bipedevo.cli import main
from bipedevo.interop.robot import EXAMPLE_WALKER, load_robot


def test_the_shipped_walkers_gait():
    gait = of_robot(load_robot(EXAMPLE_WALKER))
    assert gait["steps"] == 24 and gait["duration_s"] == 5.0
    assert gait["speed_m_s"] == pytest.approx(gait["distance_m"] / 5.0)
    assert gait["distance_m"] == pytest.approx(2.447, abs=1e-3)
    # 24 alternating touchdowns in 5 s: one every ~0.21 s (docs/results.md §1, quick seed 1)
    assert gait["step_period_s"] == pytest.approx(0.208, abs=0.01)
    assert gait["step_length_m"] == pytest.approx(0.097, abs=0.005)
    assert 0.45 < gait["duty_factor_left"] < 0.55 and 0.45 < gait["duty_factor_right"] < 0.55
    assert 0.0 <= gait["double_support"] < 0.05
    hip = gait["joint_ranges"]["hip"]
    assert hip["min_deg"] == pytest.approx(-21.6, abs=0.5) and hip["max_deg"] == pytest.approx(19.5, abs=0.5)
    assert 0.5 < gait["cost_of_transport"] < 1.0


def test_characterize_needs_a_trace():
    robot = load_robot(EXAMPLE_WALKER)
    with pytest.raises(ValueError, match="traced rollout"):
        characterize(robot.rollout(), robot.sim, [3, 4, 5])


def test_gait_command_prints_json(capsys):
    assert main(["gait", "example", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["steps"] == 24 and set(out["joint_ranges"]) == {"left_knee", "hip", "right_knee"}


def test_the_shipped_walkers_feet_drag_41_percent_of_their_way_and_none_when_lifted():
    robot = load_robot(EXAMPLE_WALKER)
    model, result = robot.model(), robot.rollout(trace=True)
    assert of_robot(robot)["foot_drag"] == pytest.approx(0.406, abs=0.005)
    assert foot_drag(model, result, robot.sim) == pytest.approx(0.406, abs=0.005)
    # the same motion with the whole robot twice the drag height higher: its feet never come so low
    assert result.trace is not None
    result.trace.qpos[..., 1] += 2 * DRAG_HEIGHT  # the root's height (slide z)
    assert foot_drag(model, result, robot.sim) == 0.0
    result.trace.qpos[..., 1] -= 12 * DRAG_HEIGHT  # and 5 cm down: every move a foot makes drags
    assert foot_drag(model, result, robot.sim) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="traced rollout"):
        foot_drag(model, robot.rollout(), robot.sim)
