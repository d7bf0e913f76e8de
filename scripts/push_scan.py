"""When a push stops a robot: the suite's push (bipedevo robustness) at every time of a grid.

    python scripts/push_scan.py TARGET [TARGET ...] [--robot ID] [--impulse P ...]
        [--times START STOP STEP] [--json]

TARGET is what `bipedevo robustness` takes (a run directory, its preferred robot or --robot ID,
or an export directory). For each impulse (N·s, forward > 0; default 0.05 and -0.05) the episode
is re-simulated with that push at each time of the grid (default 0.5 to 3.0 s every 0.125 s,
evaluation under perturbation's push window), and the distance it keeps, as the suite counts
it (capped at 1), is printed: one character a time, `#` kept >= 0.5, `.` less. The suite tests
1 s and 2 s only; this shows whether a robot's failures there belong to the time or to the push.
docs/results.md, "When a push stops a walker", comes from here. Nothing changes on disk.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from bipedevo.assess.robustness import Perturbation, fraction_kept, run_perturbed
from bipedevo.interop.robot import EvolvedRobot, load_robot

KEPT = 0.5  # the line: a perturbation below half the distance stops the robot


def scan(robot: EvolvedRobot, impulses: list[float], times: np.ndarray) -> dict[str, Any]:
    """Distance kept (against the nominal episode, capped at 1) for each impulse at each time."""
    nominal = float(run_perturbed(robot, Perturbation("nominal")).distance[0])
    kept: dict[str, list[float]] = {}
    for impulse in impulses:
        row = []
        for t in times:
            r = run_perturbed(robot, Perturbation(f"push {impulse:+g} at {t:g} s", push=(float(t), impulse)))
            row.append(fraction_kept(float(r.distance[0]), nominal))
        kept[f"{impulse:+g}"] = row
    return {"nominal_distance": nominal, "times": [float(t) for t in times], "kept": kept}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("targets", nargs="+", type=Path)
    parser.add_argument("--robot", help="PHASE:GENERATION:IDX of a run (default: its preferred robot)")
    parser.add_argument(
        "--impulse", type=float, action="append", help="N·s, forward > 0 (repeatable; default ±0.05)"
    )
    parser.add_argument(
        "--times", type=float, nargs=3, default=(0.5, 3.0, 0.125), metavar=("START", "STOP", "STEP")
    )
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    start, stop, step = args.times
    if step <= 0 or stop < start or start < 0:
        parser.error("--times needs 0 <= START <= STOP and STEP > 0")
    times = np.round(np.arange(start, stop + step / 2, step), 6)
    impulses = args.impulse or [0.05, -0.05]
    rows = [{"target": str(t), **scan(load_robot(t, args.robot), impulses, times)} for t in args.targets]
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    for row in rows:
        print(f"{row['target']} (nominal {row['nominal_distance']:.2f} m), pushes at {start:g}..{stop:g} s:")
        for impulse, kept in row["kept"].items():
            marks = "".join("#" if k >= KEPT else "." for k in kept)
            share = float(np.mean(np.array(kept) >= KEPT))
            print(f"  {impulse:>6} N·s  {marks}  kept >= {KEPT} at {share:.0%} of the times")


if __name__ == "__main__":
    main()
