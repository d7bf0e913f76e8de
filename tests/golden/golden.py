"""Golden runs: the first generations of each headline run, as digests stored in digests.json.

A digest is the store's `content_digest` of the run directory (every generation's rows, less the
wall-clock columns and the run id), so it moves exactly when a documented number would. Two kinds:

- "first": the headline run's own config, stopped after its first N phase-1 generations;
- "whole": the same preset with both phases cut short, run to its end, so phase 2, the Pareto
  survival and the choice of the preferred robot are held too.

    python -m tests.golden.golden            # recompute every digest and compare
    python -m tests.golden.golden --write    # store what HEAD computes (after a deliberate change)
"""

from __future__ import annotations

import argparse
import json
import tempfile
from functools import reduce
from pathlib import Path
from typing import Any

from bipedevo import config as config_mod
from bipedevo.config import Config
from bipedevo.evaluation.evaluators import LocalEvaluator
from bipedevo.evolution.two_phase import Evolution
from bipedevo.runner import run
from bipedevo.store import RunStore, content_digest, individual_id

DIGESTS = Path(__file__).with_name("digests.json")


def entries() -> dict[str, dict[str, Any]]:
    data: dict[str, dict[str, Any]] = json.loads(DIGESTS.read_text("utf-8"))
    return data


def entry_config(entry: dict[str, Any]) -> Config:
    overrides = reduce(config_mod.merge, map(config_mod.parse_override, entry.get("set", [])), {})
    return config_mod.load(
        preset=entry.get("preset"), overrides=config_mod.merge(overrides, {"seed": entry["seed"]})
    )


def compute(entry: dict[str, Any]) -> dict[str, Any]:
    """The entry's digest (and, for a whole run, its preferred robot) as HEAD computes them."""
    cfg = entry_config(entry)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        if entry["kind"] == "whole":
            summary = run(cfg, out)
            preferred = summary["preferred"]
            found = {"preferred": individual_id(preferred), "distance": round(preferred["distance"], 9)}
        else:
            store = RunStore(out)
            store.create(cfg)
            evaluator = LocalEvaluator(cfg)
            try:
                evolution = Evolution(cfg, evaluator, store)
                state = evolution.start()
                for _ in range(entry["generations"] - 1):
                    state = evolution.step(state)
            finally:
                evaluator.close()
                store.close()
            found = {}
        return {"digest": content_digest(out), **found}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help="entries to compute (default: all)")
    parser.add_argument("--write", action="store_true", help="store the computed digests")
    args = parser.parse_args()
    data = entries()
    bad = 0
    for name in args.names or list(data):
        got = compute(data[name])
        want = {k: data[name].get(k) for k in got}
        same = got == want
        bad += not same
        print(f"{name}: {'same' if same else 'MOVED'} {got}")
        data[name].update(got)
    if args.write:
        DIGESTS.write_text(json.dumps(data, indent=2) + "\n", "utf-8")
    raise SystemExit(1 if bad and not args.write else 0)


if __name__ == "__main__":
    main()
