"""Evaluation on a Ray cluster: a generation split into chunks, each chunk one Ray task.

Genomes travel as packed bits, and only the named per-robot quantities come
back (a RolloutResult without its trace). Each task runs the same batched
rollout as the local evaluator on one core, and chunks are joined in order, so
the results are identical to a local run's (rows are independent, simulation/numpy_loop.py).

A task whose worker process dies is retried by Ray (evaluator.max_retries); a
chunk that still fails raises EvaluationError before the generation's rows or
checkpoint are written, so the run directory holds the last complete
generation and `bipedevo resume` on the run directory continues from it.
"""

from __future__ import annotations

import os
import statistics
import time
from typing import Any

import numpy as np

from bipedevo import config as config_mod
from bipedevo.config import Config, ConfigError
from bipedevo.evaluation import plan
from bipedevo.evaluation.evaluators import (
    Evaluation,
    LocalEvaluator,
    Objectives,
    assemble,
    join,
    simulate_objectives,
)
from bipedevo.simulation.results import RolloutResult

INSTALL_HINT = "Ray is not installed: install it with `pip install 'bipedevo[ray]'` (or `pip install ray`)"


class EvaluationError(RuntimeError):
    """A chunk of a generation could not be evaluated, even after retries."""


def _ray() -> Any:
    try:
        import ray
    except ImportError as exc:
        raise ConfigError(f"evaluator.kind = 'ray': {INSTALL_HINT}") from exc
    return ray


def _chunk_task(
    config_text: str, episodes: plan.Episodes, packed: np.ndarray, n: int, total_bits: int
) -> tuple[RolloutResult, Objectives]:
    """One chunk, on a Ray worker: unpack, simulate on one core, return the quantities only."""
    bits = np.unpackbits(packed, axis=1)[:, :total_bits]
    assert bits.shape[0] == n
    return simulate_objectives(config_mod.loads(config_text), episodes, bits, threads=1)


class RayEvaluator:
    def __init__(self, config: Config, workers: int | None = None):
        ray = _ray()
        self.ray = ray
        self.config = config
        self.text = config_mod.dumps(config)
        ev = config.evaluator
        if not ray.is_initialized():
            if ev.ray_address:
                ray.init(address=ev.ray_address, log_to_driver=False)
            else:  # no address: a Ray on this machine, so the path is testable anywhere
                cpus = (workers if workers else ev.workers) or os.cpu_count() or 1
                ray.init(num_cpus=cpus, include_dashboard=False, log_to_driver=False)
        self.task = ray.remote(num_cpus=1, max_retries=ev.max_retries, retry_exceptions=False)(_chunk_task)

    def evaluate(
        self, bits: np.ndarray, config: Config | None = None, episodes: plan.Episodes | None = None
    ) -> Evaluation:
        text = self.text if config is None else config_mod.dumps(config)
        episodes = plan.final(config or self.config) if episodes is None else episodes
        size = self.config.evaluator.chunk_size
        total = bits.shape[1]
        refs = []
        for start in range(0, len(bits), size):
            chunk = bits[start : start + size]
            refs.append(self.task.remote(text, episodes, np.packbits(chunk, axis=1), len(chunk), total))
        parts = []
        for k, ref in enumerate(refs):
            try:
                parts.append(self.ray.get(ref))
            except Exception as exc:  # worker crashes after the last retry, task errors, lost nodes
                for other in refs[k + 1 :]:
                    self.ray.cancel(other, force=True)
                raise EvaluationError(
                    f"chunk {k + 1} of {len(refs)} ({size} robots) failed after "
                    f"{self.config.evaluator.max_retries} retries: {type(exc).__name__}: {exc}. The run "
                    "directory holds the last complete generation"
                ) from exc
        return assemble(config or self.config, bits, *join(parts))

    def close(self) -> None:
        pass  # Ray stays up for the rest of the process: a second run reuses it


def bench_evaluators(
    controller: str = "network",
    nsim: int = 200,
    sim_seconds: float = 1.0,
    threads: int = 0,
    repeats: int = 3,
    ray_address: str = "",
) -> dict[str, Any]:
    """Evaluations per second of one generation, locally and on Ray, measured in the same run.

    The workload is nsim random chromosomes simulated for the whole episode
    (termination off), so that both evaluators do the same, non-trivial work.
    """
    preset = "paper-nn" if controller != "oscillator" else "paper-oscillator"
    overrides: dict[str, Any] = {
        "sim": {"episode_seconds": sim_seconds, "terminate": False},
        "evaluator": {"workers": threads, "ray_address": ray_address, "kind": "ray"},
    }
    cfg = config_mod.load(preset=preset, overrides=overrides)
    from bipedevo.evaluation.phenotype import Blueprint

    bits = Blueprint(cfg).layout.random(nsim, np.random.default_rng(0))
    local, ray_ev = LocalEvaluator(cfg, threads), RayEvaluator(cfg, threads)
    ray_ev.evaluate(bits[: cfg.evaluator.chunk_size])  # start the workers: set-up, not throughput
    t_local, t_ray, identical = [], [], True
    for _ in range(repeats):
        t0 = time.perf_counter()
        a = local.evaluate(bits)
        t_local.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        b = ray_ev.evaluate(bits)
        t_ray.append(time.perf_counter() - t0)
        identical &= all(np.array_equal(a.objectives[k], b.objectives[k]) for k in a.objectives)
    tl, tr = statistics.median(t_local), statistics.median(t_ray)
    return {
        "controller": controller,
        "nsim": nsim,
        "sim_seconds": sim_seconds,
        "chunk_size": cfg.evaluator.chunk_size,
        "ray_cpus": int(ray_ev.ray.cluster_resources().get("CPU", 0)),
        "local_evals_per_s": nsim / tl,
        "ray_evals_per_s": nsim / tr,
        "ratio": tl / tr,
        "local_seconds_per_generation": tl,
        "ray_seconds_per_generation": tr,
        "ray_overhead_seconds_per_generation": tr - tl,
        "identical_objectives": identical,
    }
