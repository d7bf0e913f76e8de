"""Rollout throughput with each controller in the loop, as a ratio against the engine alone.

    python benchmarks/bench_rollout.py [--nsim 200] [--seconds 1] [--repeats 5]

Both figures of a ratio are measured in the same run, interleaved (bipedevo.bench.rollout),
because the machines are shared and noisy; compare ratios, not raw rates.
"""

from __future__ import annotations

import argparse
import json

from bipedevo.bench.rollout import bench
from bipedevo.config import SimConfig


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--nsim", type=int, default=200)
    p.add_argument("--seconds", type=float, default=1.0)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--control-dt", type=float, nargs="*", default=[0.005, 0.002, 0.001])
    args = p.parse_args()
    for control_dt in args.control_dt:
        for controller in ("sinusoid", "network", "oscillator"):
            r = bench(
                controller,
                args.nsim,
                args.seconds,
                repeats=args.repeats,  # type: ignore[arg-type]
                sim=SimConfig(control_dt=control_dt),
            )
            print(
                json.dumps(
                    {
                        k: r[k]
                        for k in (
                            "controller",
                            "control_dt",
                            "nsim",
                            "threads",
                            "robot_steps_per_s",
                            "raw_robot_steps_per_s",
                            "ratio",
                            "identical_physics",
                        )
                    }
                )
            )


if __name__ == "__main__":
    main()
