"""The reference walker (examples/feedback_walker_c.py, its constants fixed) on bodies that differ
from the default model C in one body gene, 10 s each: docs/bodies.md's table of why the three
genes matter (steps, m forward, m sideways; a fall's time).

Run: python studies/tools/model_c_gene_range.py
"""

from __future__ import annotations

import dataclasses
import runpy
from pathlib import Path

import numpy as np

from bipedevo.simulation.morphology import Morphology

WALKER = runpy.run_path(str(Path(__file__).parents[2] / "examples" / "feedback_walker_c.py"))
GENES = {
    "hip width": ("hip_width", np.linspace(0.06, 0.12, 5)),
    "foot length": ("foot_length", np.linspace(0.08, 0.16, 5)),
    "shank": ("shank_length", np.linspace(0.056, 0.224, 5)),
}


def cells(morph: Morphology) -> str:
    r = WALKER["episode"](morph, WALKER["CONSTANTS"], WALKER["CONFIG"].sim)
    cells = f"{len(r.step_lengths[0])}, {r.com_end[0] - r.com_start[0]:.2f}, {r.lateral[0]:+.2f}"
    if r.reason[0] == "episode time limit":
        return cells
    return f"fell at {r.end_time[0]:.1f} s ({cells})"


def main() -> None:
    config = WALKER["CONFIG"]
    middle = Morphology.from_config(config.body, config.body.dimensions.leg_length * 0.5)
    print("| gene | low end | | middle | | high end |")
    print("| --- | --- | --- | --- | --- | --- |")
    for label, (field, values) in GENES.items():
        row = [cells(dataclasses.replace(middle, **{field: float(v)})) for v in values]
        ends = " / ".join(f"{v:g}" for v in values)
        print(f"| {label} {ends} m | " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
