"""When a push stops a robot, and where a floor step does: one of the suite's perturbations
(bipedevo robustness) over a grid of its times or places.

    python studies/tools/perturbation_scan.py TARGET [TARGET ...] [--robot ID] [--json]
        [--impulse P ...] [--times START STOP STEP]     # pushes (the default)
        [--phases STEP]                                 # pushes by the robot's step
        [--floor-step --ahead START STOP STEP]          # the floor step

TARGET is what `bipedevo robustness` takes (a run directory, its preferred robot or --robot ID,
or an export directory). Pushes: for each impulse (N·s, forward > 0; default 0.05 and -0.05)
the episode is re-simulated with that push at each time of the grid (default 0.5 to 3.0 s every
0.125 s, evaluation under perturbation's push window). The floor step: the suite's 5 mm step
beginning at each distance of the grid ahead of the robot's start, in the direction it walks
(default 0.1 to 0.5 m every 0.025 m, where evaluation under perturbation draws it; the suite's
is 0.3 m). Printed: the distance each keeps, as the suite counts it (capped at 1), one character
a time, `#` kept >= 0.5, `.` less. For pushes, besides: the share of shifts d at which every
impulse is kept at both of the suite's times 1 + d and 2 + d s (`shifted_share`; d over the grid's
times), and its sum over the targets, the robots expected to keep the suite's pushes moved together
to a random time. The suite tests two push times and one step place; this shows
whether a robot's failures belong to the push or step, or to when and where it came. With
--phases, each push comes by the robot's step instead (a gait-timed push, simulation/disturbance.py): armed at
each time of the grid, at the first touchdown after, at each phase 0, STEP, ... < 1 of the
robot's last step; printed is the share of the grid's times each phase is kept at, one digit a
phase (0-9: tenths, `*` all of them), so that a phase of its step the robot does not recover
from shows wherever its steps fall.
studies/LOG.md, "When a push stops a walker" and "At the ends of the ranges, in both phases",
come from here. Nothing changes on disk.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from bipedevo.assess.robustness import PUSH_TIMES, STEP_HEIGHT, Perturbation, run_perturbed
from bipedevo.interop.robot import EvolvedRobot, load_robot
from bipedevo.simulation.disturbance import step_place
from bipedevo.simulation.kept import KEPT_LINE, fraction_kept


def push_kept(
    robot: EvolvedRobot, nominal: float, impulse: float, time: float, phase: float | None = None
) -> float:
    """Distance kept (against the nominal distance, capped at 1) under one push of impulse N·s at
    time s, or with a phase armed then and coming that phase of the robot's step after its next
    touchdown."""
    p = Perturbation(f"push {impulse:+g} at {time:g} s", push=(time, impulse), push_phase=phase)
    return fraction_kept(float(run_perturbed(robot, p).distance[0]), nominal)


def scan(robot: EvolvedRobot, impulses: list[float], times: np.ndarray) -> dict[str, Any]:
    """Distance kept (against the nominal episode, capped at 1) for each impulse at each time."""
    nominal = float(run_perturbed(robot, Perturbation("nominal")).distance[0])
    kept = {f"{i:+g}": [push_kept(robot, nominal, i, float(t)) for t in times] for i in impulses}
    return {"nominal_distance": nominal, "times": [float(t) for t in times], "kept": kept}


def phase_scan(
    robot: EvolvedRobot, impulses: list[float], times: np.ndarray, phases: np.ndarray
) -> dict[str, Any]:
    """Distance kept for each impulse at each phase of the robot's step (rows) armed at each
    time (columns)."""
    nominal = float(run_perturbed(robot, Perturbation("nominal")).distance[0])
    kept = {
        f"{i:+g}": [[push_kept(robot, nominal, i, float(t), float(f)) for t in times] for f in phases]
        for i in impulses
    }
    return {
        "nominal_distance": nominal,
        "times": [float(t) for t in times],
        "phases": [float(f) for f in phases],
        "kept": kept,
    }


def step_scan(robot: EvolvedRobot, aheads: np.ndarray) -> dict[str, Any]:
    """Distance kept with the suite's floor step beginning each distance ahead (m) of the start,
    in the direction the nominal episode went (as the suite places it)."""
    nominal = run_perturbed(robot, Perturbation("nominal"))
    distance, start, end = float(nominal.distance[0]), float(nominal.com_start[0]), float(nominal.com_end[0])
    step = Perturbation(f"a {STEP_HEIGHT * 1000:g} mm step in the floor", floor_step=True)
    kept = []
    for a in aheads:
        r = run_perturbed(robot, step, 0, *step_place(start, end, float(a)))
        kept.append(fraction_kept(float(r.distance[0]), distance))
    return {"nominal_distance": distance, "aheads": [float(a) for a in aheads], "kept": {"floor step": kept}}


def shifted_share(
    times: list[float], kept: dict[str, list[float]], at: tuple[float, ...] = PUSH_TIMES
) -> float | None:
    """The share of the grid's shifts d at which every impulse is kept (>= KEPT_LINE) at every
    time of at + d: the suite's pushes moved together to a random time, the chance a robot passes
    them all. The shifts are those d that put every time of at on the grid (each time of the grid
    minus at[0]); None when there is none."""
    grid_times = np.asarray(times)

    def index(time: float) -> int | None:
        hits = np.flatnonzero(np.isclose(grid_times, time, atol=1e-9))
        return int(hits[0]) if hits.size else None

    passed = []
    for d in grid_times - at[0]:
        where = [w for w in (index(a + d) for a in at) if w is not None]
        if len(where) == len(at):  # every push time of the shift on the grid
            passed.append(all(row[w] >= KEPT_LINE for row in kept.values() for w in where))
    return float(np.mean(passed)) if passed else None


def grid(parser: argparse.ArgumentParser, name: str, start: float, stop: float, step: float) -> np.ndarray:
    if step <= 0 or stop < start or start < 0:
        parser.error(f"--{name} needs 0 <= START <= STOP and STEP > 0")
    return np.round(np.arange(start, stop + step / 2, step), 6)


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
    parser.add_argument(
        "--phases", type=float, metavar="STEP", help="push by the robot's step, at phases 0, STEP, ... < 1"
    )
    parser.add_argument("--floor-step", action="store_true", help="scan the floor step's place, not pushes")
    parser.add_argument(
        "--ahead", type=float, nargs=3, default=(0.1, 0.5, 0.025), metavar=("START", "STOP", "STEP")
    )
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    if args.floor_step:
        aheads = grid(parser, "ahead", *args.ahead)
        rows = [{"target": str(t), **step_scan(load_robot(t, args.robot), aheads)} for t in args.targets]
        where = f"a {STEP_HEIGHT * 1000:g} mm step {args.ahead[0]:g}..{args.ahead[1]:g} m ahead"
        over = "places"
    elif args.phases is not None:
        if not 0 < args.phases < 1:
            parser.error("--phases needs a STEP between 0 and 1")
        times = grid(parser, "times", *args.times)
        phases = np.round(np.arange(0.0, 1.0 - 1e-9, args.phases), 6)
        impulses = args.impulse or [0.05, -0.05]
        rows = [
            {"target": str(t), **phase_scan(load_robot(t, args.robot), impulses, times, phases)}
            for t in args.targets
        ]
    else:
        times = grid(parser, "times", *args.times)
        impulses = args.impulse or [0.05, -0.05]
        rows = [{"target": str(t), **scan(load_robot(t, args.robot), impulses, times)} for t in args.targets]
        for row in rows:
            row["shifted_share"] = shifted_share(row["times"], row["kept"])
        where, over = f"pushes at {args.times[0]:g}..{args.times[1]:g} s", "times"
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    if args.phases is not None:
        for row in rows:
            print(
                f"{row['target']} (nominal {row['nominal_distance']:.2f} m), pushes by the step, armed at "
                f"{args.times[0]:g}..{args.times[1]:g} s, phases 0..{row['phases'][-1]:g}:"
            )
            for what, table in row["kept"].items():
                shares = [float(np.mean(np.array(r) >= KEPT_LINE)) for r in table]
                digits = "".join("*" if v == 1 else str(int(v * 10)) for v in shares)
                print(
                    f"  {what:>6} N·s  {digits}  kept >= {KEPT_LINE} at {np.mean(shares):.0%} of the pushes"
                )
        return
    suite_times = " and ".join(f"{a:g}" for a in PUSH_TIMES)
    for row in rows:
        print(f"{row['target']} (nominal {row['nominal_distance']:.2f} m), {where}:")
        for what, kept in row["kept"].items():
            marks = "".join("#" if k >= KEPT_LINE else "." for k in kept)
            share = float(np.mean(np.array(kept) >= KEPT_LINE))
            label = what if over == "places" else f"{what:>6} N·s"
            print(f"  {label}  {marks}  kept >= {KEPT_LINE} at {share:.0%} of the {over}")
        if row.get("shifted_share") is not None:
            print(f"  every push at {suite_times} s + d kept at {row['shifted_share']:.2f} of the shifts")
    shares = [row["shifted_share"] for row in rows if row.get("shifted_share") is not None]
    if shares:
        expected = f"{sum(shares):.2f} of {len(shares)}"
        print(f"the suite's pushes moved together by d: {expected} robots expected to keep them all")


if __name__ == "__main__":
    main()
