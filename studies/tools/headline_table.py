"""docs/results.md's headline table of one experiment from a finished sweep: per seed, phase 1's
best, the preferred robot's own episode and objectives, its robustness score, what it keeps at
1/2 and 1/4 of the physics timestep, and whether it walks and keeps its walk there.

    python studies/tools/headline_table.py SWEEP_DIR

SWEEP_DIR is a `bipedevo sweep --out` folder: seed-S/summary.json for each seed, and beside them
robustness-S.json, each written by `bipedevo robustness SWEEP_DIR/seed-S --json`. A robot
**walks** (docs/results.md, report.html.walks) with at least 8 alternating steps, the whole
episode and at least 1 m; it **keeps its walk** when at 1/2 and 1/4 of the step it keeps at least
90 % of its distance and of its steps (issue 59's target as docs/robustness.md reads it).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from bipedevo.assess.run_summary import episode_distance
from bipedevo.report.html import walks as walks_rule
from timestep_table import halves, keeps

HEAD = (
    "seed",
    "phase-1 best: steps, f_distance",
    "preferred: steps",
    "distance",
    "speed",
    "f_efficiency",
    "f_movability",
    "shank",
    "robustness",
    "½, ¼: distance kept",
    "½, ¼: steps kept",
    "walks",
    "keeps its walk",
)


def _seeds(folder: Path) -> list[int]:
    found = sorted(int(p.name.split("-")[1]) for p in folder.glob("seed-*") if p.is_dir())
    if not found:
        raise SystemExit(f"{folder}: no seed-S folders (a `bipedevo sweep --out` folder)")
    return found


def _read(path: Path, how: str) -> dict[str, Any]:
    try:
        data: dict[str, Any] = json.loads(path.read_text("utf-8"))
    except FileNotFoundError:
        raise SystemExit(f"{path}: missing ({how})") from None
    except json.JSONDecodeError as exc:
        raise SystemExit(f"{path}: not JSON ({exc.msg}); write it again ({how})") from None
    return data


def row(folder: Path, seed: int) -> dict[str, Any]:
    """One seed's numbers, before formatting (what the test checks)."""
    summary = _read(folder / f"seed-{seed}" / "summary.json", "the run has not finished")
    suite = _read(folder / f"robustness-{seed}.json", f"bipedevo robustness {folder}/seed-{seed} --json")
    pref, best = summary.get("preferred"), summary.get("phase1_best") or {}
    if not pref:
        raise SystemExit(f"{folder}/seed-{seed}: no preferred robot (phase 2 has not finished)")
    nominal = suite["nominal"]
    kept = halves(suite)
    own = episode_distance(summary)
    walks = walks_rule(
        {"status": nominal["status"], "n_steps": nominal["steps"], "distance": nominal["distance"]}
    )
    return {
        "seed": seed,
        "phase1_best": (best.get("n_steps"), best.get("distance"), best.get("status")),
        "steps": nominal["steps"],
        "distance": own,
        "speed": None if own is None else own / pref["sim_time"],
        "efficiency": pref["efficiency"],
        "movability": pref["movability"],
        "shank": pref["shank_length"],
        "robustness": suite["score"],
        "distance_kept": [p["distance_kept"] for p in kept],
        "steps_kept": [p["steps_kept"] for p in kept],
        "halves_status": [p["status"] for p in kept],
        "walks": walks,
        "keeps": walks and keeps(kept),
    }


def _cells(r: dict[str, Any]) -> list[str]:
    steps, distance, status = r["phase1_best"]
    fell = "" if status == "time_limit" else f" ({status})"
    return [
        str(r["seed"]),
        f"{steps} steps, {distance:.2f} m{fell}",
        str(r["steps"]),
        f"{r['distance']:.2f} m",
        f"{r['speed']:.2f} m/s",
        f"{r['efficiency']:.2f}",
        f"{r['movability']:.2f}",
        f"{r['shank']:.3f} m",
        f"{r['robustness']:.2f}",
        ", ".join(f"{v:.2f}" for v in r["distance_kept"]),
        ", ".join(f"{v:.2f}" for v in r["steps_kept"]),
        "yes" if r["walks"] else "no",
        "yes" if r["keeps"] else "no",
    ]


def main(folder: str) -> None:
    path = Path(folder)
    table = [row(path, seed) for seed in _seeds(path)]
    print("| " + " | ".join(HEAD) + " |")
    print("|" + " --- |" * len(HEAD))
    for r in table:
        print("| " + " | ".join(_cells(r)) + " |")
    n = len(table)
    print(
        f"\nwalks: {sum(r['walks'] for r in table)} of {n}; keeps its walk at ½ and ¼: "
        f"{sum(r['keeps'] for r in table)} of {n}"
    )


if __name__ == "__main__":
    main(sys.argv[1])
