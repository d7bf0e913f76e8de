"""A finished run's preferred robot chosen again by validation, and both robots under the suite.

    python studies/tools/validated_preferred.py RUN [RUN ...] [--episodes V] [--criterion kept|weakest]
        [--pushes N] [--steps M] [--push P] [--pool population] [--json]

For each run directory: its final front re-simulated over the validation episodes that
`choice.rule = "validated"` would have given it (its nominal episode, its own perturbed
episodes and V fresh ones; evolution/validation.py; with --pool population, the final population's
other members after it), the member that choice prefers, and the robustness suite's result
(bipedevo robustness) for it and for the run's own preferred robot (the paper's rule). Nothing in
the run directory changes. The run's front is the same whichever rule it ran with, so this is the
validated run's choice, bit for bit (tests/test_scripts.py); studies/LOG.md's "Choosing the
preferred robot" comes from here.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from bipedevo import config as config_mod
from bipedevo.assess.robustness import assess, below_line
from bipedevo.assess.run_summary import finished_pool, finished_run
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.evolution import validation
from bipedevo.interop.robot import from_run
from bipedevo.store import StoreError, individual_id


def _suite(run_dir: Path, robot: str) -> dict[str, Any]:
    result = assess(from_run(run_dir, robot))
    return {
        "robot": robot,
        "nominal": result["nominal"],
        "score": result["score"],
        "worst": result["worst"],
        "below_half": below_line(result),
        "timesteps": {  # the issue's convergence property: distance and steps kept at 1/2 and 1/4
            p["name"]: [p["distance_kept"], p["steps_kept"]]
            for p in result["perturbations"]
            if p["name"].startswith("timestep")
        },
    }


def rechoose(
    run_dir: Path,
    episodes: int,
    workers: int,
    criterion: str = "walked",
    pushes: int = 0,
    steps: int = 0,
    push: float = 0.0,
    pool: str = "front",
) -> dict[str, Any]:
    config, summary = finished_run(run_dir)
    # through the checked loader: a grid on a run with no push or floor step is refused, as in a config
    try:
        config = validation.choice_config(
            config,
            episodes=episodes,
            criterion=criterion,
            pushes=pushes,
            steps=steps,
            push=push,
            pool=pool,
        )
    except config_mod.ConfigError as err:
        raise SystemExit(f"{run_dir}: {err}") from None
    members = finished_pool(run_dir, summary["front"]) if pool == "population" else summary["front"]
    bits = Blueprint(config).chromosomes(members)
    chosen, record = validation.validate_front(config, members, bits, workers)
    # the paper's choice heads the front (sorted by its rule), whichever rule the run itself took
    paper, validated = individual_id(summary["front"][0]), individual_id(chosen)
    paper_suite = _suite(run_dir, paper)  # the suite once where both rules choose the same robot
    return {
        "run": str(run_dir),
        "validation": record,
        "movability_choice": paper_suite,
        "validated_choice": paper_suite if validated == paper else _suite(run_dir, validated),
    }


def _line(label: str, row: dict[str, Any]) -> str:
    n = row["nominal"]
    return (
        f"  {label} {row['robot']}: {n['steps']} steps, {n['distance']:.2f} m, {n['status']} at "
        f"{n['end_time']:.2f} s; suite score {row['score']:.2f}, worst {row['worst']:.2f}, "
        f"{len(row['below_half'])} below 0.5 {row['below_half']}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--episodes", type=int, default=24, help="fresh validation episodes (default 24)")
    parser.add_argument(
        "--criterion",
        choices=("walked", "kept", "weakest"),
        default="walked",
        help="what a validation episode counts (choice.criterion; default walked)",
    )
    grid = "the validation grid's"
    parser.add_argument("--pushes", type=int, default=0, help=f"{grid} push times each way (default 0)")
    parser.add_argument("--steps", type=int, default=0, help=f"{grid} floor-step places (default 0)")
    parser.add_argument("--push", type=float, default=0.0, help=f"{grid} push, N·s (default: the run's)")
    parser.add_argument(
        "--pool",
        choices=("front", "population"),
        default="front",
        help="whom the choice takes from (choice.pool; default front)",
    )
    parser.add_argument("--workers", type=int, default=0, help="threads (0: every core)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    on_grid = (args.pushes, args.steps, args.push)
    try:
        rows = [
            rechoose(
                r,
                args.episodes,
                args.workers,
                args.criterion,
                *on_grid,
                pool=args.pool,
            )
            for r in args.runs
        ]
    except StoreError as exc:
        raise SystemExit(str(exc)) from None
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    for row in rows:
        print(row["run"])
        print(_line("paper's rule (best f_movability)", row["movability_choice"]))
        print(_line("validated", row["validated_choice"]))


if __name__ == "__main__":
    main()
