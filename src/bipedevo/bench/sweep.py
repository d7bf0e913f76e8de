"""What a sweep buys: the wall time of N seeds as one sweep against the same N runs one after another.

Both are measured in one process, interleaved (the order alternates between
repeats), on the same shortened budget of a preset, so that machine load falls
on both alike; the figure is their ratio (sequential / sweep), and the check
that both produced the same tables, bit for bit.
"""

from __future__ import annotations

import dataclasses
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from bipedevo import config as config_mod
from bipedevo.runner import run
from bipedevo.store import deterministic_dump
from bipedevo.sweep import seed_dir, sweep


def bench_sweep(
    preset: str = "quick",
    seeds: int = 5,
    phase1_generations: int = 20,
    phase2_generations: int = 10,
    repeats: int = 1,
    workers: int = 0,
) -> dict[str, Any]:
    base = config_mod.load(
        preset=preset,
        overrides={
            "phase1": {"generations": phase1_generations},
            "phase2": {"generations": phase2_generations},
            "evaluator": {"workers": workers},
        },
    )
    seed_list = list(range(seeds))
    sequential, swept, identical = [], [], True
    with tempfile.TemporaryDirectory(prefix="bipedevo-bench-") as tmp:
        for r in range(repeats):
            order = ("sequential", "sweep") if r % 2 == 0 else ("sweep", "sequential")
            for what in order:
                out = Path(tmp) / f"{what}-{r}"
                start = time.perf_counter()
                if what == "sequential":
                    for s in seed_list:
                        run(dataclasses.replace(base, seed=s), out / f"seed-{s}")
                    sequential.append(time.perf_counter() - start)
                else:
                    sweep(base, seed_list, out)
                    swept.append(time.perf_counter() - start)
            for s in seed_list:
                a = deterministic_dump(Path(tmp) / f"sequential-{r}" / f"seed-{s}")
                identical &= a == deterministic_dump(seed_dir(Path(tmp) / f"sweep-{r}", s))
    seq, swp = statistics.median(sequential), statistics.median(swept)
    return {
        "preset": preset,
        "seeds": seeds,
        "phase1_generations": phase1_generations,
        "phase2_generations": phase2_generations,
        "repeats": repeats,
        "sequential_seconds": seq,
        "sweep_seconds": swp,
        "ratio": seq / swp,
        "identical_tables": identical,
    }
