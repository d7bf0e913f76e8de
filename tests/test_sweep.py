"""Seed sweeps: every seed bit-identical to its own run, the seeds in one batch, resumable."""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path

import pytest

from bipedevo.cli import main
from bipedevo.config import ConfigError
from bipedevo.runner import run
from bipedevo.store import deterministic_dump
from bipedevo.sweep import parse_seeds, resume_sweep, seed_dir, sweep
from tests.helpers import tiny


def test_seeds_parse_as_ranges_and_lists() -> None:
    assert parse_seeds("0-4") == [0, 1, 2, 3, 4]
    assert parse_seeds("7,2,2,3-4") == [2, 3, 4, 7]
    with pytest.raises(ConfigError, match="--seeds"):
        parse_seeds("a-b")


@pytest.fixture(scope="module")
def swept(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("sweep") / "s"
    return out, sweep(tiny(), [3, 4, 5], out)


def test_every_seed_of_a_sweep_is_its_own_run_bit_for_bit(swept, tmp_path: Path) -> None:
    out, _result = swept
    for seed in (3, 5):
        alone = tmp_path / f"alone-{seed}"
        run(dataclasses.replace(tiny(), seed=seed), alone)
        assert deterministic_dump(seed_dir(out, seed)) == deterministic_dump(alone)
        assert (seed_dir(out, seed) / "summary.json").read_text() == (alone / "summary.json").read_text()


def test_the_seeds_share_each_batch(swept) -> None:
    _out, result = swept
    cfg = tiny()
    generations = cfg.phase1.generations + cfg.phase2.generations
    assert result["lockstep"]["batches"] == generations  # not 3 x generations: one batch a generation
    assert [r["seed"] for r in result["table"]] == [3, 4, 5]


def test_sweep_json_and_summary_give_the_table_and_the_aggregate(
    swept, capsys: pytest.CaptureFixture[str]
) -> None:
    out, result = swept
    doc = json.loads((out / "sweep.json").read_text())
    assert doc["seeds"] == [3, 4, 5] and doc["table"] == result["table"]
    distances = sorted(r["distance"] for r in result["table"])
    assert result["aggregate"]["distance"]["median"] == distances[1]
    assert main(["summary", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["table"] == result["table"]


def test_a_sweep_resumes_as_a_whole(swept, tmp_path: Path) -> None:
    out, result = swept
    # a finished sweep resumes as a no-op; an interrupted seed continues where it stopped
    assert resume_sweep(out)["table"] == result["table"]
    cut = tmp_path / "cut"
    sweep(tiny(), [3, 4], cut)
    (seed_dir(cut, 4) / "summary.json").unlink()
    assert main(["resume", str(cut), "--quiet"]) == 0
    assert deterministic_dump(seed_dir(cut, 4)) == deterministic_dump(seed_dir(out, 4))


def test_a_killed_sweep_resumes_to_the_runs_nobody_disturbed(tmp_path: Path) -> None:
    import os
    import signal
    import subprocess
    import sys
    import time

    from tests.helpers import generations_written

    sets = [
        "phase1.population=16",
        "phase1.generations=30",
        "phase2.generations=0",
        "sim.episode_seconds=1.0",
        'robustness.plan="nominal"',  # the machinery's test: the paper's one episode
    ]
    args = ["--preset", "quick", *(a for s in sets for a in ("--set", s))]
    out = tmp_path / "s"
    proc = subprocess.Popen(
        [sys.executable, "-m", "bipedevo", "sweep", *args, "--seeds", "1-2", "--out", str(out), "--quiet"],
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    deadline = time.monotonic() + 120
    while generations_written(seed_dir(out, 2) / "run.sqlite") < 3 and proc.poll() is None:
        assert time.monotonic() < deadline
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert main(["resume", str(out), "--quiet"]) == 0
    for seed in (1, 2):
        alone = tmp_path / f"alone-{seed}"
        assert main(["run", *args, "--seed", str(seed), "--out", str(alone), "--quiet"]) == 0
        assert deterministic_dump(seed_dir(out, seed)) == deterministic_dump(alone)


def test_the_report_of_a_sweep_shows_the_seeds_side_by_side(swept, tmp_path: Path) -> None:
    out, result = swept
    assert main(["report", str(out), "--out", str(tmp_path / "rep")]) == 0
    page = (tmp_path / "rep" / "index.html").read_text()
    for seed in result["seeds"]:
        assert (tmp_path / "rep" / f"seed-{seed}" / "report.html").exists()
        assert f"seed {seed}" in page
    assert page.count("<img") >= 2 * len(result["seeds"]) + 2  # gait and joints of every seed at least
    # the seeds across: their fronts on one plot, their distance and efficiency side by side
    assert "The seeds' fronts" in page and "Distance and efficiency per seed" in page
    assert (tmp_path / "rep" / "fronts.png").stat().st_size > 5_000
    for seed in result["seeds"]:
        assert f'href="seed-{seed}/report.html"' in page  # each seed linked to its own report
        assert f'<a href="seed-{seed}/gait.png"><img' in page  # each figure to its full-size file
    # whether each seed walks, as its own report's card says
    said = {
        seed: "The preferred robot walks" in (tmp_path / "rep" / f"seed-{seed}" / "report.html").read_text()
        for seed in result["seeds"]
    }
    cells = re.findall(r"<tr><td class=\"n\">(\d+)</td>(?:<td[^>]*>[^<]*</td>){7}<td>(yes|no)</td>", page)
    assert {int(seed): walks == "yes" for seed, walks in cells} == said
    assert f"walks (each seed's report's rule): {sum(said.values())} of {len(said)}" in page


def test_a_robust_sweep_is_each_seeds_own_run_bit_for_bit_in_a_batch_a_seed(tmp_path: Path) -> None:
    cfg = tiny(
        robustness={"plan": "curriculum-v1", "episodes": 1, "ranges": {"floor_step": 0.005, "push": 0.07}}
    )
    result = sweep(cfg, [3, 4], tmp_path / "s")
    alone = tmp_path / "alone-4"
    run(dataclasses.replace(cfg, seed=4), alone)
    assert deterministic_dump(seed_dir(tmp_path / "s", 4)) == deterministic_dump(alone)
    # each seed perturbs its episodes its own way: every generation one batch a seed
    generations = cfg.phase1.generations + cfg.phase2.generations
    assert result["lockstep"]["batches"] == 2 * generations
    # the table's episode distance is each robot's own episode, its distance the combined objective
    for row in result["table"]:
        summary = json.loads((seed_dir(tmp_path / "s", row["seed"]) / "summary.json").read_text())
        assert row["episode_distance"] == summary["robustness"]["nominal_distance"]
        assert row["distance"] == summary["preferred"]["distance"]
    assert any(r["episode_distance"] != r["distance"] for r in result["table"])


def test_ctrl_c_ends_a_sweep_with_130_and_no_crash_and_it_resumes(tmp_path: Path) -> None:
    # the NumPy loop: before, 16 of 16 such interruptions ended in a segfault after the message
    import os
    import signal
    import subprocess
    import sys
    import time

    from tests.helpers import generations_written

    sets = [
        "phase1.population=16",
        # far more than the interruption lets it run: a loaded machine must not see it end first
        "phase1.generations=100",
        "phase2.generations=0",
        "sim.episode_seconds=1.0",
        'robustness.plan="nominal"',  # the machinery's test: the paper's one episode
    ]
    args = ["--preset", "quick", *(a for s in sets for a in ("--set", s)), "--set", 'sim.loop="python"']
    for trial in range(2):
        out = tmp_path / f"s{trial}"
        proc = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "bipedevo",
                "sweep",
                *args,
                "--seeds",
                "1-3",
                "--out",
                str(out),
                "--quiet",
            ],
            env={**os.environ, "PYTHONUNBUFFERED": "1"},
            stderr=subprocess.PIPE,
            text=True,
        )
        deadline = time.monotonic() + 120
        while generations_written(seed_dir(out, 3) / "run.sqlite") < 2 + trial and proc.poll() is None:
            assert time.monotonic() < deadline
            time.sleep(0.01)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
        assert proc.returncode == 130, err
        assert f"interrupted; `bipedevo resume {out}` continues" in err
        assert main(["resume", str(out), "--quiet"]) == 0


def test_a_second_sweep_is_refused_before_it_writes_and_a_run_inside_a_sweep_too(tmp_path: Path) -> None:
    from bipedevo.store import RunLock, StoreError

    out = tmp_path / "s"
    sweep(tiny(), [1], out)
    before = (out / "sweep.json").read_bytes()
    with RunLock(out):  # a sweep running in it
        for seeds in ([1], [5, 6]):
            with pytest.raises(StoreError, match="in use by process"):
                sweep(tiny(phase1={"mutation_rate": 0.5}), seeds, out, force=True)
            with pytest.raises(StoreError, match="in use by process"):
                resume_sweep(out)
    assert (out / "sweep.json").read_bytes() == before
    assert not seed_dir(out, 5).exists()
    with pytest.raises(StoreError, match=r"holds a sweep \(sweep.json\): a run needs a directory of its own"):
        run(tiny(), out, force=True)
    assert (out / "sweep.json").read_bytes() == before


def test_a_run_too_big_for_the_machine_is_refused_before_anything_is_written(tmp_path: Path) -> None:
    from bipedevo.runner import check_size

    big = tiny(phase1={"population": 100000}, controller={"network": {"hidden": 256, "weight_bits": 32}})
    with pytest.raises(ConfigError, match=r"100000 robots x \d+ bits a chromosome need about .* GiB"):
        check_size(big, total=24 * 2**30)
    check_size(tiny(), total=24 * 2**30)  # the presets' sizes pass on a laptop
    with pytest.raises(ConfigError, match=r"50 runs of 2000 robots .*lower phase1.population"):
        check_size(tiny(phase1={"population": 2000}), runs=50, total=2**26)  # 50 seeds side by side
    with pytest.raises(ConfigError, match="a sweep of 3001 seeds is more than 1024"):
        sweep(tiny(), list(range(3001)), tmp_path / "s")
    assert not (tmp_path / "s").exists()


def test_a_sweep_shows_each_seed_s_generation_best_and_eta_and_the_sweep_s() -> None:
    import io

    from rich.console import Console

    from bipedevo.evolution.two_phase import GenerationReport
    from bipedevo.progress import SweepBoard

    def report(phase: int, generation: int, remaining: int, best: float) -> GenerationReport:
        stats = {"best_distance": best, "best_movability": best}
        return GenerationReport(phase, generation, 10, stats, 100, 2.0, 10.0, remaining, {"new": 50})

    plain = io.StringIO()
    board = SweepBoard([3, 4], "plain", every=5, stream=plain)
    with board:
        board.update(3, report(1, 0, 9, 0.5))
        board.update(4, report(1, 0, 9, 0.25))
        board.update(3, report(1, 1, 8, 0.6))  # not a line: every 5
        board.update(3, report(2, 9, 0, 1.5))
    lines = plain.getvalue().splitlines()
    assert lines[0] == "seed 3: phase 1 generation 1/10, best distance 0.500, 25 eval/s, eta 0:00:18"
    assert (
        lines[-1].startswith("seed 3: phase 2 generation 10/10, best f_movability 1.500") and len(lines) == 3
    )
    text = io.StringIO()
    Console(file=text, width=120).print(board.table())
    shown = text.getvalue()
    assert "done" in shown and "1 of 2 seeds finished; the sweep's eta 0:00:18" in shown
    assert "distance 0.250" in shown


def test_a_sweep_s_summary_sets_the_seeds_against_the_paper_s_claims(swept, capsys) -> None:  # type: ignore[no-untyped-def]
    from bipedevo.assess.summary_table import sweep_claims
    from bipedevo.sweep import summarize_sweep

    out, _ = swept
    result = summarize_sweep(out)
    rows = {claim: seeds for claim, _, seeds in sweep_claims(result)}
    n = len(result["seeds"])
    assert rows["phase 2's preferred robot walks"] == f"{result['aggregate']['seeds_walking']} of {n} seeds"
    assert rows["4. chromosome"] == f"{result['chromosome_bits']} bits"
    capsys.readouterr()
    assert main(["summary", str(out)]) == 0
    assert "the paper's claims over the seeds" in capsys.readouterr().out
