"""Feet that drag: how much of their way a run's walkers' feet make within 5 mm of the floor,
beside where the robustness suite's 5 mm floor step stops them.

    python studies/tools/foot_drag.py RUN [RUN ...] [--places 8] [--json]
    python studies/tools/foot_drag.py RUN [RUN ...] --phase1 8   # phase 1's 8 farthest last walkers
    python studies/tools/foot_drag.py RUN --robot ID     # one robot's flights of each foot

For each run directory: each walker of its final front (summary.json; the whole nominal episode,
>= 4 steps) with its foot drag (assess/gait_metrics.py's foot_drag: the share of the feet's
forward travel within DRAG_HEIGHT of the floor) and at how many of `--places` places evenly over
0.1-0.5 m ahead (offset from the suite's 0.3 m, as the validation grid's) it keeps half its
distance over the suite's 5 mm step; then the foot drag of phase 1's last generation's walkers
(distinct chromosomes), which phase 2 starts from. studies/LOG.md, "Feet that drag", comes from
here. With --phase1 N, phase 1's N farthest distinct walkers of its last generation instead, each
with its foot drag and places kept, and how many walkers that generation holds (a run whose phase 2
has not finished will do). With --robot,
each time a foot of that robot leaves the floor: when, for how long, how
high its lowest point rises and how far it moves (a foot that skims forward at a millimetre or
two drags). Nothing in the run directory changes.
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path
from typing import Any

from bipedevo.assess.gait_metrics import foot_drag, foot_paths
from bipedevo.assess.robustness import Perturbation, run_perturbed
from bipedevo.assess.run_summary import finished_run, walks_whole
from bipedevo.evaluation.scenarios import FLOOR_STEP_AHEAD, offset_grid
from bipedevo.interop.robot import EvolvedRobot, from_run
from bipedevo.simulation.disturbance import step_place
from bipedevo.simulation.kept import KEPT_LINE, fraction_kept
from bipedevo.simulation.morphology import FOOT_GEOMS
from bipedevo.store import RunStore, StoreError, individual_id

STEP = Perturbation("a 5 mm step in the floor", floor_step=True)


def drag_of(robot: EvolvedRobot) -> tuple[float | None, Any]:
    """robot's foot drag, and its traced nominal episode."""
    result = robot.rollout(trace=True)
    return foot_drag(robot.model(), result, robot.sim), result


def places_kept(robot: EvolvedRobot, nominal: Any, places: int) -> int:
    """At how many of `places` places ahead robot keeps half its nominal distance over the step."""
    start, end, distance = float(nominal.com_start[0]), float(nominal.com_end[0]), float(nominal.distance[0])
    kept = 0
    for ahead in offset_grid(*FLOOR_STEP_AHEAD, places):
        r = run_perturbed(robot, STEP, 0, *step_place(start, end, float(ahead)))
        kept += fraction_kept(float(r.distance[0]), distance) >= KEPT_LINE
    return kept


def phase1_walkers(run_dir: Path) -> list[str] | None:
    """The distinct chromosomes of phase 1's last generation that walk their whole episode,
    farthest first (by the recorded distance: with `phase1_floor_steps`, the mean over phase 1's
    episodes); None where run_dir holds no phase 1 (phase2_again.py's runs: theirs is the source
    run's)."""
    store = RunStore(run_dir, readonly=True)  # a missing or damaged run: a StoreError that names it
    try:
        (last,) = store.query("SELECT MAX(generation) FROM individuals WHERE phase = 1")[0]
        rows = store.query(
            "SELECT generation, idx, genome, n_steps, status FROM individuals "
            "WHERE phase = 1 AND generation = ? ORDER BY distance DESC, idx",
            (last,),
        )
    finally:
        store.close()
    if last is None:
        return None
    seen: set[str] = set()
    out = []
    for generation, idx, chromosome, n_steps, status in rows:
        if walks_whole(n_steps, status) and chromosome not in seen:
            seen.add(chromosome)
            out.append(f"1:{generation}:{idx}")
    return out


def walker_row(run_dir: Path, robot_id: str, places: int) -> dict[str, Any]:
    """One walker of run_dir: its nominal distance, foot drag and places kept over the step."""
    robot = from_run(run_dir, robot_id)
    drag, nominal = drag_of(robot)
    return {
        "robot": robot_id,
        "distance": float(nominal.distance[0]),
        "foot_drag": drag,
        "places_kept": places_kept(robot, nominal, places),
    }


def foot_drag_of_run(run_dir: Path, places: int) -> dict[str, Any]:
    _, summary = finished_run(run_dir)
    members = [
        walker_row(run_dir, individual_id(m), places)
        for m in summary["front"]
        if walks_whole(m["n_steps"], m["status"])
    ]
    walkers = phase1_walkers(run_dir)
    drags = [drag_of(from_run(run_dir, r))[0] for r in walkers or []]
    phase1 = [d for d in drags if d is not None]  # a walker travels, so its share is defined
    return {
        "run": str(run_dir),
        "places": places,
        "front_walkers": members,
        "phase1_in_run": walkers is not None,
        "phase1_walkers": len(phase1),
        "phase1_foot_drag": {
            "min": min(phase1, default=None),
            "median": statistics.median(phase1) if phase1 else None,
            "max": max(phase1, default=None),
        },
    }


def flights(robot: EvolvedRobot) -> list[dict[str, Any]]:
    """Each time a foot of robot's nominal episode is off the floor: which foot, when it left,
    for how long, the highest its lowest point rose and how far it moved forward (m)."""
    result = robot.rollout(trace=True)
    assert result.trace is not None
    dt = robot.sim.control_dt
    x, height = foot_paths(robot.model(), result, robot.sim)
    steps_run = len(x)
    direction = 1.0 if result.com_end[0] >= result.com_start[0] else -1.0
    contact = result.trace.foot_contact[0, :steps_run]
    out = []
    for j, name in enumerate(FOOT_GEOMS):
        k = 0
        while k < steps_run:
            if contact[k, j]:
                k += 1
                continue
            first = k
            while k < steps_run and not contact[k, j]:
                k += 1
            last = min(k, steps_run - 1)
            out.append(
                {
                    "foot": name,
                    "time": first * dt,
                    "duration": (k - first) * dt,
                    "peak": float(height[first:k, j].max()),
                    "forward": float(direction * (x[last, j] - x[first, j])),
                }
            )
    return sorted(out, key=lambda f: f["time"])


def phase1_of_run(run_dir: Path, count: int, places: int) -> dict[str, Any]:
    """Phase 1's `count` farthest distinct walkers of its last generation: each one's nominal
    distance, foot drag and places kept over the step; and how many walkers that generation holds
    (the count studies/LOG.md gives beside a sweep's phase 1)."""
    every = phase1_walkers(run_dir) or []
    walkers = [walker_row(run_dir, robot_id, places) for robot_id in every[:count]]
    return {"run": str(run_dir), "places": places, "walkers_in_all": len(every), "phase1_walkers": walkers}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--places", type=int, default=8, help="floor-step places over 0.1-0.5 m ahead")
    parser.add_argument("--robot", help="one robot's flights of each foot (PHASE:GENERATION:IDX)")
    parser.add_argument("--phase1", type=int, default=0, help="phase 1's N farthest last walkers instead")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    if args.places < 1:
        parser.error(f"--places {args.places}: at least one place")
    if args.robot:
        if len(args.runs) != 1:
            parser.error("--robot takes one run directory")
        found = flights(from_run(args.runs[0], args.robot))
        if args.json:
            print(json.dumps(found, indent=2))
            return
        for f in found:
            print(
                f"{f['foot']:>10} off at {f['time']:.3f} s for {f['duration'] * 1000:3.0f} ms: up to "
                f"{f['peak'] * 1000:5.1f} mm, {f['forward'] * 100:+5.1f} cm"
            )
        return
    try:
        if args.phase1:
            results = [phase1_of_run(r, args.phase1, args.places) for r in args.runs]
        else:
            results = [foot_drag_of_run(r, args.places) for r in args.runs]
    except StoreError as exc:
        raise SystemExit(str(exc)) from None
    if args.json:
        print(json.dumps(results, indent=2))
        return
    for res in results:
        if args.phase1:
            print(
                f"{res['run']}: phase 1's {len(res['phase1_walkers'])} farthest last walkers "
                f"(of {res['walkers_in_all']})"
            )
        elif res["phase1_in_run"]:
            p1 = res["phase1_foot_drag"]
            spread = (
                "-" if p1["median"] is None else f"{p1['min']:.2f} / {p1['median']:.2f} / {p1['max']:.2f}"
            )
            print(
                f"{res['run']}: phase 1's last {res['phase1_walkers']} walkers drag "
                f"(min / median / max) {spread}"
            )
        else:
            print(f"{res['run']}: no phase 1 in this run directory (phase 2 computed from another run's)")
        for m in res["phase1_walkers"] if args.phase1 else res["front_walkers"]:
            print(
                f"  {m['robot']}: {m['distance']:.2f} m, foot drag {m['foot_drag']:.2f}, "
                f"the step kept at {m['places_kept']} of {res['places']} places"
            )


if __name__ == "__main__":
    main()
