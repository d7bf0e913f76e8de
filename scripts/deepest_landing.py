"""How deep a robot's feet go into the floor during its episode, at every physics step.

    python scripts/deepest_landing.py TARGET [TARGET ...] [--json]

TARGET: a run directory (its preferred robot), an export folder or `example`. The episode
runs in the NumPy loop (the reference) with each control period's physics steps taken one at
a time, so that the deepest instant of a landing is seen, not only the control steps; the
episode's distance and steps are printed beside it to show it is the robot's own episode.
docs/results.md's "deepest landing" column comes from here.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

import numpy as np

from bipedevo.interop.robot import load_robot


class _PerStep:
    """The batch, stepped one physics step at a time, recording the feet's depth in the floor."""

    def __init__(self, batch: Any, foot_z: Any, reach: np.ndarray):
        self._batch, self._foot_z, self._reach = batch, foot_z, reach
        self.deepest = 0.0

    def step(self, ids: Any, nstep: int = 1) -> None:
        for _ in range(nstep):
            self._batch.step(ids, nstep=1)
            self.deepest = max(self.deepest, float(np.max(self._reach - self._foot_z())))

    def __getattr__(self, name: str) -> Any:
        return getattr(self._batch, name)


def deepest_landing(target: str) -> dict[str, Any]:
    robot = load_robot(target)
    stepper = robot.stepper()
    out = stepper.out
    per_step = _PerStep(stepper.b, lambda: out.geom_xpos[0, out.foot_ids, 2], out.foot_reach[0])
    stepper.b = per_step  # type: ignore[assignment]
    state = robot.controller_state
    for _ in range(robot.sim.control_steps):
        torque, state = robot.act(stepper.observation(), state)
        if not stepper.step(torque):
            break
    result = stepper.result()
    return {
        "robot": robot.name,
        "deepest_landing_mm": round(1000 * per_step.deepest, 3),
        "distance_m": float(result.distance[0]),
        "steps": len(result.step_lengths[0]),
        "end_time_s": float(result.end_time[0]),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("targets", nargs="+")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    rows = [deepest_landing(t) for t in args.targets]
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    for row in rows:
        print(
            f"{row['robot']}: deepest landing {row['deepest_landing_mm']:.3f} mm "
            f"({row['steps']} steps, {row['distance_m']:.3f} m, {row['end_time_s']:.2f} s)"
        )


if __name__ == "__main__":
    main()
