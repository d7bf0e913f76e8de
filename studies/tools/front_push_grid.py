"""A run's final front under the full push at every phase of the gait: would a choice that sees
pushes at many times prefer a walker that passes the suite?

    python studies/tools/front_push_grid.py RUN [RUN ...] [--times N] [--places M] [--push P]
        [--workers W] [--json]

For each run directory, each member of its final front (summary.json) that walks its nominal
episode whole (>= 4 alternating steps) is re-simulated, all members in one batch, with the full
push of the run's phase-2 range (robustness.ranges.push; --push P N·s instead) forward and backward at
N times evenly spaced over the push window, and with the full floor step (robustness.ranges.floor_step)
at M places evenly spaced where evaluation draws it. The grids are offset by half a spacing, so that with the
defaults (0.125 s, 0.05 m) none of them is the suite's own 1 s, 2 s or 0.3 m: the suite stays
held out. Each episode counts as kept where the robot keeps at least half its nominal distance,
the suite's line. The grid's choice: the member that keeps the most, ties to the longer nominal
distance. The grid is evolution/scenarios.py's, the one `choice.pushes` and
`choice.steps` add to the validated choice. studies/LOG.md, "Pushes and steps only", comes
from here; nothing changes on disk.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from bipedevo.assess.run_summary import finished_run, walks_whole
from bipedevo.config import Config
from bipedevo.evaluation import plan, scenarios
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.evolution import validation
from bipedevo.simulation.kept import KEPT_LINE, fraction_kept
from bipedevo.store import StoreError, individual_id


def kept_on_grid(
    config: Config, bits: np.ndarray, these: list[scenarios.Scenario], workers: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each robot's nominal distance, whether it walked its nominal episode whole, and its
    distance kept (the suite's fraction_kept: capped at 1) in each of these: (episodes, robots)."""
    nominal, perturbed = scenarios.episodes(config, plan.NOMINAL, bits, workers, these)
    whole = validation.walked_whole(nominal)
    base = np.asarray(nominal.distance, dtype=float)
    kept = np.array(
        [[fraction_kept(float(d), b) for d, b in zip(r.distance, base, strict=True)] for r in perturbed]
    )
    return base, whole, kept


def front_push_grid(
    run_dir: Path, n_times: int, n_places: int, workers: int, push: float | None = None
) -> dict[str, Any]:
    """The grid's results for run_dir's front walkers; push (N·s) in place of the run's full push."""
    config, summary = finished_run(run_dir)
    rb = config.robustness.ranges
    push = rb.push if push is None else push
    if push <= 0 or rb.floor_step <= 0:
        raise SystemExit(f"{run_dir}: a grid needs a push and robustness.ranges.floor_step above 0")
    members = [m for m in summary["front"] if walks_whole(m["n_steps"], m["status"])]
    preferred = individual_id(summary["preferred"])
    if not members:
        return {
            "run": str(run_dir),
            "front": len(summary["front"]),
            "members": [],
            "grid_choice": None,
            "preferred": preferred,
        }
    times = scenarios.offset_grid(*rb.push_window, n_times)
    aheads = scenarios.offset_grid(*scenarios.FLOOR_STEP_AHEAD, n_places)
    these = scenarios.grid_scenarios(push, times, rb.floor_step, aheads)
    base, whole, kept = kept_on_grid(config, Blueprint(config).chromosomes(members), these, workers)
    ok = kept >= KEPT_LINE
    rows = []
    for j, member in enumerate(members):
        rows.append(
            {
                "robot": individual_id(member),
                "distance": float(base[j]),
                "walks": bool(whole[j]),
                "forward": "".join("#" if k else "." for k in ok[0 : 2 * n_times : 2, j]),
                "backward": "".join("#" if k else "." for k in ok[1 : 2 * n_times : 2, j]),
                "floor_step": "".join("#" if k else "." for k in ok[2 * n_times :, j]),
                "kept": int(ok[:, j].sum()),
            }
        )
    choice = max(range(len(rows)), key=lambda j: (rows[j]["kept"], rows[j]["distance"], -j))
    return {
        "run": str(run_dir),
        "front": len(summary["front"]),
        "push": push,
        "episodes": len(these),
        "times": times.tolist(),
        "aheads": aheads.tolist(),
        "members": rows,
        "grid_choice": rows[choice]["robot"],
        "preferred": preferred,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--times", type=int, default=20, help="push times each way (default 20)")
    parser.add_argument("--places", type=int, default=8, help="floor-step places (default 8)")
    parser.add_argument("--workers", type=int, default=0, help="simulation threads (0: every core)")
    parser.add_argument(
        "--push", type=float, help="the impulse (N·s; default the run's robustness.ranges.push)"
    )
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    try:
        results = [front_push_grid(r, args.times, args.places, args.workers, args.push) for r in args.runs]
    except StoreError as exc:
        raise SystemExit(str(exc)) from None
    if args.json:
        print(json.dumps(results, indent=2))
        return
    for res in results:
        head = f"{res['run']}: front {res['front']}, preferred {res['preferred']}"
        print(f"{head}, grid's choice {res['grid_choice']}")
        for m in res["members"]:
            print(
                f"  {m['robot']:>9} {m['distance']:.2f} m  forward {m['forward']}  backward {m['backward']}"
                f"  step {m['floor_step']}  kept {m['kept']}/{res['episodes']}"
            )


if __name__ == "__main__":
    main()
