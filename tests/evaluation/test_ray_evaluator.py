"""The Ray evaluator, with Ray started locally on 2 CPUs."""

from __future__ import annotations

import sys
import threading
import time
from pathlib import Path

import pytest

from bipedevo import config
from bipedevo.cli import main
from bipedevo.runner import resume, run
from bipedevo.store import deterministic_dump
from tests.helpers import generations_written, tiny

pytestmark = pytest.mark.ray


@pytest.fixture(scope="module")
def ray_local():  # type: ignore[no-untyped-def]
    ray = pytest.importorskip("ray", reason="Ray is not installed (pip install -e '.[dev]' brings it)")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def _cfg(**extra):  # type: ignore[no-untyped-def]
    return tiny(sim={"episode_seconds": 1.5}, evaluator={"kind": "ray", "chunk_size": 5, **extra})


def _local(cfg):  # type: ignore[no-untyped-def]
    return config.load(preset="quick", overrides={**config.to_dict(cfg), "evaluator": {"kind": "local"}})


def test_ray_run_is_identical_to_a_local_run(ray_local, tmp_path: Path) -> None:
    cfg = _cfg()
    a = run(cfg, tmp_path / "ray")
    b = run(_local(cfg), tmp_path / "local")
    assert a == b
    assert deterministic_dump(tmp_path / "ray") == deterministic_dump(tmp_path / "local")
    assert (tmp_path / "ray" / "summary.json").read_text() == (
        tmp_path / "local" / "summary.json"
    ).read_text()


def test_ray_evaluates_under_perturbation_as_a_local_run_does(ray_local, tmp_path: Path) -> None:
    # each chunk draws the run's scenarios from the config text it is sent: the same everywhere
    cfg = tiny(
        sim={"episode_seconds": 1.0},
        evaluator={"kind": "ray", "chunk_size": 4},
        robustness={"episodes": 2},
    )
    a = run(cfg, tmp_path / "ray")
    b = run(_local(cfg), tmp_path / "local")
    assert a == b
    assert deterministic_dump(tmp_path / "ray") == deterministic_dump(tmp_path / "local")


class _Killer(threading.Thread):
    """Kills Ray workers running a chunk once `after` generations are done: the first it finds,
    or (repeat) every one it finds until stopped."""

    def __init__(self, db: Path, after: int = 2, repeat: bool = False) -> None:
        super().__init__(daemon=True)
        self.db, self.after, self.repeat = db, after, repeat
        self.killed = 0
        self.stop = False

    def run(self) -> None:
        import psutil

        while not self.stop and generations_written(self.db) < self.after:
            time.sleep(0.002)
        while not self.stop and (self.repeat or not self.killed):
            for proc in psutil.process_iter(["pid", "cmdline"]):
                cmd = " ".join(proc.info["cmdline"] or [])
                if "_chunk_task" in cmd:
                    try:
                        proc.kill()
                        self.killed += 1
                    except psutil.Error:
                        continue
                    break
            time.sleep(0.002)


def test_a_killed_worker_is_retried_and_changes_nothing(ray_local, tmp_path: Path) -> None:
    cfg = _cfg(max_retries=3)
    killer = _Killer(tmp_path / "ray" / "run.sqlite")
    killer.start()
    a = run(cfg, tmp_path / "ray")
    killer.stop = True
    killer.join()
    assert killer.killed == 1
    b = run(_local(cfg), tmp_path / "local")
    assert a == b
    assert deterministic_dump(tmp_path / "ray") == deterministic_dump(tmp_path / "local")


def test_a_chunk_that_keeps_failing_stops_the_run_resumably(ray_local, tmp_path: Path) -> None:
    from bipedevo.evaluation.ray_evaluator import EvaluationError

    cfg = _cfg(max_retries=0)
    # a process title can lag behind a finished task: keep killing until a chunk in flight dies
    killer = _Killer(tmp_path / "ray" / "run.sqlite", repeat=True)
    killer.start()
    with pytest.raises(EvaluationError, match="The run directory holds the last complete generation"):
        run(cfg, tmp_path / "ray")
    killer.stop = True
    killer.join()
    # the run directory holds the last complete generation: resume finishes the run
    resume(tmp_path / "ray")
    run(_local(cfg), tmp_path / "local")
    assert deterministic_dump(tmp_path / "ray") == deterministic_dump(tmp_path / "local")


def test_without_ray_the_error_says_how_to_install_it(monkeypatch, tmp_path: Path, capsys) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray now raises ImportError
    code = main(["run", "--preset", "quick", "--evaluator", "ray", "--out", str(tmp_path / "r"), "--quiet"])
    assert code == 2
    assert "pip install 'bipedevo[ray]'" in capsys.readouterr().err
