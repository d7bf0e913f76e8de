from __future__ import annotations

import pytest

from bipedevo.bench.loop import _generation, bench_loop, walkers_fit
from bipedevo.config import load


def test_the_loop_bench_compares_both_loops_on_the_same_generation() -> None:
    r = bench_loop("quick", nsim=12, walkers=3, seconds=0.5, threads=1, repeats=1)
    assert r["generation_same_endings"] is True  # the two loops ended every robot alike
    assert r["walkers"] == 3 and r["threads"] == 1
    assert r["generation_speedup"] == pytest.approx(r["generation_python_s"] / r["generation_compiled_s"])
    assert r["compiled_vs_engine"] > 0 and r["python_vs_engine"] > 0


def test_the_walkers_sit_at_random_rows() -> None:
    import numpy as np

    from bipedevo.interop.robot import EXAMPLE_WALKER, load_robot

    cfg = load(preset="quick", overrides={"sim": {"episode_seconds": 1.0}})
    gen, placed = _generation(cfg, 20, 4, seed=0)
    assert placed == 4
    walker = load_robot(EXAMPLE_WALKER).params.w_out[0]
    rows = [i for i in range(20) if np.array_equal(gen.params.w_out[i], walker)]
    assert len(rows) == 4
    assert rows != list(range(16, 20))  # not all in the last rows, where one thread would run them all


def test_the_loop_bench_takes_set_keys_and_leaves_out_a_walker_that_does_not_fit() -> None:
    wider = {"controller": {"network": {"hidden": 4}}}
    assert walkers_fit(load(preset="quick")) and not walkers_fit(load(preset="quick", overrides=wider))
    assert not walkers_fit(load(preset="quick-oscillator"))
    r = bench_loop("quick", nsim=12, walkers=3, seconds=0.5, threads=1, repeats=1, overrides=wider)
    assert r["generation_same_endings"] is True and r["walkers"] == 0 and r["overrides"] == wider
