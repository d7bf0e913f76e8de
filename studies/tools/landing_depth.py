"""How deep a landing foot sinks into the floor, against impact speed, timestep and contact stiffness.

    python studies/tools/landing_depth.py [--model B] [--json]

The robot stands straight and drops from a height h onto the floor (impact speed sqrt(2 g h));
each row is the deepest any foot sphere goes below the floor plane in the first 0.3 s. The
measurement behind docs/paper.md's "the floor" row: at the presets' 1 ms step the depth is set by
the step, not by the stiffness (MuJoCo finds a contact only once the foot is below the floor, and
its time constant cannot go under two steps), so a stiffer solref or solimp moves nothing.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace

from bipedevo import config as config_mod
from landing import drop_depth

HEIGHTS = (0.005, 0.02, 0.05, 0.2)  # impact at 0.31, 0.63, 0.99 and 1.98 m/s
# (name, timestep, contact time constant, solimp or None for MuJoCo's default)
FLOORS: tuple[tuple[str, float, float, list[float] | None], ...] = (
    ("presets: 1 ms step, 2 ms", 0.001, 0.002, None),
    ("1 ms step, 2 ms, solimp 0.99-0.999", 0.001, 0.002, [0.99, 0.999, 0.001, 0.5, 2.0]),
    ("0.5 ms step, 1 ms", 0.0005, 0.001, None),
    ("0.25 ms step, 0.5 ms", 0.00025, 0.0005, None),
    ("MuJoCo's soft floor: 1 ms step, 20 ms", 0.001, 0.02, None),
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--model", choices=["A", "B"], default="B")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    base = config_mod.load(preset="quick-oscillator").sim
    rows = []
    for name, timestep, timeconst, solimp in FLOORS:
        sim = replace(base, timestep=timestep, physics=replace(base.physics, contact_timeconst=timeconst))
        depths = [drop_depth(args.model, sim, h, solimp) for h in HEIGHTS]
        rows.append({"floor": name, "deepest_mm": [round(1000 * d, 3) for d in depths]})
    speeds = [round((2 * 9.81 * h) ** 0.5, 2) for h in HEIGHTS]
    if args.json:
        print(json.dumps({"model": args.model, "impact_speed_m_s": speeds, "rows": rows}, indent=2))
        return
    print(f"model {args.model}; deepest landing (mm) at impact speeds {speeds} m/s")
    for row in rows:
        print(f"  {row['floor']:40s} " + "  ".join(f"{d:6.3f}" for d in row["deepest_mm"]))


if __name__ == "__main__":
    main()
