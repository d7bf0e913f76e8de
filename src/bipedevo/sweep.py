"""A seed sweep: one run per seed in DIR/seed-<s>/, advanced in lockstep (evolution/lockstep.py).

    DIR/sweep.json      the base config (TOML text), the seeds, and, at the end, the per-seed
                        table and the aggregate (summarize_sweep)
    DIR/seed-<s>/       an ordinary run directory: bit-identical to `bipedevo run` of that seed

`bipedevo resume DIR` resumes every seed (a finished one is a no-op); each seed's
directory keeps its own lock, checks and checkpoint.
"""

from __future__ import annotations

import dataclasses
import json
import statistics
import threading
from pathlib import Path
from typing import Any

from bipedevo import config as config_mod
from bipedevo.assess.run_summary import episode_distance, walks_whole
from bipedevo.config import Config, ConfigError
from bipedevo.evaluation.lockstep import Lockstep
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.progress import SweepBoard
from bipedevo.runner import check_size, drive, make_evaluator
from bipedevo.store import SWEEP_FILE, RunLock, RunStore, StoreError, atomic_write
from bipedevo.store.lock import LOCK_NAME

AGGREGATED = ("distance", "n_steps", "efficiency", "movability", "shank_length")


def parse_seeds(text: str) -> list[int]:
    """'0-4' or '0,2,7' or '3' as a sorted list of distinct seeds."""
    seeds: set[int] = set()
    try:
        for part in text.split(","):
            if "-" in part.strip()[1:]:
                lo, hi = part.split("-", 1)
                seeds.update(range(int(lo), int(hi) + 1))
            else:
                seeds.add(int(part))
    except ValueError as exc:
        raise ConfigError(f"--seeds {text!r} must look like 0-4 or 0,2,7") from exc
    if not seeds or min(seeds) < 0:
        raise ConfigError(f"--seeds {text!r} must name at least one seed, none negative")
    return sorted(seeds)


def is_sweep(directory: str | Path) -> bool:
    return (Path(directory) / SWEEP_FILE).exists()


def sweep_seeds(directory: str | Path) -> list[int]:
    """The seeds a sweep directory's sweep.json names."""
    seeds: list[int] = _read(Path(directory))["seeds"]
    return seeds


def seed_dir(directory: str | Path, seed: int) -> Path:
    return Path(directory) / f"seed-{seed}"


def _read(directory: Path) -> dict[str, Any]:
    try:
        data = json.loads((directory / SWEEP_FILE).read_text("utf-8"))
        return {**data, "config": config_mod.loads(data["config"]), "seeds": [int(s) for s in data["seeds"]]}
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise StoreError(f"{directory / SWEEP_FILE} is damaged or not a sweep's ({exc})") from exc


def _write(directory: Path, base: Config, seeds: list[int], extra: dict[str, Any] | None = None) -> None:
    doc = {"config": config_mod.dumps(base), "seeds": seeds, **(extra or {})}
    atomic_write(directory / SWEEP_FILE, (json.dumps(doc, indent=2) + "\n").encode())


def _run_all(
    directory: Path,
    base: Config,
    seeds: list[int],
    resume: bool,
    force: bool,
    workers: int | None,
    every: int,
    quiet: bool,
) -> dict[str, Any]:
    configs = [dataclasses.replace(base, seed=s) for s in seeds]
    table = Lockstep(make_evaluator(base, workers), configs)
    failures: dict[int, BaseException] = {}
    locks = [RunLock(seed_dir(directory, s)) for s in seeds]
    for lock in locks:  # every seed's lock before any work: a sweep is one writer
        lock.acquire()
    board = SweepBoard(seeds, "quiet" if quiet else "auto", every)
    try:

        def one(i: int) -> None:
            seat = table.seat(i)
            try:
                store = RunStore(seed_dir(directory, seeds[i]))
                # a seed stopped before its first generation has nothing to keep: it starts over
                again = resume and (store.dir / RunStore.CHECKPOINT).exists()
                if not again:
                    store.create(configs[i], force=force or resume)
                drive(configs[i], store, board.seat(seeds[i]), again, workers, evaluator=seat)
            except BaseException as exc:
                failures[seeds[i]] = exc
                seat.close()

        threads = []
        board.__enter__()
        for i in range(len(seeds)):
            # daemon: Ctrl-C ends the sweep at once; every seed resumes from its last checkpoint
            t = threading.Thread(target=one, args=(i,), name=f"seed-{seeds[i]}", daemon=True)
            threads.append(t)
            t.start()
        for t in threads:
            t.join()
    finally:
        board.__exit__()
        for lock in locks:
            lock.release()
        table.shared.close()
    if failures:  # the first real failure, not the "another run failed" of the others
        real = [e for e in failures.values() if not (isinstance(e, RuntimeError) and e.__cause__)]
        raise (real or list(failures.values()))[0]
    result = summarize_sweep(directory, base, seeds)
    result["lockstep"] = {"batches": table.batches, "robots": table.robots}
    _write(directory, base, seeds, {"table": result["table"], "aggregate": result["aggregate"]})
    return result


def sweep(
    base: Config,
    seeds: list[int],
    out: str | Path,
    force: bool = False,
    workers: int | None = None,
    every: int = 10,
    quiet: bool = True,
) -> dict[str, Any]:
    """One run per seed of base (its seed is replaced), in lockstep; returns the sweep's table."""
    directory = Path(out)
    check_size(base, runs=len(seeds))
    # the sweep's own lock before anything is read or written: another sweep, a --force one
    # included, is refused while this one runs, and its sweep.json stays this one's
    with RunLock(directory):
        if is_sweep(directory) and not force:
            raise StoreError(
                f"{directory} already holds a sweep; `bipedevo resume {directory}` continues it, "
                "--force starts over"
            )
        held = [p for p in directory.iterdir() if p.name != LOCK_NAME]
        if held and not is_sweep(directory) and not force:
            raise StoreError(
                f"{directory} is not empty and holds no sweep; choose another --out or use --force"
            )
        _write(directory, base, seeds)
        return _run_all(directory, base, seeds, False, force, workers, every, quiet)


def resume_sweep(
    out: str | Path, workers: int | None = None, every: int = 10, quiet: bool = True
) -> dict[str, Any]:
    directory = Path(out)
    with RunLock(directory):
        data = _read(directory)
        return _run_all(directory, data["config"], data["seeds"], True, False, workers, every, quiet)


def _median_range(values: list[float]) -> dict[str, float] | None:
    if not values:
        return None
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def summarize_sweep(
    directory: str | Path, base: Config | None = None, seeds: list[int] | None = None
) -> dict[str, Any]:
    """Per seed: the preferred robot's figures and phase 1's walkers; and their aggregate."""
    from bipedevo.assess.run_summary import summarize_run

    directory = Path(directory)
    if base is None or seeds is None:
        data = _read(directory)
        base, seeds = data["config"], data["seeds"]
    rows: list[dict[str, Any]] = []
    for s in seeds:
        run = summarize_run(seed_dir(directory, s))
        pref = run.get("preferred") or {}
        rows.append(
            {
                "seed": s,
                **{k: pref.get(k) for k in AGGREGATED},
                "status": pref.get("status"),
                # the robot's own episode: under a plan of several, `distance` is their combination
                "episode_distance": episode_distance(run),
                "phase1_walkers": run.get("phase1_walkers"),
                "phase1_best_steps": (run.get("phase1_best") or {}).get("n_steps"),
                "phase1_best_distance": (run.get("phase1_best") or {}).get("distance"),
                "phase1_best_status": (run.get("phase1_best") or {}).get("status"),
                "phase1_best_time": (run.get("phase1_best") or {}).get("sim_time"),
            }
        )
    aggregate: dict[str, Any] = {
        k: _median_range([float(r[k]) for r in rows if r[k] is not None])
        for k in (*AGGREGATED, "phase1_walkers")
    }
    aggregate["seeds_walking"] = sum(walks_whole(r["n_steps"], r["status"]) for r in rows)
    aggregate["seeds_phase1_best_walking"] = sum(
        walks_whole(r["phase1_best_steps"], r["phase1_best_status"]) for r in rows
    )
    return {
        "sweep": str(directory),
        "seeds": seeds,
        "controller": base.controller.kind,
        "chromosome_bits": Blueprint(base).layout.total_bits,
        "table": rows,
        "aggregate": aggregate,
    }
