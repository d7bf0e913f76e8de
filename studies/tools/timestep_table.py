"""Issue 59's integrator table from a sweep's robustness files: per seed, the preferred robot's
nominal episode and what it keeps at 1/2 and 1/4 of the physics timestep.

    python studies/tools/timestep_table.py SWEEP_DIR

SWEEP_DIR holds robustness-S.json, each written by `bipedevo robustness SWEEP_DIR/seed-S --json`.
Three readings of "keeps its walk at 1/2 and 1/4 of the step": at least 90 % of the distance; at
least 90 % of the distance and of the steps; every step (the issue's words).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

HALVES = ("timestep 1/2", "timestep 1/4")
KEPT = 0.9  # issue 59's target: the share of the distance and of the steps kept at each


def halves(suite: dict[str, Any]) -> list[dict[str, Any]]:
    """A `bipedevo robustness --json` document's rows at 1/2 and 1/4 of the timestep, in HALVES'
    order."""
    by_name = {p["name"]: p for p in suite["perturbations"]}
    return [by_name[name] for name in HALVES]


def keeps(kept: list[dict[str, Any]]) -> bool:
    """The walk is kept at each of these episodes: >= KEPT of the distance and of the steps (each a
    suite row, or any dict of `distance_kept` and `steps_kept`)."""
    return all(p["distance_kept"] >= KEPT and p["steps_kept"] >= KEPT for p in kept)


def _cell(p: dict[str, Any]) -> str:
    ending = "" if p["status"] == "time_limit" else f", {p['status']} at {p['end_time']:.2f} s"
    return f"{p['distance_kept']:.2f}, {p['steps_kept']:.2f}{ending}"


def rows(folder: Path) -> list[list[str]]:
    out = []
    for path in sorted(folder.glob("robustness-*.json"), key=lambda p: int(p.stem.split("-")[1])):
        data = json.loads(path.read_text("utf-8"))
        nominal = data["nominal"]
        kept = halves(data)
        distance = all(p["distance_kept"] >= KEPT for p in kept)
        steps = keeps(kept)
        every = distance and all(p["steps_kept"] >= 1.0 for p in kept)
        out.append(
            [
                path.stem.split("-")[1],
                f"{nominal['steps']}, {nominal['distance']:.2f} m"
                + ("" if nominal["status"] == "time_limit" else f" ({nominal['status']})"),
                *map(_cell, kept),
                *("yes" if ok else "no" for ok in (distance, steps, every)),
            ]
        )
    return out


def main(folder: str) -> None:
    head = [
        "seed",
        "preferred: steps, distance",
        "½: distance, steps kept",
        "¼: distance, steps kept",
        "≥ 90 % of the distance",
        "and ≥ 90 % of the steps",
        "and every step",
    ]
    table = rows(Path(folder))
    if not table:
        raise SystemExit(f"{folder}: no robustness-S.json files (bipedevo robustness DIR/seed-S --json)")
    print("| " + " | ".join(head) + " |")
    print("|" + " --- |" * len(head))
    for row in table:
        print("| " + " | ".join(row) + " |")
    for i, name in enumerate(head[4:], start=4):
        print(f"{name}: {sum(r[i] == 'yes' for r in table)} of {len(table)}")


if __name__ == "__main__":
    main(sys.argv[1])
