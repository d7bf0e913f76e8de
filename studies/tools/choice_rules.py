"""A finished run's preferred robot by four validated choices from one validation, the suite for
each robot chosen, and how much of the full pushes the whole final population keeps.

    python studies/tools/choice_rules.py RUN [RUN ...] [--episodes V] [--pushes N] [--steps M]
        [--push P] [--workers W] [--json]

For each run directory: its front and the final population's other distinct members
(`choice.pool = "population"`, assess/run_summary.py's finished_pool) validated
once over the episodes `choice.rule = "validated"` gives them (the nominal one, the
run's own, V fresh ones and the grid of N full pushes each way and M floor-step places; the
defaults are the grid choice's 24, 20, 8 and 0.05 N·s), and from the same counts the choice
by the episodes kept (`choice.criterion = "kept"`) and by the weakest perturbation
(`"weakest"`), each over the front and over the population. The choices are validation.choose_by's,
the ones studies/tools/validated_preferred.py and a run make (tests/test_scripts.py). Printed for each
robot chosen: the suite's result (bipedevo robustness), its share of the validation's pushes
forward and backward and of its floor steps kept; for the pool: how many walk their nominal
episode and the most of either push direction any of them keeps. studies/LOG.md, "The weakest
perturbation in the choice", comes from here; nothing changes on disk.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path
from typing import Any

import numpy as np

from bipedevo import config as config_mod
from bipedevo.assess.robustness import assess, below_line
from bipedevo.assess.run_summary import finished_pool, finished_run
from bipedevo.config import ChoiceConfig
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.evolution import validation
from bipedevo.interop.robot import from_run
from bipedevo.store import StoreError, individual_id

RULES = ("kept/front", "weakest/front", "kept/population", "weakest/population")
# the validation's groups this prints each chosen robot's share of
SHOWN = ("push forward", "push backward", "floor step")


def _choose(found: dict[str, Any], n: int, choice: ChoiceConfig, criterion: str) -> int:
    """validation.choose_by over the first n members, by criterion ("kept" or "weakest")."""
    first = {k: found[k][:n] for k in ("walked", "mean_distance", "kept", "walked_nominal", "weakest")}
    return validation.choose_by(first, dataclasses.replace(choice, criterion=criterion))


def _suite(run_dir: Path, robot: str) -> dict[str, Any]:
    result = assess(from_run(run_dir, robot))
    return {
        "nominal": result["nominal"],
        "score": result["score"],
        "worst": result["worst"],
        "below_half": below_line(result),
    }


def choice_rules(
    run_dir: Path, episodes: int, pushes: int, steps: int, push: float, workers: int
) -> dict[str, Any]:
    config, summary = finished_run(run_dir)
    try:  # through the checked loader: a grid on a run with no push or floor step is refused
        config = validation.choice_config(
            config,
            episodes=episodes,
            criterion="weakest",
            pushes=pushes,
            steps=steps,
            push=push,
            pool="population",
        )
    except config_mod.ConfigError as err:
        raise SystemExit(f"{run_dir}: {err}") from None
    members = finished_pool(run_dir, summary["front"])
    found = validation.validate(config, Blueprint(config).chromosomes(members), workers)
    ids = [individual_id(m) for m in members]
    n_front = len(summary["front"])
    chosen = {}
    for rule in RULES:
        criterion, pool = rule.split("/")
        upto = n_front if pool == "front" else len(ids)
        chosen[rule] = ids[_choose(found, upto, config.choice, criterion)]
    shares = {k: v for k, v in found["shares"].items() if k in SHOWN}
    walkers = np.asarray(found["walked_nominal"], dtype=bool)
    robots = {}
    for robot in dict.fromkeys(chosen.values()):
        j = ids.index(robot)
        robots[robot] = {
            **_suite(run_dir, robot),
            "kept": int(found["kept"][j]),
            "weakest": float(found["weakest"][j]),
            "weakest_of": found["weakest_of"][j],
            "shares": {k: float(v[j]) for k, v in shares.items()},
        }
    pushes_kept = {k: shares[k][walkers] for k in ("push forward", "push backward") if k in shares}
    return {
        "run": str(run_dir),
        "front": n_front,
        "pool": len(ids),
        "chosen": chosen,
        "robots": robots,
        "pool_walkers": int(walkers.sum()),
        # over the members that walk their nominal episode: the most of each push direction kept,
        # and the most of the weaker direction (a walker must take both)
        "pool_most_kept": {k: float(v.max()) for k, v in pushes_kept.items() if v.size},
        "pool_most_kept_both": float(np.min(list(pushes_kept.values()), axis=0).max())
        if len(pushes_kept) == 2 and walkers.any()
        else None,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--episodes", type=int, default=24, help="fresh validation episodes (default 24)")
    parser.add_argument("--pushes", type=int, default=20, help="the grid's push times each way (default 20)")
    parser.add_argument("--steps", type=int, default=8, help="the grid's floor-step places (default 8)")
    parser.add_argument("--push", type=float, default=0.05, help="the grid's push, N·s (default 0.05)")
    parser.add_argument("--workers", type=int, default=0, help="threads (0: every core)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    try:
        rows = [
            choice_rules(r, args.episodes, args.pushes, args.steps, args.push, args.workers)
            for r in args.runs
        ]
    except StoreError as exc:
        raise SystemExit(str(exc)) from None
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    for row in rows:
        print(f"{row['run']}: front {row['front']}, pool {row['pool']} ({row['pool_walkers']} walk)")
        for rule, robot in row["chosen"].items():
            r, n = row["robots"][robot], row["robots"][robot]["nominal"]
            kept = ", ".join(f"{k} {v:.2f}" for k, v in r["shares"].items())
            print(
                f"  {rule:18s} {robot}: {n['steps']} steps, {n['distance']:.2f} m; kept {r['kept']}, "
                f"weakest {r['weakest']:.2f} ({r['weakest_of']}); {kept}; suite {r['score']:.2f}, "
                f"worst {r['worst']:.2f}, below 0.5: {r['below_half'] or 'none'}"
            )
        most = ", ".join(f"{k} {v:.2f}" for k, v in row["pool_most_kept"].items())
        print(f"  the pool's walkers keep at most: {most}; both ways {row['pool_most_kept_both']}")


if __name__ == "__main__":
    main()
