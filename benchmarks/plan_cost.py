"""What a robustness plan costs: one generation of a finished run, evaluated under the run's
plan and under the paper's one nominal episode, interleaved, as a ratio measured in one process.

    python benchmarks/plan_cost.py RUN_DIR [--phase 1] [--generation G] [--repeats 3]

The robots are the run's own (its last generation of the phase unless --generation names one),
so the episodes end where the run's did: random robots fall in a few hundred milliseconds and
would measure start-up, not walking. The ratio is plan / nominal wall time; a run made under
"timestep-v1" measures about 3: a second episode at half the step is twice the physics.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import time

import numpy as np

from bipedevo import genome
from bipedevo.evaluation import plan
from bipedevo.evaluation.evaluators import LocalEvaluator
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.store import RunStore


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run")
    parser.add_argument("--phase", type=int, default=1, choices=(1, 2))
    parser.add_argument("--generation", type=int, default=None)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    store = RunStore(args.run, readonly=True)
    try:
        config = store.load_config()
        last = store.query("SELECT MAX(generation) AS g FROM individuals WHERE phase = ?", (args.phase,))
        generation = last[0]["g"] if args.generation is None else args.generation
        rows = store.query(
            "SELECT genome FROM individuals WHERE phase = ? AND generation = ? ORDER BY idx",
            (args.phase, generation),
        )
    finally:
        store.close()
    if not rows:
        raise SystemExit(f"{args.run}: no robots in phase {args.phase}, generation {generation}")
    if config.robustness.plan == "nominal":
        raise SystemExit(f"{args.run}: made under the nominal plan; there is no other plan to measure")
    total = Blueprint(config).layout.total_bits
    bits = np.stack([genome.from_hex(r["genome"], total) for r in rows])
    nominal = dataclasses.replace(config, robustness=dataclasses.replace(config.robustness, plan="nominal"))
    plans = {
        "nominal": (nominal, plan.episodes(nominal, args.phase, generation)),
        config.robustness.plan: (config, plan.episodes(config, args.phase, generation)),
    }
    evaluator = LocalEvaluator(config, workers=0)
    times: dict[str, list[float]] = {name: [] for name in plans}
    for _ in range(args.repeats + 1):  # the first round compiles and warms up, and is dropped
        for name, (cfg, episodes) in plans.items():
            t0 = time.perf_counter()
            evaluator.evaluate(bits, cfg, episodes)
            times[name].append(time.perf_counter() - t0)
    med = {name: statistics.median(t[1:]) for name, t in times.items()}
    print(
        json.dumps(
            {
                "run": str(args.run),
                "phase": args.phase,
                "generation": generation,
                "robots": len(bits),
                "seconds": med,
                "plan_over_nominal": med[config.robustness.plan] / med["nominal"],
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
