from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest

from bipedevo.cli import main
from bipedevo.interop.export import export, replay
from bipedevo.runner import run
from bipedevo.store import RunStore, StoreError
from tests.helpers import tiny

COMPARED = (
    "status",
    "reason",
    "distance",
    "efficiency",
    "movability",
    "torque_integral",
    "abs_work",
    "cost_of_transport",
    "n_steps",
    "n_touchdowns",
    "sim_time",
)


@pytest.fixture(scope="module", params=["network", "oscillator"])
def finished(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp(request.param) / "r"
    if request.param == "network":
        cfg = tiny(sim={"episode_seconds": 2.0})
    else:
        cfg = tiny(
            body={"model": "B", "torque_limit": 2.0},
            controller={"kind": "oscillator"},
            sim={"episode_seconds": 2.0},
        )
    run(cfg, out)
    return out


def _check(folder: Path, expected: dict) -> None:
    got = replay(folder)
    for key in COMPARED:
        assert got[key] == expected[key], key  # bit for bit
    assert got["step_lengths"] == json.loads(expected["step_lengths"])


def test_export_then_replay_reproduces_the_preferred_solution(finished: Path, tmp_path: Path) -> None:
    folder = export(finished, tmp_path / "pref")
    summary = RunStore(finished).read_summary()
    row = RunStore(finished).query(
        "SELECT * FROM individuals WHERE phase = ? AND generation = ? AND idx = ?",
        (summary["preferred"]["phase"], summary["preferred"]["generation"], summary["preferred"]["idx"]),
    )[0]
    _check(folder, dict(row))


def test_export_then_replay_reproduces_a_random_individual(finished: Path, tmp_path: Path) -> None:
    store = RunStore(finished)
    rows = store.query("SELECT * FROM individuals ORDER BY phase, generation, idx")
    # the longest-lived of a random handful, so that the replay has something to reproduce
    picks = [rows[i] for i in np.random.default_rng(5).choice(len(rows), 8, replace=False)]
    row = max(picks, key=lambda r: r["sim_time"])
    folder = tmp_path / "one"
    assert (
        main(
            [
                "export",
                str(finished),
                "--individual",
                f"{row['phase']}:{row['generation']}:{row['idx']}",
                "--out",
                str(folder),
            ]
        )
        == 0
    )
    _check(folder, dict(row))


def test_the_exported_mjcf_compiles_unchanged(finished: Path, tmp_path: Path) -> None:
    folder = export(finished, tmp_path / "x")
    model = mujoco.MjModel.from_xml_path(str(folder / "robot.xml"))
    doc = json.loads((folder / "controller.json").read_text())
    assert model.nu == len(doc["joints"])
    assert [model.actuator(i).name for i in range(model.nu)] == doc["joints"]
    assert model.opt.timestep == doc["timestep"]
    assert doc["schema"] == "bipedevo.controller/1"
    assert doc["controller"]["kind"] in ("network", "oscillator")


def test_replay_json_cli(finished: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = export(finished, tmp_path / "c")
    capsys.readouterr()
    assert main(["replay", str(folder), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(COMPARED) <= set(out)


def test_bad_exports_are_clear_errors(finished: Path, tmp_path: Path) -> None:
    with pytest.raises(StoreError, match="PHASE:GENERATION:IDX"):
        export(finished, tmp_path / "e", individual="nope")
    with pytest.raises(StoreError, match="no individual"):
        export(finished, tmp_path / "e", individual="1:999:0")
    with pytest.raises(StoreError, match="cannot load"):
        replay(tmp_path / "missing")


def test_the_shipped_model_b_walker_replays_its_run_s_walk(capsys: pytest.CaptureFixture[str]) -> None:
    from bipedevo.cli import main

    # the quick-oscillator preset's seed-0 preferred robot (today's preset): 38 steps, 5.351 m
    assert main(["replay", "example-b", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["n_steps"] == 38 and out["status"] == "time_limit"
    assert out["distance"] == pytest.approx(5.3511260891, abs=1e-9)


def test_an_absurd_but_finite_value_in_controller_json_is_a_one_line_refusal(
    finished: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = export(finished, tmp_path / "x")
    doc = json.loads((folder / "controller.json").read_text())
    doc["initial_state"]["forward_speed"] = 1e300
    (folder / "controller.json").write_text(json.dumps(doc))
    for command in (["replay", str(folder)], ["gait", str(folder), "--json"], ["robustness", str(folder)]):
        capsys.readouterr()
        assert main(command) == 2
        err = capsys.readouterr().err
        assert "initial_state.forward_speed = 1e+300 is beyond any robot's" in err and "Traceback" not in err
    gym = pytest.importorskip("gymnasium")
    import bipedevo.gym  # noqa: F401  (registers bipedevo/Biped-v0)
    from bipedevo.interop.schema import ExportError

    with pytest.raises(ExportError, match="beyond any robot's"):  # no NaN observation to come
        gym.make("bipedevo/Biped-v0", robot=str(folder))


def test_a_robot_xml_that_is_not_its_controller_json_s_is_refused_or_named(
    finished: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = export(finished, tmp_path / "x")
    xml = (folder / "robot.xml").read_text()
    head, rest = xml.split("<actuator>", 1)
    actuators, tail = rest.split("</actuator>", 1)
    lines = [line for line in actuators.splitlines() if line.strip()]
    swapped = head + "<actuator>\n" + "\n".join([lines[-1], *lines[1:-1], lines[0]]) + "\n</actuator>" + tail
    removed = head + "<actuator>\n" + "\n".join(lines[1:]) + "\n</actuator>" + tail
    for broken in (swapped, removed):
        (folder / "robot.xml").write_text(broken)
        for command in (["replay", str(folder)], ["gait", str(folder)], ["robustness", str(folder)]):
            capsys.readouterr()
            assert main(command) == 2
            err = capsys.readouterr().err
            assert (
                "are not controller.json's joints" in err and "Traceback" not in err and err.count("\n") == 1
            )
    # the same robot.xml, another controller.json's figures: the replay says what differs
    (folder / "robot.xml").write_text(xml)
    doc = json.loads((folder / "controller.json").read_text())
    doc["expected"]["distance"] += 0.03
    (folder / "controller.json").write_text(json.dumps(doc))
    capsys.readouterr()
    assert main(["replay", str(folder)]) == 1
    assert "the replay is not the episode the export recorded (distance:" in capsys.readouterr().err


def test_a_robot_evolved_at_two_timesteps_replays_its_nominal_episode(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # the planar presets' plan: the run's rows hold the worse of the run's step and half of it,
    # the replay the run's step alone, and that is no difference to report
    out = tmp_path / "run"
    summary = run(tiny(sim={"episode_seconds": 2.0}, robustness={"plan": "timestep-v1"}), out)
    folder = export(out, tmp_path / "pref")
    pref = summary["preferred"]
    got = replay(folder)
    assert "differs_from_expected" not in got
    assert (got["status"], got["n_steps"], got["sim_time"]) == (
        pref["status"],
        pref["n_steps"],
        pref["sim_time"],
    )
    assert got["distance"] >= pref["distance"]  # the worst of the two is no more than either
    doc = json.loads((folder / "controller.json").read_text())
    assert doc["expected"]["distance"] == pref["distance"]  # the run's record, combined
    assert doc["expected"]["episode"]["distance"] == got["distance"]  # the robot's own episode
    assert doc["expected"]["episode"]["distance"] == summary["robustness"]["nominal_distance"]
    capsys.readouterr()
    assert main(["replay", str(folder)]) == 0
    assert "not the episode the export recorded" not in capsys.readouterr().err
    # its own episode's distance is checked: another one is reported
    doc["expected"]["episode"]["distance"] += 0.01
    (folder / "controller.json").write_text(json.dumps(doc))
    assert any(d.startswith("distance:") for d in replay(folder)["differs_from_expected"])
