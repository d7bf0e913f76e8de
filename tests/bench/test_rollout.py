from __future__ import annotations

import pytest

from bipedevo.bench.rollout import bench


@pytest.mark.parametrize("controller", ["sinusoid", "network", "oscillator"])
def test_bench_measures_both_loops_on_identical_physics(controller: str) -> None:
    r = bench(controller, nsim=8, sim_seconds=0.1, threads=1, repeats=1)
    assert r["identical_physics"] is True  # the baseline stepped exactly what the loop stepped
    assert r["nsim"] == 8 and r["threads"] == 1
    assert r["robot_steps_per_s"] > 0 and r["raw_robot_steps_per_s"] > 0
    assert r["ratio"] == pytest.approx(r["robot_steps_per_s"] / r["raw_robot_steps_per_s"], rel=1e-9)


def test_bench_sweep_times_both_and_checks_the_tables_agree() -> None:
    from bipedevo.bench.sweep import bench_sweep

    r = bench_sweep(seeds=2, phase1_generations=2, phase2_generations=1, repeats=1, workers=1)
    assert r["identical_tables"] is True
    assert r["sequential_seconds"] > 0 and r["sweep_seconds"] > 0
    assert r["ratio"] == pytest.approx(r["sequential_seconds"] / r["sweep_seconds"])
