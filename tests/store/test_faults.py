"""Fault injection: real run directories, damaged on purpose; every case is one line and no loss.

Each case damages a copy of one finished (or interrupted) run, calls the command a
user would, and checks three things: a non-zero exit, one line starting
`bipedevo: error:` and no traceback, and every file of the directory as it was.
"""

from __future__ import annotations

import json
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from bipedevo import config
from bipedevo.cli import main
from bipedevo.evolution.two_phase import GenerationReport
from bipedevo.interop.export import export
from bipedevo.progress import Progress
from bipedevo.runner import resume, run
from bipedevo.store import RunStore, StoreError, engine_versions
from tests.helpers import tiny

COMMANDS = ("resume", "report", "export", "summary")


def _files(directory: Path) -> dict[str, bytes]:
    """Every file of a run directory but its lock (which holds the last writer's pid)."""
    return {p.name: p.read_bytes() for p in sorted(directory.iterdir()) if p.is_file() and p.name != ".lock"}


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("faults") / "finished"
    run(tiny(), out)
    return out


@pytest.fixture
def copy(finished: Path, tmp_path: Path) -> Path:
    target = tmp_path / "run"
    shutil.copytree(finished, target)
    return target


def _command(name: str, run_dir: Path, tmp: Path) -> list[str]:
    return {
        "resume": ["resume", str(run_dir), "--quiet"],
        "report": ["report", str(run_dir), "--no-gif", "--out", str(tmp / "report")],
        "export": ["export", str(run_dir), "--out", str(tmp / "export")],
        "summary": ["summary", str(run_dir), "--json"],
    }[name]


def _refused(capsys: pytest.CaptureFixture[str], argv: list[str], *words: str) -> str:
    assert main(argv) != 0
    err = capsys.readouterr().err.strip()
    assert err.startswith("bipedevo: error:"), err
    assert "\n" not in err and "Traceback" not in err
    for word in words:
        assert word in err, err
    return err


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("damage", ["truncate", "flip-header", "zero-bytes"])
def test_a_damaged_database_is_one_line_for_every_command(
    copy: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], command: str, damage: str
) -> None:
    db = copy / "run.sqlite"
    data = bytearray(db.read_bytes())
    if damage == "truncate":
        data = data[: len(data) // 3]
    elif damage == "flip-header":
        data[:16] = b"\xff" * 16
    else:
        data = bytearray()
    db.write_bytes(bytes(data))
    before = _files(copy)
    _refused(capsys, _command(command, copy, tmp_path), "run.sqlite")
    assert _files(copy) == before  # no schema written into an empty file, no row deleted


def test_a_deleted_database_under_a_checkpoint_is_refused_not_recreated(
    copy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (copy / "run.sqlite").unlink()
    before = _files(copy)
    _refused(capsys, ["resume", str(copy), "--quiet"], "missing", "history")
    assert _files(copy) == before
    assert not (copy / "run.sqlite").exists()


@pytest.mark.parametrize("command", ["summary", "export"])
def test_a_truncated_summary_is_one_line(
    copy: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], command: str
) -> None:
    path = copy / "summary.json"
    path.write_text(path.read_text()[:40])
    before = _files(copy)
    _refused(capsys, _command(command, copy, tmp_path), "summary.json", "resume")
    assert _files(copy) == before


@pytest.mark.parametrize(("key", "value"), [("seed", 8), ("phase1.mutation_rate", 0.02)])
def test_an_edited_config_is_refused_on_resume_naming_the_key(
    copy: Path, capsys: pytest.CaptureFixture[str], key: str, value: object
) -> None:
    path = copy / "config.toml"
    edited = config.load(path, overrides=config.parse_override(f"{key}={value}"))
    path.write_text(config.dumps(edited))
    before = _files(copy)
    _refused(capsys, ["resume", str(copy), "--quiet"], "edited", key)
    assert _files(copy) == before


def test_a_changed_row_is_caught_by_the_history_digest(
    copy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    db = sqlite3.connect(copy / "run.sqlite")
    with db:  # a bit flip in a data page, as far as SQLite's own checks can tell: valid, but wrong
        db.execute("UPDATE individuals SET distance = distance + 1e-9 WHERE phase = 1 AND idx = 3")
    db.close()
    before = _files(copy)
    _refused(capsys, ["resume", str(copy), "--quiet"], "changed")
    assert _files(copy) == before


def test_resuming_a_finished_run_changes_nothing(copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    before = _files(copy)
    assert main(["resume", str(copy), "--quiet"]) == 0
    assert _files(copy) == before  # timing.json too: no 0.01 s, 10^6 evaluations/s


def test_resuming_a_finished_run_writes_back_a_deleted_summary(copy: Path) -> None:
    original = (copy / "summary.json").read_text()
    (copy / "summary.json").unlink()
    assert main(["resume", str(copy), "--quiet"]) == 0
    assert (copy / "summary.json").read_text() == original
    export(copy, copy.parent / "exported")  # a finished run again, as far as export can tell


def test_timing_adds_up_every_session(copy: Path) -> None:
    timing = json.loads((copy / "timing.json").read_text())
    db = sqlite3.connect(copy / "run.sqlite")
    seconds = db.execute("SELECT SUM(wall_seconds) FROM generations").fetchone()[0]
    evaluations = db.execute("SELECT MAX(evaluations) FROM generations").fetchone()[0]
    assert timing["wall_seconds"] == pytest.approx(seconds)
    assert timing["evaluations"] == evaluations
    assert timing["evaluations_per_second"] == pytest.approx(evaluations / seconds)
    assert timing["episode_loop"] == "compiled"  # the presets' loop, and it ran


class _KilledAfter(Progress):
    """A session killed (here: interrupted) after its first `generations` generations."""

    def __init__(self, generations: int):
        super().__init__("quiet")
        self.left = generations

    def __call__(self, r: GenerationReport) -> None:
        self.left -= 1
        if self.left < 0:
            raise KeyboardInterrupt


def test_a_killed_session_is_counted(tmp_path: Path) -> None:
    out = tmp_path / "killed"
    with pytest.raises(KeyboardInterrupt):
        run(tiny(), out, progress=_KilledAfter(2))
    assert json.loads((out / "timing.json").read_text())["sessions"] == 1
    with pytest.raises(KeyboardInterrupt):
        resume(out, progress=_KilledAfter(1))
    resume(out)
    timing = json.loads((out / "timing.json").read_text())
    assert timing["sessions"] == 3  # the two killed ones and the one that finished
    seconds = sqlite3.connect(out / "run.sqlite").execute("SELECT SUM(wall_seconds) FROM generations")
    assert timing["wall_seconds"] == pytest.approx(seconds.fetchone()[0])


def test_the_loop_in_use_names_a_fallback(monkeypatch: pytest.MonkeyPatch) -> None:
    from bipedevo import engine
    from bipedevo.runner import loop_in_use

    cfg = tiny()
    assert loop_in_use(cfg) == "compiled"
    monkeypatch.setattr(engine, "compiled_loop_problem", lambda controller: "numba is broken here")
    assert loop_in_use(cfg) == "python (numba is broken here)"
    assert loop_in_use(config.load(preset="quick", overrides={"sim": {"loop": "python"}})) == "python"


def test_a_path_that_does_not_exist_is_named(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _refused(capsys, ["resume", str(tmp_path / "nowhere")], "no run directory")
    assert not (tmp_path / "nowhere").exists()


def test_readers_never_write_into_a_run_directory(copy: Path, tmp_path: Path) -> None:
    before = _files(copy)
    for command in ("report", "export", "summary"):
        assert main(_command(command, copy, tmp_path)) == 0
    assert _files(copy) == before
    assert not (copy / ".lock").exists() or (copy / ".lock").read_text().strip().isdigit()


def test_sqlite_write_failures_say_what_the_user_can_do(tmp_path: Path) -> None:
    store = RunStore(tmp_path)
    readonly = store.database_error(sqlite3.OperationalError("attempt to write a readonly database"))
    full = store.database_error(sqlite3.OperationalError("database or disk is full"))
    assert "read-only" in str(readonly)
    assert "disk is full" in str(full)
    assert isinstance(readonly, StoreError)
    # before the first checkpoint there is nothing to resume: the hint says to start again
    assert "run it again with --force" in str(full) and "resume" not in str(full)
    (tmp_path / RunStore.CHECKPOINT).write_bytes(b"")
    assert f"`bipedevo resume {tmp_path}`" in str(
        store.database_error(sqlite3.OperationalError("disk is full"))
    )


def test_a_closed_pipe_is_one_line(finished: Path) -> None:
    proc = subprocess.run(
        f"{sys.executable} -m bipedevo summary {finished} --json | head -c 10",
        shell=True,
        capture_output=True,
        text=True,
        check=False,
    )
    assert len(proc.stdout) == 10
    assert "Traceback" not in proc.stderr
    assert proc.stderr.strip() in ("", "bipedevo: error: output pipe closed before the output was complete")


@pytest.fixture(scope="module")
def exported(finished: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return export(finished, tmp_path_factory.mktemp("exported") / "robot")


@pytest.mark.parametrize(
    ("edit", "named"),
    [
        (lambda d: d["controller"].pop("w_out"), "controller.w_out is missing"),
        (lambda d: d["controller"]["w_hidden"].pop(), "controller.w_hidden must be a list"),
        (lambda d: d["controller"]["w_out"][0].__setitem__(0, "x"), "must be a finite number"),
        (lambda d: d["controller"].__setitem__("kind", "transformer"), "transformer"),
        (lambda d: d.pop("initial_state"), "initial_state"),
        (lambda d: d["body"].__setitem__("wings", 2), "body.wings"),
    ],
)
def test_a_hand_edited_controller_json_is_refused_naming_the_key(
    exported: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], edit, named: str
) -> None:
    folder = tmp_path / "robot"
    shutil.copytree(exported, folder)
    doc = json.loads((folder / "controller.json").read_text())
    edit(doc)
    (folder / "controller.json").write_text(json.dumps(doc))
    _refused(capsys, ["replay", str(folder)], named)


def _interrupted(tmp_path: Path) -> Path:
    """A run stopped after two generations, as a kill leaves it."""
    from bipedevo.evaluation.evaluators import LocalEvaluator
    from bipedevo.evolution.two_phase import Evolution

    cfg, out = tiny(), tmp_path / "cut"
    store = RunStore(out)
    store.create(cfg)
    evo = Evolution(cfg, LocalEvaluator(cfg), store)
    evo.step(evo.start())
    store.close()
    return out


def test_a_run_started_on_another_mujoco_is_refused_on_resume(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = _interrupted(tmp_path)
    stored = RunStore(out).stored_engine()
    assert stored is not None and stored["mujoco"] == engine_versions()["mujoco"]
    db = sqlite3.connect(out / "run.sqlite")
    with db:
        db.execute(
            "UPDATE meta SET value = ? WHERE key = 'engine'", [json.dumps({**stored, "mujoco": "3.9.9"})]
        )
    db.close()
    before = _files(out)
    _refused(
        capsys, ["resume", str(out), "--quiet"], "MuJoCo 3.9.9", engine_versions()["mujoco"], "pip install"
    )
    assert _files(out) == before


def test_a_run_made_before_the_engine_was_recorded_still_resumes(tmp_path: Path) -> None:
    out = _interrupted(tmp_path)
    db = sqlite3.connect(out / "run.sqlite")
    with db:
        db.execute("DELETE FROM meta WHERE key = 'engine'")
    db.close()
    assert RunStore(out).stored_engine() is None
    summary = resume(out)
    assert summary["preferred"] is not None
    assert json.loads((out / "timing.json").read_text())["engine"] == engine_versions()
