"""`bipedevo summary DIR`, readable: the run's figures beside the paper's, as rich tables."""

from __future__ import annotations

from typing import Any

from rich.console import Console
from rich.table import Table


def _f(value: Any, digits: int = 3, unit: str = "") -> str:
    if value is None:
        return "–"
    if isinstance(value, float):
        return f"{value:.{digits}f}{unit}"
    return f"{value}{unit}"


def claims_table(s: dict[str, Any]) -> Table:
    """The paper's claims (studies/LOG.md's table) against this run."""
    return _claims_table(f"run {s.get('run')}: the paper's claims", "this run", claims(s))


def sweep_claims_table(result: dict[str, Any]) -> Table:
    """The paper's claims against a sweep's seeds."""
    return _claims_table("the paper's claims over the seeds", "the seeds", sweep_claims(result))


def _claims_table(title: str, ours: str, rows: list[tuple[str, str, str]]) -> Table:
    table = Table(title=title, show_lines=False)
    for column in ("claim", "the paper", ours):
        table.add_column(column)
    for row in rows:
        table.add_row(*row)
    return table


def sweep_claims(result: dict[str, Any]) -> list[tuple[str, str, str]]:
    """The paper's claims against a sweep's seeds (summarize_sweep): (claim, the paper, the seeds)."""
    from bipedevo.assess.run_summary import walks_whole

    network = result.get("controller") == "network"
    rows, agg, n = result["table"], result["aggregate"], len(result["seeds"])
    walking = [r for r in rows if walks_whole(r["n_steps"], r["status"])]

    def span(key: str, unit: str = "") -> str:
        values = [r[key] for r in walking if r[key] is not None]
        return f"{min(values):.3f}–{max(values):.3f}{unit}" if values else "–"

    return [
        ("1. phase 1 walks", "alternating steps", f"{agg['seeds_phase1_best_walking']} of {n} seeds' best"),
        ("phase 2's preferred robot walks", "yes", f"{agg['seeds_walking']} of {n} seeds"),
        ("2. walkers' f_efficiency", "below about 5.0", f"preferred walkers {span('efficiency')}"),
        (
            "3. preferred lower limb",
            "0.15 m" if network else "0.13 m",
            f"walkers {span('shank_length', ' m')}",
        ),
        (
            "4. chromosome",
            "almost 1000 bits" if network else "about 300 bits",
            f"{result.get('chromosome_bits')} bits",
        ),
    ]


def claims(s: dict[str, Any]) -> list[tuple[str, str, str]]:
    """The paper's claims against a run's summary (summarize_run): (claim, the paper, this run)."""
    network = s.get("controller") == "network"
    best, pref, front = s.get("phase1_best") or {}, s.get("preferred") or {}, s.get("front") or {}
    rows: list[tuple[str, str, str]] = []
    rows.append(
        (
            "1. phase 1 walks",
            "alternating steps (lifts a leg, brings it forward, ...)",
            f"best: {_f(best.get('n_steps'))} steps, {_f(best.get('distance'), unit=' m')}, "
            f"{best.get('status', '–')}; {_f(s.get('phase1_walkers'))} of {_f(s.get('phase1_evaluated'))} "
            "phase-1 robots walk",
        )
    )
    rows.append(
        (
            "2. walkers' f_efficiency",
            "below about 5.0",
            f"preferred {_f(pref.get('efficiency'))}; walkers on the front up to "
            f"{_f(front.get('max_efficiency_of_walkers'))}",
        )
    )
    rows.append(
        (
            "3. preferred lower limb",
            "0.15 m (network)" if network else "0.13 m (oscillator)",
            _f(pref.get("shank_length"), unit=" m"),
        )
    )
    rows.append(
        (
            "4. chromosome",
            "almost 1000 bits" if network else "about 300 bits",
            f"{s.get('chromosome_bits')} bits",
        )
    )
    rho = (s.get("phase2_stepping") or {}).get("spearman_shank_distance")
    rows.append(("5. link length and performance", "related", f"Spearman ρ(shank, distance) {_f(rho, 2)}"))
    return rows


def run_table(s: dict[str, Any]) -> Table:
    pref = s.get("preferred") or {}
    table = Table(title="the run", show_header=False)
    table.add_column("what")
    table.add_column("value")
    episodes = s.get("robustness_episodes") or 0
    # a robust run's objectives are the combination over its episodes, not the nominal episode's
    preferred = f"preferred robot (over {episodes + 1} episodes)" if episodes else "preferred robot"
    rows = [
        (
            "body, controller, seed",
            f"model {s.get('preset_body')}, {s.get('controller')}, seed {s.get('seed')}",
        ),
        ("evaluations", _f(s.get("evaluations"))),
        ("wall time", _f(s.get("wall_seconds"), 0, " s")),
        ("evaluations per second", _f(s.get("evaluations_per_second"), 1)),
        (
            preferred,
            f"{_f(pref.get('n_steps'))} steps, {_f(pref.get('distance'), unit=' m')} in "
            f"{_f(pref.get('sim_time'), 2, ' s')} ({pref.get('status', '–')}), "
            f"f_mov {_f(pref.get('movability'))}, cost of transport {_f(pref.get('cost_of_transport'), 2)}",
        ),
    ]
    rob = s.get("robustness")
    if rob:
        nominal = ""
        if "nominal_distance" in rob:  # summaries from before it was recorded lack it
            steps, distance = _f(rob.get("nominal_steps")), _f(rob.get("nominal_distance"), unit=" m")
            nominal = f"; nominal episode {steps} steps, {distance}"
        rows.append(
            (
                "robustness suite",
                f"score {_f(rob.get('score'), 2)}, worst {_f(rob.get('worst'), 2)} "
                f"({rob.get('worst_perturbation', '–')}){nominal}",
            )
        )
    for what, value in rows:
        table.add_row(what, value)
    return table


def print_summary(s: dict[str, Any], console: Console | None = None) -> None:
    console = console or Console()
    console.print(run_table(s))
    console.print(claims_table(s))
