from __future__ import annotations

import pytest

from bipedevo.bench import bench


@pytest.mark.parametrize("controller", ["sinusoid", "network", "oscillator"])
def test_bench_measures_both_loops_on_identical_physics(controller: str) -> None:
    r = bench(controller, nsim=8, sim_seconds=0.1, threads=1, repeats=1)
    assert r["identical_physics"] is True  # the baseline stepped exactly what the loop stepped
    assert r["nsim"] == 8 and r["threads"] == 1
    assert r["robot_steps_per_s"] > 0 and r["raw_robot_steps_per_s"] > 0
    assert r["ratio"] == pytest.approx(r["robot_steps_per_s"] / r["raw_robot_steps_per_s"], rel=1e-9)
