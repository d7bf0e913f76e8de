"""The perturbation suite, on the walker measured outside the project (the soft-floor walker that
shipped until the presets selected on two timesteps) and on the shipped one."""

from __future__ import annotations

import json

import pytest

from bipedevo.assess.robustness import Perturbation, assess, run_perturbed, suite
from bipedevo.cli import main
from bipedevo.interop.robot import EXAMPLE_WALKER, load_robot
from tests.helpers import SOFT_FLOOR_WALKER


@pytest.fixture(scope="module")
def result():
    return assess(load_robot(SOFT_FLOOR_WALKER))


def _row(result, name):
    return next(r for r in result["perturbations"] if r["name"] == name)


def test_the_suite_is_complete_and_model_b_adds_the_upper_body():
    names_a, names_b = [p.name for p in suite("A")], [p.name for p in suite("B")]
    assert len(names_a) == 18 and len(names_b) == 20
    assert "upper body mass +10 %" in names_b and "upper body mass +10 %" not in names_a
    assert sum("push" in n for n in names_a) == 8


def test_the_walker_as_measured_independently(result):
    """The issue that asked for this suite measured the same walker outside the project: ¼ of the
    timestep ends it at 0.075 s (its foot sinks into the soft floor until the shank touches), a
    forward push of 0.02 N·s at 1 s keeps 24 % of the distance, a backward one 95 %."""
    assert result["nominal"]["steps"] == 23 and result["nominal"]["status"] == "time_limit"
    quarter = _row(result, "timestep 1/4")
    assert quarter["status"] == "fell" and quarter["end_time"] == pytest.approx(0.075, abs=0.006)
    assert _row(result, "timestep 1/2")["distance_kept"] > 0.99
    assert _row(result, "push forward 0.02 N·s at 1 s")["distance_kept"] == pytest.approx(0.24, abs=0.02)
    assert _row(result, "push backward 0.02 N·s at 1 s")["distance_kept"] == pytest.approx(0.95, abs=0.02)
    assert all(
        0.0 <= r["distance_kept"] <= 1.0 and 0.0 <= r["steps_kept"] <= 1.0 for r in result["perturbations"]
    )
    kept = sorted(r["distance_kept"] for r in result["perturbations"])
    assert result["score"] == pytest.approx((kept[8] + kept[9]) / 2) and result["worst"] == kept[0]


def test_the_shipped_walker_keeps_its_walk_at_a_half_and_a_quarter_of_the_timestep():
    # selected on two steps (robustness.plan = "timestep-v1"), where the soft-floor walker above
    # falls at a quarter: issue 59's target, every step kept
    shipped = assess(load_robot(EXAMPLE_WALKER))
    assert shipped["nominal"]["steps"] == 24 and shipped["nominal"]["status"] == "time_limit"
    for name in ("timestep 1/2", "timestep 1/4"):
        row = _row(shipped, name)
        assert row["status"] == "time_limit" and row["distance_kept"] >= 0.98 and row["steps_kept"] == 1.0


def test_no_perturbation_is_the_run_itself():
    robot = load_robot(EXAMPLE_WALKER)
    same = run_perturbed(robot, Perturbation("nothing"), seed=0)
    assert same.distance[0] == robot.rollout().distance[0]  # the NumPy loop: bit for bit


def test_noise_is_deterministic_by_seed():
    robot = load_robot(EXAMPLE_WALKER)
    noisy = Perturbation("noise", noise=True)
    a, b = run_perturbed(robot, noisy, seed=3), run_perturbed(robot, noisy, seed=3)
    c = run_perturbed(robot, noisy, seed=4)
    assert a.distance[0] == b.distance[0] and a.final_qpos.tolist() != c.final_qpos.tolist()


def test_the_command_prints_the_documented_json(capsys):
    assert main(["robustness", "example", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) >= {"perturbations", "score"}
    assert set(out["perturbations"][0]) >= {"name", "distance_kept", "steps_kept", "status"}


def test_a_finished_runs_summary_holds_its_preferred_robots_score(tmp_path):
    from bipedevo.interop.robot import from_run
    from bipedevo.runner import run
    from tests.helpers import tiny

    summary = run(tiny(), tmp_path / "run")
    saved = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert saved["robustness"] == summary["robustness"]
    pref = saved["preferred"]
    robot_id = f"{pref['phase']}:{pref['generation']}:{pref['idx']}"
    want = assess(from_run(tmp_path / "run", robot_id))
    assert saved["robustness"]["robot"] == robot_id
    assert saved["robustness"]["score"] == want["score"] and saved["robustness"]["worst"] == want["worst"]
    assert saved["robustness"]["nominal_distance"] == want["nominal"]["distance"]
    assert saved["robustness"]["nominal_steps"] == want["nominal"]["steps"]
    assert saved["robustness"]["foot_drag"] == want["nominal"]["foot_drag"]
    # without perturbed episodes the preferred robot's objectives are its nominal episode's
    assert saved["robustness"]["nominal_distance"] == pytest.approx(pref["distance"])
