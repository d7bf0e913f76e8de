"""How deep a robot's feet go into the floor during its episode, at every physics step.

    python studies/tools/deepest_landing.py TARGET [TARGET ...] [--robot PHASE:GENERATION:IDX] [--json]

TARGET: a run directory (its preferred robot, or the --robot one), an export folder or `example`. The episode
runs in the NumPy loop (the reference) with each control period's physics steps taken one at
a time, so that the deepest instant of a landing is seen, not only the control steps; the
episode's distance and steps are printed beside it to show it is the robot's own episode.
studies/LOG.md's "deepest landing" column comes from here.
"""

from __future__ import annotations

import argparse
import json

from bipedevo.interop.robot import load_robot
from landing import episode_depth


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("targets", nargs="+")
    parser.add_argument("--robot", help="an individual of the run(s) instead of the preferred robot")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    rows = [episode_depth(load_robot(t, args.robot)) for t in args.targets]
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    for row in rows:
        print(
            f"{row['robot']}: deepest landing {1000 * row['deepest_landing_m']:.3f} mm "
            f"({row['steps']} steps, {row['distance_m']:.3f} m, {row['end_time_s']:.2f} s)"
        )


if __name__ == "__main__":
    main()
