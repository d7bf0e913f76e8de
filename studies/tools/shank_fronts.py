"""Where a run's preferred shank comes from: its final front's walkers, their shanks, and how the
shank goes with eq. 6's f_movability, the preferred robot's criterion (Sec. III).

    python studies/tools/shank_fronts.py RUN [RUN ...] [--timestep] [--json]

For each run directory, the final front's members that walk by the reports' rule (the whole
episode, >= 8 steps, >= 1 m; from summary.json, so under a plan of several episodes from the
combined objectives): how many, their shanks' quartiles, the preferred robot's shank, and the
Pearson correlation of the shank with f_movability and with the number of steps. With --timestep,
every front member's own episode is run again at 1, 1/2 and 1/4 of the physics timestep, and the
walkers of all the runs are counted by shank band: how many keep their walk at 1/2 and 1/4 (walk
there, and keep >= 90 % of the distance and of the steps: timestep_table's rule). studies/LOG.md,
"Where the preferred shanks come from", comes from here. Nothing in the run directory changes.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from bipedevo.assess.robustness import Perturbation, run_perturbed
from bipedevo.assess.run_summary import finished_run
from bipedevo.interop.robot import from_run
from bipedevo.report.html import walks
from bipedevo.simulation.kept import fraction_kept
from bipedevo.simulation.status import Status
from bipedevo.store import StoreError, individual_id
from timestep_table import keeps

BANDS: tuple[tuple[float, float | None], ...] = ((0.0, 0.06), (0.06, 0.09), (0.09, 0.15), (0.15, None))  # m


def _rho(a: list[float], b: list[float]) -> float | None:
    """Pearson's r, or None where either side does not vary (or there are fewer than 3)."""
    if len(a) < 3 or np.std(a) == 0 or np.std(b) == 0:
        return None
    return float(np.corrcoef(a, b)[0, 1])


def front_row(run_dir: Path) -> dict[str, Any]:
    """One run's front walkers: their shanks and the correlations with f_movability and steps."""
    _, summary = finished_run(run_dir)
    walkers = [m for m in summary["front"] if walks(m)]
    shanks = [float(m["shank_length"]) for m in walkers]
    return {
        "run": str(run_dir),
        "front": len(summary["front"]),
        "walkers": len(walkers),
        "quartiles": [float(q) for q in np.quantile(shanks, (0.0, 0.25, 0.5, 0.75, 1.0))] if shanks else None,
        "preferred": float(summary["preferred"]["shank_length"]),
        "rho_movability": _rho(shanks, [float(m["movability"]) for m in walkers]),
        "rho_steps": _rho(shanks, [float(m["n_steps"]) for m in walkers]),
    }


def _episode(robot: Any, divisor: int) -> dict[str, Any]:
    r = run_perturbed(robot, Perturbation(f"timestep 1/{divisor}", timestep_divisor=divisor))
    return {
        "status": Status(int(r.status[0])).label,
        "n_steps": len(r.step_lengths[0]),
        "distance": float(r.distance[0]),
    }


def kept(nominal: dict[str, Any], other: dict[str, Any]) -> dict[str, float]:
    """What other keeps of nominal's distance and steps, as a suite row gives them."""
    return {
        "distance_kept": fraction_kept(other["distance"], nominal["distance"]),
        "steps_kept": fraction_kept(other["n_steps"], nominal["n_steps"]),
    }


def keeps_walk(nominal: dict[str, Any], others: list[dict[str, Any]]) -> bool:
    """Each of others keeps nominal's walk: walks too, and keeps what timestep_table's rule asks."""
    return all(walks(o) for o in others) and keeps([kept(nominal, o) for o in others])


def timestep_members(run_dir: Path) -> list[dict[str, Any]]:
    """Every front member's own episode at 1, 1/2 and 1/4 of the timestep, with its shank."""
    out = []
    for member in finished_run(run_dir)[1]["front"]:
        robot = from_run(run_dir, individual_id(member))
        nominal, *halves = (_episode(robot, d) for d in (1, 2, 4))
        walker = walks(nominal)
        out.append(
            {
                "shank": float(member["shank_length"]),
                "walks": walker,
                "keeps": walker and keeps_walk(nominal, halves),
            }
        )
    return out


def band_rows(members: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The walkers by shank band: how many, and how many keep their walk at 1/2 and 1/4."""
    rows = []
    for low, high in BANDS:
        inside = [
            m for m in members if m["walks"] and low <= m["shank"] and (high is None or m["shank"] < high)
        ]
        rows.append({"band": [low, high], "walkers": len(inside), "keep": sum(m["keeps"] for m in inside)})
    return rows


def _fmt(value: float | None) -> str:
    return "–" if value is None else f"{value:+.2f}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--timestep", action="store_true", help="rerun each front member at 1/2, 1/4")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    try:
        fronts = [front_row(r) for r in args.runs]
        bands = band_rows([m for r in args.runs for m in timestep_members(r)]) if args.timestep else None
    except StoreError as error:
        parser.exit(1, f"shank_fronts: error: {error}\n")
    if args.json:
        print(json.dumps({"fronts": fronts, "bands": bands}, indent=2))
        return 0
    print(
        "| run | front walkers | shank: min, quartiles, max (m) | preferred "
        "| ρ(shank, f_movability) | ρ(shank, steps) |"
    )
    print("| --- | --- | --- | --- | --- | --- |")
    for f in fronts:
        q = "–" if f["quartiles"] is None else ", ".join(f"{v:.3f}" for v in f["quartiles"])
        print(
            f"| {f['run']} | {f['walkers']} of {f['front']} | {q} | {f['preferred']:.3f} m "
            f"| {_fmt(f['rho_movability'])} | {_fmt(f['rho_steps'])} |"
        )
    if bands is not None:
        print("\n| shank | front walkers | keep their walk at ½ and ¼ |")
        print("| --- | --- | --- |")
        for b in bands:
            low, high = b["band"]
            name = f"≥ {low:.2f} m" if high is None else f"{low:.2f}–{high:.2f} m"
            share = f" ({b['keep'] / b['walkers']:.0%})" if b["walkers"] else ""
            print(f"| {name} | {b['walkers']} | {b['keep']}{share} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
