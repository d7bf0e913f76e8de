from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import pytest

from bipedevo import config
from bipedevo.cli import _print_outcome, main
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.evaluation.ray_evaluator import EvaluationError


def test_info_json_lists_every_field_and_the_total(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info", "--preset", "paper-nn", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["total_bits"] == sum(f["bits"] * f["count"] for f in out["fields"])
    assert out["total_bits"] == Blueprint(config.load(preset="paper-nn")).layout.total_bits
    assert {"name", "bits", "low", "high"} <= set(out["fields"][0])
    names = [f["name"] for f in out["fields"]]
    assert names[0] == "shank_length" and "w_hidden" in names and "init_angle_hip" in names


def test_info_oscillator_is_near_300_bits(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info", "--preset", "paper-oscillator", "--json"]) == 0
    # "about 300 bits" (paper Sec. V); the servo, posture and placement genes of the presets'
    # oscillator bring it to 387, within the 400 that the model-B issue allows
    assert 250 <= json.loads(capsys.readouterr().out)["total_bits"] <= 400


def test_config_errors_name_the_key_and_the_allowed_values(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["info", "--preset", "quick", "--set", "phase1.mutaton_rate=0.1"]) == 2
    err = capsys.readouterr().err
    assert "phase1.mutaton_rate" in err and "mutation_rate" in err
    assert main(["info", "--preset", "quick", "--set", "phase1.crossover_rate=1.5"]) == 2
    err = capsys.readouterr().err
    assert "phase1.crossover_rate = 1.5" in err and "[0.0, 1.0]" in err


def test_oscillator_on_model_a_is_refused_clearly(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info", "--preset", "quick", "--set", "controller.kind=oscillator"]) == 2
    assert "model B" in capsys.readouterr().err


def test_the_outcome_says_how_each_robot_s_episode_ended(capsys: pytest.CaptureFixture[str]) -> None:
    member = {"distance": 0.07, "n_steps": 2, "shank_length": 0.105, "efficiency": 9.93, "movability": 0.17}
    summary = {
        "phase1_best": {**member, "status": "fell", "sim_time": 0.7},
        "preferred": {**member, "status": "time_limit", "sim_time": 5.0},
        "front": [member],
    }
    _print_outcome(Path("r"), summary, quiet=False)
    out = capsys.readouterr().out.splitlines()
    assert out[1].endswith("(fell at 0.70 s)")
    assert out[2].endswith("(ran the whole 5.00 s)")
    assert out[3].startswith("final front: 1 distinct robots")


def test_the_outcome_names_a_validated_choice_and_the_paper_s(capsys: pytest.CaptureFixture[str]) -> None:
    member = {"distance": 0.9, "n_steps": 8, "shank_length": 0.105, "efficiency": 9.0, "movability": 0.3}
    pref = {**member, "phase": 2, "generation": 3, "idx": 4, "status": "time_limit", "sim_time": 5.0}
    summary = {
        "preferred": pref,
        "front": [member, pref],
        "validation": {
            "episodes": {"nominal": 1, "evolved_on": 6, "fresh": 24},
            "movability_choice": "2:1:0",
            "members": [
                {"robot": "2:1:0", "walked": 0, "mean_distance": 0.4},
                {"robot": "2:3:4", "walked": 9, "mean_distance": 0.8},
            ],
        },
    }
    _print_outcome(Path("r"), summary, quiet=False)
    line = capsys.readouterr().out.splitlines()[2]
    assert "robot 2:3:4, walks 9 of 31 episodes" in line and "chooses 2:1:0" in line


def _raising(exc: BaseException):  # a sub-command that fails as the library would
    def command(args: object) -> int:
        raise exc

    return command


@pytest.mark.parametrize(
    ("exc", "words"),
    [
        (
            EvaluationError("chunk 3 failed after 3 retries"),
            "retries",
        ),
        (OSError(28, "No space left on device", "runs/x/run.sqlite"), "No space left"),
        (sqlite3.OperationalError("database is locked"), "locked"),
    ],
)
def test_errors_a_user_can_cause_are_one_line_and_debug_shows_the_traceback(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], exc: BaseException, words: str
) -> None:
    import bipedevo.cli as cli

    monkeypatch.setattr(cli, "cmd_summary", _raising(exc))
    assert main(["summary", "runs/x"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("bipedevo: error:") and words in err and err.count("\n") == 1
    with pytest.raises(type(exc)):
        main(["--debug", "summary", "runs/x"])


def test_an_interrupted_run_names_its_directory_in_the_hint(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    import bipedevo.runner as runner

    def interrupted(*args: object, **kwargs: object) -> dict[str, object]:
        raise KeyboardInterrupt

    monkeypatch.setattr(runner, "run", interrupted)
    assert main(["run", "--preset", "quick", "--out", str(tmp_path / "r"), "--quiet"]) == 130
    assert f"bipedevo resume {tmp_path / 'r'}" in capsys.readouterr().err


def test_bench_set_keys_are_for_the_loop_bench_only(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "--set", "sim.timestep=0.0005"]) == 2
    assert "--loop only" in capsys.readouterr().err
    assert main(["bench", "--loop", "--set", "sim.timestepp=0.0005"]) == 2
    assert "sim.timestepp" in capsys.readouterr().err


def test_version_and_every_run_name_the_code_that_made_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import bipedevo
    from bipedevo import provenance
    from tests.helpers import tiny

    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.startswith(f"bipedevo {bipedevo.__version__}")
    assert bipedevo.__version__ == "1.0.0"
    out = tmp_path / "r"
    bipedevo.run(tiny(), out)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["code"] == provenance.identity() and summary["code"]["version"] == "1.0.0"
    con = sqlite3.connect(out / "run.sqlite")
    stored = con.execute("SELECT value FROM meta WHERE key = 'code'").fetchone()[0]
    assert json.loads(stored) == summary["code"]
    con.close()
    assert main(["summary", str(out), "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["config_version"] == bipedevo.config.VERSION and shown["code"]["started"] == summary["code"]


def test_every_robot_command_takes_robot_and_an_unfinished_run_names_that_flag(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from bipedevo.evaluation.evaluators import LocalEvaluator
    from bipedevo.evolution.two_phase import Evolution
    from bipedevo.store import RunStore
    from tests.helpers import tiny

    cfg = tiny()
    store = RunStore(tmp_path / "r")
    store.create(cfg)
    evaluator = LocalEvaluator(cfg, 1)
    Evolution(cfg, evaluator, store).start()
    evaluator.close()
    store.close()
    for command in ("gait", "robustness"):
        assert main([command, str(tmp_path / "r")]) == 2
        assert "--robot PHASE:GENERATION:IDX" in capsys.readouterr().err
    assert main(["export", str(tmp_path / "r"), "--robot", "1:0:0", "--out", str(tmp_path / "e")]) == 0
    assert (tmp_path / "e" / "controller.json").exists()


def test_json_output_is_valid_json_with_null_where_a_figure_is_undefined(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from bipedevo.runner import run
    from bipedevo.store import RunStore
    from tests.helpers import tiny

    run(tiny(), tmp_path / "r")
    rows = RunStore(tmp_path / "r", readonly=True).query(
        "SELECT phase, generation, idx FROM individuals WHERE n_steps = 1 LIMIT 1"
    )
    assert rows, "the tiny run has a one-step robot"
    robot = "{phase}:{generation}:{idx}".format(**rows[0])
    capsys.readouterr()
    assert main(["gait", str(tmp_path / "r"), "--robot", robot, "--json"]) == 0

    def refuse(constant: str) -> None:
        raise AssertionError(f"{constant} in JSON output")

    gait = json.loads(capsys.readouterr().out, parse_constant=refuse)
    assert gait["steps"] == 1 and gait["step_period_s"] is None


def test_hints_name_the_real_directory_and_only_where_a_run_was_written(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    import bipedevo.cli as cli
    import bipedevo.runner as runner

    def interrupted(*args: object, **kwargs: object) -> int:
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "cmd_report", interrupted)
    assert main(["report", str(tmp_path / "r")]) == 130
    assert capsys.readouterr().err == "bipedevo: interrupted\n"  # a report writes no run: no resume

    def lost(*args: object, **kwargs: object) -> dict[str, object]:
        raise EvaluationError(
            "chunk 1 of 2 (50 robots) failed after 3 retries: lost. The run directory holds it"
        )

    monkeypatch.setattr(runner, "run", lost)
    out = tmp_path / "ray-run"
    assert main(["run", "--preset", "quick", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert f"`bipedevo resume {out}` continues it" in err and "DIR" not in err
