"""What the network's foot placement path (controller.network.placement) does to robots that
evolved without it: the suite's four full pushes, with a grid of gains added afterwards.

    python studies/tools/placement_probe.py TARGET [TARGET ...] [--gains G ...] [--json]

TARGET is a run directory (its preferred robot) or an export folder of a network robot that has
no placement path. For every pair (g_d, g_v) of the grid (--gains, default -0.4 ... 0.4) the
robot gets the path with those gains and nothing else changed, and is re-simulated nominally and
under the suite's full pushes, forward and backward at 1 s and 2 s. A pair counts where the
robot still walks its nominal episode whole (>= 8 alternating steps); it keeps a push where it
keeps at least half its nominal distance, the suite's line.

This reads the held-out suite's own pushes, so it is a probe of the mechanism (can two gains
change how a gait takes a push?), never a way to choose a robot: studies/LOG.md, "Foot
placement in the network", says what it found and what evolution with the path then did.
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import json
from typing import Any

import numpy as np

from bipedevo.assess.robustness import Perturbation, run_perturbed, suite
from bipedevo.controllers.network import MirroredNetwork
from bipedevo.interop.robot import EvolvedRobot, load_robot
from bipedevo.simulation.kept import KEPT_LINE, fraction_kept
from bipedevo.simulation.status import Status

GAINS = (-0.4, -0.2, -0.1, -0.05, 0.0, 0.05, 0.1, 0.2, 0.4)
# the suite's full pushes (its strongest impulse, both ways, at both times); the pushes are the
# same for both bodies
_IMPULSES = [(p, abs(p.push[1])) for p in suite("A") if p.push is not None]
PUSHES = tuple(p for p, impulse in _IMPULSES if impulse == max(i for _, i in _IMPULSES))
MIN_STEPS = 8


def with_placement(robot: EvolvedRobot, g_d: float, g_v: float) -> EvolvedRobot:
    """robot with the placement path at gains (g_d, g_v) and nothing else changed."""
    if robot.controller.kind != "network" or robot.params.placement is not None:
        raise SystemExit(f"{robot.name}: a network robot without a placement path is needed")
    cfg = dataclasses.replace(robot.config.controller.network, placement=True)
    params = dataclasses.replace(robot.params, placement=np.array([[g_d, g_v]], float))
    return dataclasses.replace(robot, controller=MirroredNetwork(cfg, robot.morph), params=params)


def probe(robot: EvolvedRobot, gains: tuple[float, ...] = GAINS) -> list[dict[str, Any]]:
    """One row per gain pair: the nominal walk and what each full push keeps."""
    rows = []
    for g_d, g_v in itertools.product(gains, gains):
        placed = with_placement(robot, g_d, g_v)
        nominal = run_perturbed(placed, Perturbation("nominal"))
        distance, steps = float(nominal.distance[0]), len(nominal.step_lengths[0])
        walks = int(nominal.status[0]) == int(Status.TIME_LIMIT) and steps >= MIN_STEPS
        kept = [fraction_kept(float(run_perturbed(placed, p).distance[0]), distance) for p in PUSHES]
        rows.append(
            {
                "g_d": g_d,
                "g_v": g_v,
                "distance": distance,
                "steps": steps,
                "walks": walks,
                "kept": dict(zip((p.name for p in PUSHES), kept, strict=True)),
                "pushes_kept": sum(k >= KEPT_LINE for k in kept),
            }
        )
    return rows


def main() -> None:
    raw = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=raw)
    parser.add_argument("targets", nargs="+")
    parser.add_argument("--gains", nargs="+", type=float, default=list(GAINS))
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    out = {}
    for target in args.targets:
        robot = load_robot(target)
        rows = probe(robot, tuple(args.gains))
        # gains (0, 0) add exactly nothing: the robot as it evolved (tests/test_scripts.py); run
        # on its own only where the grid does not hold it
        zero = [r for r in rows if r["g_d"] == 0.0 and r["g_v"] == 0.0]
        without = zero[0] if zero else probe(robot, (0.0,))[0]
        walking = [r for r in rows if r["walks"]]
        out[target] = {
            "without": without,
            "pairs": len(rows),
            "walking_pairs": len(walking),
            "all_four_kept": [r for r in walking if r["pushes_kept"] == len(PUSHES)],
            "rows": rows,
        }
    if args.json:
        print(json.dumps(out, indent=1))
        return
    for target, res in out.items():
        w = res["without"]
        kept_without = f"{w['pushes_kept']} of {len(PUSHES)} full pushes kept"
        print(f"{target}: without the path {kept_without}, {w['distance']:.2f} m")
        print(f"  {res['walking_pairs']} of {res['pairs']} gain pairs walk; these keep all four:")
        for r in res["all_four_kept"]:
            kept = " ".join(f"{k:.2f}" for k in r["kept"].values())
            gains = f"g_d {r['g_d']:+.2f} g_v {r['g_v']:+.2f}"
            print(f"    {gains}: {r['distance']:.2f} m, {r['steps']} steps, kept {kept}")


if __name__ == "__main__":
    main()
