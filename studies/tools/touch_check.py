"""What a robot's episode becomes when "only the feet touch" is checked at every physics step.

    python studies/tools/touch_check.py TARGET [TARGET ...] [--robot PHASE:GENERATION:IDX] [--json]

TARGET: a run directory (its preferred robot, or the --robot one), an export folder or `example`.
The episode runs with `sim.detection.touch_check` = "control_step" (the presets') and "physics_step", at
the run's timestep and at 1/2 and 1/4 of it, on the run's own loop; each line gives the steps,
the distance and how the episode ended. docs/paper.md ("when 'only the feet touch' is checked")
quotes it.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from typing import Any

from bipedevo.assess.robustness import Perturbation, run_perturbed
from bipedevo.interop.robot import EvolvedRobot, load_robot
from bipedevo.simulation.status import Status

CHECKS = ("control_step", "physics_step")
DIVISORS = (1, 2, 4)


def episode(robot: EvolvedRobot, check: str, divisor: int) -> dict[str, Any]:
    detection = dataclasses.replace(robot.sim.detection, touch_check=check)
    checked = dataclasses.replace(robot, sim=dataclasses.replace(robot.sim, detection=detection))
    r = run_perturbed(checked, Perturbation(f"timestep 1/{divisor}", timestep_divisor=divisor))
    return {
        "touch_check": check,
        "timestep_divisor": divisor,
        "steps": len(r.step_lengths[0]),
        "distance_m": float(r.distance[0]),
        "status": Status(int(r.status[0])).label,
        "end_time_s": float(r.end_time[0]),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("targets", nargs="+")
    parser.add_argument("--robot", help="an individual of the run(s) instead of the preferred robot")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    out = []
    for target in args.targets:
        robot = load_robot(target, args.robot)
        rows = [episode(robot, c, d) for c in CHECKS for d in DIVISORS]
        out.append({"robot": robot.name, "episodes": rows})
    if args.json:
        print(json.dumps(out, indent=2))
        return
    for item in out:
        print(item["robot"])
        for r in item["episodes"]:
            print(
                f"  {r['touch_check']:<12} timestep 1/{r['timestep_divisor']}: {r['steps']} steps, "
                f"{r['distance_m']:.2f} m, {r['status']} at {r['end_time_s']:.3f} s"
            )


if __name__ == "__main__":
    main()
