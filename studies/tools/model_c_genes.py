"""How model C's body genes relate to walking distance over a run's phase 1 (the paper's Fig. 9
and 13 for model C): Spearman's rho of each body gene against f_distance, over every phase-1
individual of each seed of a sweep, and the genes of the robots that walked the whole episode.

Run: python studies/tools/model_c_genes.py SWEEP_DIR
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from scipy.stats import spearmanr

from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.store import RunStore

GENES = ("shank_length", "hip_width", "foot_length")


def main() -> None:
    sweep = Path(sys.argv[1])
    head = "| seed | individuals | ρ(shank, distance) | ρ(hip width, distance) | ρ(foot, distance) "
    print(head + "| whole-episode robots: shank, hip, foot (median) |")
    print("| --- | --- | --- | --- | --- | --- |")
    for run in sorted(sweep.glob("seed-*")):
        store = RunStore(run, readonly=True)
        config = store.load_config()
        rows = store.query("SELECT genome, distance, status FROM individuals WHERE phase = 1")
        store.close()
        genes = Blueprint(config).layout.decode(Blueprint(config).chromosomes(rows))
        distance = np.array([r["distance"] for r in rows])
        whole = np.array([r["status"] == "time_limit" for r in rows])
        rho = [float(spearmanr(genes[g], distance).statistic) for g in GENES]
        med = ", ".join(f"{np.median(genes[g][whole]):.3f}" for g in GENES) if whole.any() else "–"
        cells = f"{rho[0]:+.2f} | {rho[1]:+.2f} | {rho[2]:+.2f}"
        print(f"| {run.name[5:]} | {len(rows)} | {cells} | {med} ({int(whole.sum())}) |")


if __name__ == "__main__":
    main()
