from __future__ import annotations

import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from bipedevo import config
from bipedevo.cli import main
from bipedevo.evaluation.evaluators import LocalEvaluator
from bipedevo.evolution.two_phase import Evolution
from bipedevo.runner import resume, run
from bipedevo.store import RunStore, StoreError, deterministic_dump
from tests.helpers import generations_written, tiny


def _files(directory: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(directory.iterdir()) if p.is_file()}


def test_run_directory_holds_config_database_checkpoint_and_summary(tmp_path: Path) -> None:
    cfg = tiny()
    run(cfg, tmp_path / "r")
    names = {p.name for p in (tmp_path / "r").iterdir()}
    assert {"config.toml", "run.sqlite", "checkpoint.npz", "summary.json", "timing.json"} <= names
    assert config.loads((tmp_path / "r" / "config.toml").read_text()) == cfg
    db = sqlite3.connect(tmp_path / "r" / "run.sqlite")
    n = db.execute("SELECT COUNT(*) FROM generations").fetchone()[0]
    assert n == cfg.phase1.generations + cfg.phase2.generations
    cols = {r[1] for r in db.execute("PRAGMA table_info(individuals)")}
    assert {
        "run",
        "phase",
        "generation",
        "idx",
        "genome",
        "shank_length",
        "thigh_length",
        "distance",
        "efficiency",
        "movability",
        "status",
        "reason",
        "sim_time",
    } <= cols


def test_a_directory_holding_a_run_is_refused_without_force(tmp_path: Path, capsys) -> None:
    cfg = tiny()
    run(cfg, tmp_path / "r")
    before = _files(tmp_path / "r")
    with pytest.raises(StoreError, match="already holds a run"):
        run(cfg, tmp_path / "r")
    assert _files(tmp_path / "r") == before
    assert main(["run", "--preset", "quick", "--out", str(tmp_path / "r"), "--quiet"]) == 2
    assert "resume" in capsys.readouterr().err
    run(cfg, tmp_path / "r", force=True)


# redrawn: each phase-1 generation of the curriculum draws its episodes from its number, so a
# resumed run draws the same ones
CURRICULUM = {"plan": "curriculum-v1", "episodes": 1, "ranges": {"floor_step": 0.005, "push": 0.07}}


@pytest.mark.parametrize("robustness", [{}, CURRICULUM], ids=["paper", "redrawn"])
def test_resume_after_rows_newer_than_the_checkpoint_matches_an_uninterrupted_run(
    tmp_path: Path, robustness: dict
) -> None:
    cfg = tiny(robustness=robustness)
    run(cfg, tmp_path / "whole")
    # a run killed after writing generation k's rows but before its checkpoint
    store = RunStore(tmp_path / "cut")
    store.create(cfg)
    evo = Evolution(cfg, LocalEvaluator(cfg), store)
    state = evo.start()
    for _ in range(4):  # into phase 2
        state = evo.step(state)
    saved = (tmp_path / "cut" / "checkpoint.npz").read_bytes()
    evo.step(state)
    (tmp_path / "cut" / "checkpoint.npz").write_bytes(saved)
    store.close()
    summary = resume(tmp_path / "cut")
    assert summary == RunStore(tmp_path / "whole").read_summary()
    assert deterministic_dump(tmp_path / "cut") == deterministic_dump(tmp_path / "whole")


def test_a_corrupt_or_missing_checkpoint_is_a_clear_error_and_destroys_nothing(
    tmp_path: Path, capsys
) -> None:
    cfg = tiny()
    run(cfg, tmp_path / "r")
    path = tmp_path / "r" / "checkpoint.npz"
    path.write_bytes(path.read_bytes()[:200])  # truncated mid-write
    before = _files(tmp_path / "r")
    with pytest.raises(StoreError, match="corrupt"):
        resume(tmp_path / "r")
    assert _files(tmp_path / "r") == before
    assert main(["resume", str(tmp_path / "r"), "--quiet"]) == 2
    assert "corrupt" in capsys.readouterr().err
    path.unlink()
    with pytest.raises(StoreError, match="missing"):
        resume(tmp_path / "r")
    with pytest.raises(StoreError, match="there is no run directory"):
        resume(tmp_path / "nothing")


def test_a_checkpoint_with_flipped_bytes_fails_its_checksum(tmp_path: Path) -> None:
    run(tiny(), tmp_path / "r")
    store = RunStore(tmp_path / "r")
    arrays, meta = store.load_checkpoint()
    arrays["bits"][0, 0] ^= 1
    # rewrite the file with the old digest: what a disk error could do
    import io

    import numpy as np

    with np.load(tmp_path / "r" / "checkpoint.npz") as npz:
        digest = str(npz["sha256"])
    buf = io.BytesIO()
    np.savez(
        buf, meta=np.array(__import__("json").dumps(meta, sort_keys=True)), sha256=np.array(digest), **arrays
    )
    (tmp_path / "r" / "checkpoint.npz").write_bytes(buf.getvalue())
    with pytest.raises(StoreError, match="checksum"):
        store.load_checkpoint()


@pytest.mark.parametrize("kill_after", [2, 7])
def test_kill_a_real_run_and_resume_it_to_the_uninterrupted_result(tmp_path: Path, kill_after: int) -> None:
    overrides = [
        "--set",
        "phase1.population=24",
        "--set",
        "phase1.generations=6",
        "--set",
        "phase2.population=24",
        "--set",
        "phase2.generations=4",
        "--set",
        "sim.episode_seconds=2.0",
        "--set",
        'robustness.plan="nominal"',  # the machinery's test: the paper's one episode
        "--seed",
        "3",
    ]
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    assert main(["run", "--preset", "quick", "--out", str(whole), "--quiet", *overrides]) == 0
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "bipedevo",
            "run",
            "--preset",
            "quick",
            "--out",
            str(cut),
            "--quiet",
            *overrides,
        ],
        env=env,
    )
    deadline = time.monotonic() + 120
    while (
        generations_written(cut / "run.sqlite") < kill_after
        and proc.poll() is None
        and time.monotonic() < deadline
    ):
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (cut / "summary.json").exists(), "the run finished before it could be killed"
    assert main(["resume", str(cut), "--quiet"]) == 0
    assert deterministic_dump(cut) == deterministic_dump(whole)
    assert (cut / "summary.json").read_text() == (whole / "summary.json").read_text()
    shutil.rmtree(cut)


def test_keys_added_later_leave_older_run_ids_unchanged():
    """A version-1 config at a later key's neutral value hashes as the config of a bipedevo
    without the key; a version-2 config is named apart from its version-1 twin."""
    import hashlib
    import json

    from bipedevo import config as config_mod
    from bipedevo.config import versions
    from bipedevo.config.versions import V1_LATER_KEYS
    from bipedevo.store.directory import run_id

    neutral = {path[1]: value for path, value in V1_LATER_KEYS.items() if path[0] == "sim"}
    # a version-1 file had no plan: the preset's later one is taken off
    cfg = config_mod.load(
        preset="quick", overrides={"version": 1, "sim": neutral, "robustness": {"plan": "nominal"}}
    )
    content = versions.shaped_as(config_mod.to_dict(cfg), 1)  # as version 1 wrote it
    for key in ("version", "evaluator", "robustness"):  # robustness: came later, off
        content.pop(key)
    for *tables, key in V1_LATER_KEYS:
        table = content
        for name in tables:
            table = table.get(name, {})
        table.pop(key, None)  # as a config written before these keys existed
    assert "touch_threshold" not in content["controller"]["oscillator"]  # two tables deep too
    older = hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()[:12]
    assert run_id(cfg) == older
    moved = config_mod.load(
        preset="quick",
        overrides={"version": 1, "sim": {"planted_start": True}, "robustness": {"plan": "nominal"}},
    )
    assert run_id(moved) != older
    assert run_id(config_mod.load(preset="quick", overrides={"version": 2, "sim": neutral})) != older
    touch = {"controller": {"oscillator": {"touch_threshold": 0.05}}}
    threshold = config_mod.load(preset="quick-oscillator", overrides=touch)
    assert run_id(threshold) != run_id(config_mod.load(preset="quick-oscillator"))


def test_a_flipped_value_is_found_by_verify_and_by_every_reader_of_the_robots_it_shows(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import sqlite3

    from bipedevo.cli import main

    out = tmp_path / "r"
    summary = run(tiny(), out)
    assert main(["verify", str(out)]) == 0
    assert "every row matches the digest chain" in capsys.readouterr().out
    p = summary["preferred"]
    con = sqlite3.connect(out / "run.sqlite")
    with con:  # one bit of the preferred robot's distance, as a disk or an editor might flip it
        row = con.execute(
            "SELECT distance FROM individuals WHERE phase = ? AND generation = ? AND idx = ?",
            (p["phase"], p["generation"], p["idx"]),
        ).fetchone()
        con.execute(
            "UPDATE individuals SET distance = ? WHERE phase = ? AND generation = ? AND idx = ?",
            (float(np.nextafter(row[0], np.inf)), p["phase"], p["generation"], p["idx"]),
        )
    con.close()
    for command in (
        ["verify", str(out)],
        ["summary", str(out)],
        ["export", str(out), "--out", str(tmp_path / "e")],
    ):
        capsys.readouterr()
        assert main(command) == 2, command
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and ("was changed after" in err), err
    assert not (tmp_path / "e").exists()
