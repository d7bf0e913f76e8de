"""The robustness suite over a run's whole final front: is there a walker that passes, whichever
rule chose the preferred one?

    python studies/tools/front_robustness.py RUN [RUN ...] [--all] [--json]

For each run directory, each member of its final front (summary.json) that walks its nominal
episode whole (ran the whole episode, >= 4 alternating steps; with --all every member) under
`bipedevo robustness`'s suite: its steps, distance, score and the perturbations it keeps less
than half its distance under. Then the fewest such perturbations on the front and which members
have none. studies/LOG.md, "One perturbation per episode" (the fronts), comes from here.
Nothing in the run directory changes.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from bipedevo.assess.robustness import assess, below_line
from bipedevo.assess.run_summary import finished_run, walks_whole
from bipedevo.interop.robot import from_run
from bipedevo.simulation.kept import KEPT_LINE
from bipedevo.store import StoreError, individual_id


def suite_rows(run_dir: Path, members: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Each member (a summary.json front entry) under the suite."""
    rows = []
    for member in members:
        robot = individual_id(member)
        result = assess(from_run(run_dir, robot))
        rows.append(
            {
                "robot": robot,
                "steps": result["nominal"]["steps"],
                "distance": result["nominal"]["distance"],
                "score": result["score"],
                "below_half": below_line(result),
            }
        )
    return rows


def front_robustness(run_dir: Path, every_member: bool) -> dict[str, Any]:
    _, summary = finished_run(run_dir)
    front = summary["front"]
    members = front if every_member else [m for m in front if walks_whole(m["n_steps"], m["status"])]
    rows = suite_rows(run_dir, members)
    fewest = min((len(r["below_half"]) for r in rows), default=None)
    return {
        "run": str(run_dir),
        "front": len(front),
        "assessed": len(rows),
        "fewest_below_half": fewest,
        "none_below_half": [r["robot"] for r in rows if not r["below_half"]],
        "members": rows,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--all", action="store_true", help="every front member, not only the walkers")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    try:
        results = [front_robustness(r, args.all) for r in args.runs]
    except StoreError as exc:
        raise SystemExit(str(exc)) from None
    if args.json:
        print(json.dumps(results, indent=2))
        return
    for res in results:
        print(
            f"{res['run']}: {res['assessed']} of {res['front']} front members assessed; fewest below "
            f"{KEPT_LINE}: {res['fewest_below_half']}; none below: {', '.join(res['none_below_half']) or '-'}"
        )
        for r in sorted(res["members"], key=lambda r: len(r["below_half"])):
            print(
                f"  {r['robot']}: {r['steps']} steps, {r['distance']:.2f} m, score {r['score']:.2f}, "
                f"{len(r['below_half'])} below {KEPT_LINE} {r['below_half']}"
            )


if __name__ == "__main__":
    main()
