"""Starting and resuming a run in a run directory: the glue between store, evaluator and evolution."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from bipedevo.config import Config, ConfigError
from bipedevo.evaluation.evaluators import Evaluator, LocalEvaluator
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.evolution.two_phase import Evolution, EvolutionState, GenerationReport
from bipedevo.progress import Progress
from bipedevo.store import RunLock, RunStore, StoreError, engine_versions, individual_id


def make_evaluator(config: Config, workers: int | None = None) -> Evaluator:
    """The evaluator config.evaluator names; Ray is imported only when asked for."""
    if config.evaluator.kind == "ray":
        from bipedevo.evaluation.ray_evaluator import RayEvaluator

        return RayEvaluator(config, workers)
    return LocalEvaluator(config, workers)


def drive(
    config: Config,
    store: RunStore,
    progress: Progress,
    resume: bool,
    workers: int | None,
    evaluator: Evaluator | None = None,
) -> dict[str, Any]:
    """Evolve the run in store to its end (from its checkpoint if resume); returns its summary.
    evaluator: where generations are simulated (default: the one config.evaluator names)."""
    evaluator = evaluator or make_evaluator(config, workers)
    try:
        with progress:
            evo = Evolution(config, evaluator, store, progress)
            state: EvolutionState = evo.resume() if resume else evo.start()
            # a finished run resumes as a no-op: its figures stay as they are. Otherwise the
            # session is counted as it starts, so a session that is killed is counted too
            session = None if state.done else _session(config, store, resume)
            if session is not None:
                _write_timing(store, state.evaluations, session)
            state = evo.run_to_end(state)
    finally:
        evaluator.close()
    summary = store.read_summary() or {}
    if session is not None:
        _write_timing(store, state.evaluations, session)
    if summary.get("preferred") and "robustness" not in summary:
        summary["robustness"] = preferred_robustness(store, summary["preferred"])
        store.write_summary(summary)
    store.close()
    return summary


def preferred_robustness(store: RunStore, preferred: dict[str, Any]) -> dict[str, Any]:
    """The preferred robot under the robustness suite (docs/robustness.md), for summary.json: its
    score (the median of the distance kept), its worst perturbation, and which robot it was."""
    from bipedevo.assess.robustness import assess
    from bipedevo.interop.robot import from_run

    robot_id = individual_id(preferred)
    result = assess(from_run(store.dir, robot_id))
    worst = min(result["perturbations"], key=lambda p: p["distance_kept"])
    return {
        "robot": robot_id,
        "score": result["score"],
        "worst": result["worst"],
        "worst_perturbation": worst["name"],
        # a robust run's preferred distance and steps are the combined objectives it was selected
        # on; the nominal episode's own are these
        "nominal_distance": result["nominal"]["distance"],
        "nominal_steps": result["nominal"]["steps"],
        "foot_drag": result["nominal"]["foot_drag"],
    }


def loop_in_use(config: Config) -> str:
    """Which episode loop this process runs config on: 'compiled', 'python', or 'python' with the
    reason the compiled loop asked for could not run (recorded in timing.json, beside the warning)."""
    if config.sim.loop != "compiled":
        return "python"
    from bipedevo import engine
    from bipedevo.evaluation.phenotype import Blueprint

    problem = engine.compiled_loop_problem(Blueprint(config).controller)
    return "compiled" if problem is None else f"python ({problem})"


def _session(config: Config, store: RunStore, resumed: bool) -> dict[str, Any]:
    """What timing.json says of this session: the sessions so far, this one included (for a run
    whose earlier sessions wrote none, killed under a version that wrote it only at the end, at
    least the one that started it), the loop it runs and the engine it runs on."""
    counted = store.read_timing().get("sessions")
    before = counted if isinstance(counted, int) else (1 if resumed else 0)
    return {
        "sessions": before + 1,
        "resumed": resumed,
        "episode_loop": loop_in_use(config),
        "engine": engine_versions(),
    }


def _write_timing(store: RunStore, evaluations: int, session: dict[str, Any]) -> None:
    """timing.json: true figures over every session of the run. The generations' own wall times add
    up the work of sessions that were killed too."""
    seconds = sum(
        float(r["wall_seconds"] or 0.0) for r in store.query("SELECT wall_seconds FROM generations")
    )
    store.write_timing(
        {
            "wall_seconds": seconds,
            "evaluations": evaluations,
            "evaluations_per_second": evaluations / seconds if seconds > 0 else None,
            **session,
        }
    )


# bytes a run holds per robot and chromosome bit, at its largest: the population and its
# children as bits, their packed rows and the decoded floats of a batch beside them
BYTES_PER_BIT = 4
MAX_SEEDS = 1024  # seeds in one sweep: a thread, a lock and a directory each


def memory_total() -> int | None:
    """This machine's physical memory in bytes (None where it cannot be read)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return None


def check_size(config: Config, runs: int = 1, total: int | None = None) -> None:
    """Refuse, in one line and before anything is written, a run (or `runs` runs side by side)
    whose populations of chromosomes would not fit this machine's memory."""
    if runs > MAX_SEEDS:
        raise ConfigError(
            f"a sweep of {runs} seeds is more than {MAX_SEEDS}: run it in parts of at most {MAX_SEEDS}"
        )
    total = memory_total() if total is None else total
    bits = Blueprint(config).layout.total_bits
    population = max(config.phase1.population, config.phase2.population * 2)
    need = runs * population * bits * BYTES_PER_BIT
    if total is not None and need > 0.8 * total:
        who = f"{runs} runs of " if runs > 1 else ""
        raise ConfigError(
            f"{who}{population} robots x {bits} bits a chromosome need about {need / 2**30:.1f} GiB of "
            f"memory, more than this machine's {total / 2**30:.1f} GiB allows: lower phase1.population / "
            "phase2.population or the chromosome (controller.network.hidden, weight_bits, param_bits)"
        )


def run(
    config: Config,
    out: str | Path,
    force: bool = False,
    progress: Progress | None = None,
    workers: int | None = None,
) -> dict[str, Any]:
    """A new run into out; returns summary.json's content. Holds out's lock throughout."""
    check_size(config)
    with RunLock(out):
        store = RunStore(out)
        store.create(config, force=force)
        return drive(config, store, progress or Progress("quiet"), resume=False, workers=workers)


def resume(out: str | Path, progress: Progress | None = None, workers: int | None = None) -> dict[str, Any]:
    """Continue the run in out from its last complete generation, after checking it is whole."""
    if not Path(out).is_dir():
        raise StoreError(f"there is no run directory at {out}")
    with RunLock(out):
        store = RunStore(out)
        config = store.load_config()
        return drive(config, store, progress or Progress("quiet"), resume=True, workers=workers)


__all__ = ["GenerationReport", "resume", "run"]
