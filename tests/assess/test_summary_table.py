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


def test_a_robust_run_says_its_objectives_are_combined_and_shows_the_nominal_episode() -> None:
    summary = {
        "run": "abc",
        "controller": "oscillator",
        "preset_body": "A",
        "robustness_episodes": 3,
        "preferred": {"n_steps": 17, "distance": 1.85},
        "robustness": {
            "score": 0.99,
            "worst": 0.15,
            "worst_perturbation": "push forward 0.05 N·s at 1 s",
            "nominal_distance": 1.83,
            "nominal_steps": 17,
        },
    }
    out = io.StringIO()
    print_summary(summary, Console(file=out, width=200))
    text = out.getvalue()
    assert "over 4 episodes" in text and "1.850 m" in text
    assert "score 0.99, worst 0.15 (push forward 0.05 N·s at 1 s)" in text
    assert "nominal episode 17 steps, 1.830 m" in text
    plain = io.StringIO()
    print_summary({**summary, "robustness_episodes": 0, "robustness": None}, Console(file=plain, width=200))
    assert "episodes" not in plain.getvalue() and "robustness suite" not in plain.getvalue()
