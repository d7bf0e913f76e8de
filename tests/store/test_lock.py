"""One writer per run directory, tested with real processes."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from bipedevo.cli import main
from bipedevo.store import RunLock, StoreError, deterministic_dump
from tests.helpers import generations_written

ARGS = [
    "--preset",
    "quick",
    "--quiet",
    "--seed",
    "5",
    "--set",
    "phase1.population=24",
    "--set",
    "phase1.generations=60",
    "--set",
    "phase2.generations=0",
    "--set",
    "sim.episode_seconds=2.0",
    "--set",
    'robustness.plan="nominal"',  # the machinery's test: the paper's one episode
]


def test_a_lock_is_exclusive_and_names_its_holder(tmp_path: Path) -> None:
    code = "import sys, time; from bipedevo.store import RunLock; RunLock(sys.argv[1]).acquire(); " + (
        "print('held', flush=True); time.sleep(60)"
    )
    holder = subprocess.Popen([sys.executable, "-c", code, str(tmp_path)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "held"
        with pytest.raises(StoreError, match=f"in use by process {holder.pid}"):
            RunLock(tmp_path).acquire()
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    with RunLock(tmp_path):  # the kernel released the dead holder's lock: no stale lock
        pass


def test_a_second_writer_is_refused_while_a_run_goes_on_and_the_run_is_unharmed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "r"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    log = open(tmp_path / "live.log", "w")  # noqa: SIM115 (closed below; read on failure)
    live = subprocess.Popen(
        [sys.executable, "-m", "bipedevo", "run", "--out", str(out), *ARGS], env=env, stderr=log
    )
    try:
        deadline = time.monotonic() + 120
        while generations_written(out / "run.sqlite") < 2 and live.poll() is None:
            assert time.monotonic() < deadline
            time.sleep(0.01)
        assert live.poll() is None, f"the run ended first: {(tmp_path / 'live.log').read_text()[-500:]}"
        for argv in (
            ["run", "--out", str(out), *ARGS],
            ["run", "--out", str(out), "--force", *ARGS],
            ["resume", str(out), "--quiet"],
        ):
            assert main(argv) == 2
            err = capsys.readouterr().err
            assert f"in use by process {live.pid}" in err, err
        live.send_signal(signal.SIGKILL)
        live.wait()
    finally:
        if live.poll() is None:
            live.kill()
        log.close()
    # the killed run resumes to exactly the run nobody disturbed
    assert main(["resume", str(out), "--quiet"]) == 0
    assert main(["run", "--out", str(tmp_path / "whole"), *ARGS]) == 0
    assert deterministic_dump(out) == deterministic_dump(tmp_path / "whole")
