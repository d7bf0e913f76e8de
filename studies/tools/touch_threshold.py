"""An evolved oscillator robot's suite with a touch threshold on its phase reset, against its own.

    python studies/tools/touch_threshold.py TARGET [TARGET ...] [--threshold 0.05] [--noise-seeds 5] [--json]

TARGET is what `bipedevo robustness` takes (a run directory, its preferred robot, or an export
directory). The oscillator's phase reset reads a foot as landed when its force is above
`controller.oscillator.touch_threshold` body weights, 0 in every run so far: the suite's sensor
noise (0.01 body weights on an unloaded foot) then reads as touchdowns at random. For each
target: the suite (bipedevo robustness) as the robot was evolved and again with the threshold,
the same genes, and the sensor-noise perturbation's distance kept over `--noise-seeds` noise
draws each way. studies/LOG.md, "The oscillator under the same evaluation", comes from here.
Nothing on disk changes.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from typing import Any

from bipedevo.assess.robustness import assess, below_line, run_perturbed, suite
from bipedevo.controllers import make_controller
from bipedevo.interop.robot import EvolvedRobot, load_robot
from bipedevo.simulation.kept import fraction_kept


def with_threshold(robot: EvolvedRobot, threshold: float) -> EvolvedRobot:
    """robot with its oscillator's touch threshold set to threshold, genes and body unchanged."""
    cfg = robot.config
    if cfg.controller.kind != "oscillator" or not cfg.controller.oscillator.phase_reset:
        raise SystemExit(f"{robot.name}: the touch threshold belongs to the oscillator's phase reset")
    oscillator = dataclasses.replace(cfg.controller.oscillator, touch_threshold=threshold)
    controller_cfg = dataclasses.replace(cfg.controller, oscillator=oscillator)
    return dataclasses.replace(
        robot,
        config=dataclasses.replace(cfg, controller=controller_cfg),
        controller=make_controller(controller_cfg, robot.morph),
    )


def noise_kept(robot: EvolvedRobot, nominal: float, seeds: int) -> list[float]:
    """The suite's sensor-noise perturbation's distance kept (against the nominal distance) under
    each of `seeds` noise draws."""
    noise = next(p for p in suite(robot.morph.model) if p.noise)
    return [fraction_kept(float(run_perturbed(robot, noise, s).distance[0]), nominal) for s in range(seeds)]


def compare(robot: EvolvedRobot, threshold: float, seeds: int) -> dict[str, Any]:
    out: dict[str, Any] = {"robot": robot.name}
    for label, r in (("evolved", robot), (f"threshold {threshold:g}", with_threshold(robot, threshold))):
        result = assess(r)
        out[label] = {
            "nominal": result["nominal"],
            "score": result["score"],
            "worst": result["worst"],
            "below_half": below_line(result),
            "noise_kept": noise_kept(r, result["nominal"]["distance"], seeds),
        }
    return out


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("targets", nargs="+")
    parser.add_argument("--threshold", type=float, default=0.05, help="body weights (default 0.05)")
    parser.add_argument("--noise-seeds", type=int, default=5, help="noise draws for the noise perturbation")
    parser.add_argument("--json", action="store_true", help="print one JSON list")
    args = parser.parse_args()
    rows = [compare(load_robot(t), args.threshold, args.noise_seeds) for t in args.targets]
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    for row in rows:
        print(row["robot"])
        for label, r in row.items():
            if label == "robot":
                continue
            n = r["nominal"]
            print(
                f"  {label}: {n['steps']} steps, {n['distance']:.2f} m, score {r['score']:.2f}, "
                f"worst {r['worst']:.2f}, below 0.5: {r['below_half'] or 'none'}; "
                f"noise kept {[round(k, 2) for k in r['noise_kept']]}"
            )


if __name__ == "__main__":
    main()
