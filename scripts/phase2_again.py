"""Phase 2 again from a finished run's last phase-1 population, with other settings, into a new
run directory: the A/B of a phase-2 setting with phase 1 held fixed.

    python scripts/phase2_again.py RUN_DIR OUT_DIR KEY=VALUE [KEY=VALUE ...]

e.g. `python scripts/phase2_again.py runs/paper-oscillator-seed0-hard runs/p2-signed
'sim.step_length="signed"'`. Phase 1 depends on f_distance alone, so a phase-2 setting (eq. 6's
step length, say) changes nothing before phase 2 and the run's phase-1 population is the one
both phase 2s start from. Phase 2's random stream is drawn afresh from [seed, 2] (the run's own
is in no file). Prints the generations' best and mean distance and movability as it goes and the
preferred robot at the end. docs/results.md, "The oscillator at the paper's budget on the hard floor".
"""

from __future__ import annotations

import json
import sqlite3
import sys
from pathlib import Path

import numpy as np

from bipedevo import config as config_mod
from bipedevo.evolution import genome
from bipedevo.evolution.evaluators import LocalEvaluator
from bipedevo.evolution.phenotype import Blueprint
from bipedevo.evolution.two_phase import Evolution, EvolutionState
from bipedevo.progress import Progress
from bipedevo.store import RunStore

POPULATION = """
SELECT i.genome, i.distance, i.efficiency, i.movability, p.src_generation, p.src_idx
FROM population p JOIN individuals i
  ON i.phase = 1 AND i.generation = p.src_generation AND i.idx = p.src_idx
WHERE p.phase = 1 AND p.generation = ? ORDER BY p.slot
"""


def main() -> None:
    source, out = Path(sys.argv[1]), Path(sys.argv[2])
    overrides: dict[str, object] = {}
    for item in sys.argv[3:]:
        overrides.update(config_mod.parse_override(item))
    cfg = config_mod.load(source / "config.toml", overrides=overrides)
    last = cfg.phase1.generations - 1
    con = sqlite3.connect(f"file:{(source / 'run.sqlite').resolve()}?mode=ro", uri=True)
    rows = con.execute(POPULATION, (last,)).fetchall()
    con.close()
    if len(rows) != cfg.phase1.population:
        raise SystemExit(f"{source}: phase 1's last population has {len(rows)} members, not the config's")
    nbits = Blueprint(cfg).layout.total_bits
    state = EvolutionState(
        1,
        last,
        np.stack([genome.from_hex(r[0], nbits) for r in rows]),
        np.array([r[1:4] for r in rows], float),
        np.array([r[4:6] for r in rows], np.int64),
        np.random.default_rng([cfg.seed, 2]).bit_generator.state,
    )
    store = RunStore(out)
    store.create(cfg)
    evo = Evolution(cfg, LocalEvaluator(cfg), store, Progress("quiet"))
    while not state.done:
        state = evo.step(state)
        if state.phase == 2 and state.generation % 10 == 0 and not state.done:
            o = state.objectives
            print(
                f"phase 2 gen {state.generation}: distance best {o[:, 0].max():.3f} mean {o[:, 0].mean():.3f}"
                f", movability best {o[:, 2].max():.3f}",
                flush=True,
            )
    summary = store.read_summary() or {}
    print(json.dumps({"preferred": summary.get("preferred"), "front_size": len(summary.get("front", []))}))


if __name__ == "__main__":
    main()
