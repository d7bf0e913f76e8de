"""Where a robot walks: its episodes walked among those it evolved on and among fresh ones, and by
what each fresh episode perturbed.

    python studies/tools/walk_rates.py RUN [--robot ID ...] [--fresh N] [--json]

For each robot (default: the run's preferred one) the episodes of the run's own scenario stream
(evolution/scenarios.py): the nominal episode and the K perturbed ones it evolved on, then N
fresh ones drawn after them (the validation's, evolution/validation.py, when N is
`choice.episodes`: its count is the sum of the two printed here). "Walked" is
the validation's: the whole episode, >= 4 steps, >= 10 cm. The fresh episodes are then split
by what they perturbed: under a plan that draws every quantity at once (drawn-v1) by each
drawn quantity, the lower and the upper half of its values (a quantity that decides falls
shows two different rates); under one-factor episodes (curriculum-v1) by the quantity each
episode perturbed. studies/LOG.md, "One perturbation per episode", comes from here.
Nothing in the run directory changes.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path
from typing import Any

import numpy as np

from bipedevo.config import Config
from bipedevo.evaluation import plan, scenarios
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.evolution import validation
from bipedevo.interop.robot import find_individual
from bipedevo.store import RunStore, individual_id

# the drawn quantities of a scenario by which "all" episodes are split (evolution/scenarios.py)
QUANTITIES = (
    "mass",
    "upper_body_mass",
    "friction",
    "torque_limit",
    "timestep_divisor",
    "push_time",
    "push_impulse",
    "noise",
    "delay",
    "floor_step",
)


def _split(fresh: list[scenarios.Scenario], walked: np.ndarray) -> dict[str, Any]:
    """The fresh episodes' walk rate by what they perturbed: by kind for one-factor episodes,
    else by the halves of each drawn quantity."""
    if fresh and fresh[0].kind != "all":
        by_kind: dict[str, list[bool]] = {}
        for s, w in zip(fresh, walked, strict=True):
            by_kind.setdefault(s.kind, []).append(bool(w))
        return {name: {"walked": sum(v), "episodes": len(v)} for name, v in by_kind.items()}
    rows = {}
    for name in QUANTITIES:
        values = np.array([getattr(s, name) for s in fresh], float)
        if np.ptp(values) == 0:
            continue  # not perturbed in this run
        low = values <= np.median(values)
        rows[name] = {
            "lower_half": float(walked[low].mean()),
            "upper_half": float(walked[~low].mean()) if (~low).any() else None,
        }
    return rows


def rates(config: Config, bits: np.ndarray, fresh: int, workers: int) -> list[dict[str, Any]]:
    """Each chromosome's episodes walked among those the run's config evolves on and among
    `fresh` ones after them, and the fresh ones' split by what they perturbed."""
    k = plan.final(config).episodes  # the front's: phase 2's episodes
    choice = dataclasses.replace(config.choice, episodes=fresh)
    vepisodes = validation.validation_episodes(dataclasses.replace(config, choice=choice))
    nominal, perturbed = scenarios.episodes(config, vepisodes, bits, workers)
    walked = np.stack([validation.walked(r) for r in (nominal, *perturbed)])  # episodes x robots
    # the nominal episode, the K, the fresh ones, then the run's push_episodes (evolved on)
    fresh_rows = np.arange(1 + k, 1 + k + fresh)
    evolved_rows = np.setdiff1d(np.arange(len(walked)), fresh_rows)
    fresh_drawn = scenarios.scenarios(config, vepisodes)[k : k + fresh]
    return [
        {
            "evolved_on": {"walked": int(walked[evolved_rows, j].sum()), "episodes": len(evolved_rows)},
            "fresh": {"walked": int(walked[fresh_rows, j].sum()), "episodes": fresh},
            "by_perturbation": _split(fresh_drawn, walked[fresh_rows, j]),
        }
        for j in range(len(bits))
    ]


def walk_rates(run_dir: Path, robots: list[str | None], fresh: int, workers: int) -> list[dict[str, Any]]:
    store = RunStore(run_dir, readonly=True)
    try:
        config = store.load_config()
        rows = [find_individual(store, robot) for robot in robots]
    finally:
        store.close()
    found = rates(config, Blueprint(config).chromosomes(rows), fresh, workers)
    return [{"run": str(run_dir), "robot": individual_id(r), **f} for r, f in zip(rows, found, strict=True)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run", type=Path)
    parser.add_argument(
        "--robot", action="append", help="PHASE:GENERATION:IDX (repeatable; default: the preferred robot)"
    )
    parser.add_argument("--fresh", type=int, default=48, help="fresh episodes (default 48)")
    parser.add_argument("--workers", type=int, default=0, help="threads (0: every core)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    if args.fresh < 1:
        parser.error("--fresh must be at least 1")
    rows = walk_rates(args.run, args.robot or [None], args.fresh, args.workers)
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    for row in rows:
        e, f = row["evolved_on"], row["fresh"]
        print(
            f"{row['run']} {row['robot']}: walks {e['walked']} of the {e['episodes']} episodes it "
            f"evolved on, {f['walked']} of {f['episodes']} fresh ones"
        )
        for name, rate in row["by_perturbation"].items():
            if "episodes" in rate:
                print(f"  {name}: {rate['walked']} of {rate['episodes']}")
            else:
                upper = "-" if rate["upper_half"] is None else f"{rate['upper_half']:.2f}"
                print(f"  {name}: lower half {rate['lower_half']:.2f}, upper half {upper}")


if __name__ == "__main__":
    main()
