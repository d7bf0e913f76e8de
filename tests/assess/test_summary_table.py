"""`bipedevo summary` prints the run against the paper's claims as a readable table."""

from __future__ import annotations

import io

from rich.console import Console

from bipedevo.assess.summary_table import print_summary


def test_the_table_sets_the_run_beside_each_claim() -> None:
    summary = {
        "run": "abc",
        "controller": "oscillator",
        "preset_body": "B",
        "seed": 3,
        "chromosome_bits": 310,
        "evaluations": 100,
        "phase1_best": {"n_steps": 19, "distance": 2.39, "status": "time_limit"},
        "phase1_walkers": 7,
        "phase1_evaluated": 100,
        "preferred": {"efficiency": 4.5, "shank_length": 0.129, "n_steps": 20, "distance": 2.0},
        "front": {"max_efficiency_of_walkers": 6.25},
    }
    out = io.StringIO()
    print_summary(summary, Console(file=out, width=200))
    text = out.getvalue()
    assert "0.13 m (oscillator)" in text and "0.129 m" in text
    assert "about 300 bits" in text and "310 bits" in text
    assert "19 steps" in text and "7 of 100" in text and "6.250" in text
