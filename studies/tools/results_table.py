"""The tables of studies/LOG.md from the `bipedevo summary --json` files of a runs folder.

python studies/tools/results_table.py RUNS_DIR
"""

from __future__ import annotations

import json
import sys
from pathlib import Path


def _f(v: object, digits: int = 3) -> str:
    return "–" if v is None else f"{v:.{digits}f}" if isinstance(v, float) else str(v)


def main(folder: str) -> None:
    rows = []
    for path in sorted(Path(folder).glob("*.summary.json")):
        d = json.loads(path.read_text())
        b, p, front = d.get("phase1_best") or {}, d.get("preferred") or {}, d.get("front") or {}
        rows.append(
            [
                path.name.removesuffix(".summary.json"),
                d["controller"],
                str(d["chromosome_bits"]),
                f"{_f(b.get('distance'))} m, {b.get('n_steps')} steps, {b.get('status')}",
                f"{d.get('phase1_walkers')} / {d.get('phase1_evaluated')}",
                _f(p.get("shank_length")),
                _f(p.get("distance")),
                str(p.get("n_steps")),
                _f(p.get("sim_time"), 2),
                _f(p.get("efficiency")),
                _f(p.get("movability")),
                _f(p.get("cost_of_transport"), 2),
                f"{front.get('walkers')} / {front.get('size')}",
                _f(front.get("max_efficiency_of_walkers"), 2),
                _f(d.get("wall_seconds"), 0),
                _f(d.get("evaluations_per_second"), 0),
            ]
        )
    head = [
        "run",
        "controller",
        "bits",
        "phase 1 best",
        "phase-1 walkers / evaluated",
        "pref. shank (m)",
        "pref. distance (m)",
        "pref. steps",
        "pref. time (s)",
        "pref. f_eff",
        "pref. f_mov",
        "pref. CoT",
        "front walkers / size",
        "max f_eff of a walker",
        "wall (s)",
        "eval/s",
    ]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        print("| " + " | ".join(r) + " |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs")
