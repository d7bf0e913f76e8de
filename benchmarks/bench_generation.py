"""Evaluations per second of one generation: the local evaluator against Ray, in the same run.

python benchmarks/bench_generation.py [--nsim 200] [--seconds 1]
"""

from __future__ import annotations

import argparse
import json

from bipedevo.evaluation.ray_evaluator import bench_evaluators


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--nsim", type=int, default=200)
    p.add_argument("--seconds", type=float, default=1.0)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--ray-address", default="")
    args = p.parse_args()
    for controller in ("network", "oscillator"):
        print(
            json.dumps(
                bench_evaluators(controller, args.nsim, args.seconds, 0, args.repeats, args.ray_address)
            )
        )


if __name__ == "__main__":
    main()
